#include <gtest/gtest.h>

#include <cstdint>

#include "analysis/strain.h"

using namespace scarp::analysis;

namespace {
struct Cloud {
  std::vector<double> x, y;
};
// a jittered triangular-ish cloud of points (deterministic)
Cloud cloud(int n) {
  Cloud c;
  std::uint64_t s = 11;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / static_cast<double>(1ull << 53) - 0.5;
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      c.x.push_back(0.003 * i + 0.0015 * (j % 2) + 0.0008 * u());
      c.y.push_back(0.0026 * j + 0.0008 * u());
    }
  return c;
}
}  // namespace

TEST(Strain, UniformSimpleShearIsExact) {
  const Cloud c = cloud(20);
  for (double g : {0.01, 0.3, 1.0}) {
    std::vector<double> x1, y1;
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      x1.push_back(c.x[i] + g * c.y[i] + 0.01);
      y1.push_back(c.y[i] - 0.002);
    }
    const auto s = disk_strain(c.x, c.y, x1, y1, 0.0065);
    std::size_t ok = 0;
    for (const DiskStrain& d : s) {
      if (!d.ok) continue;
      ++ok;
      EXPECT_NEAR(d.Fxx, 1.0, 1e-9);
      EXPECT_NEAR(d.Fxy, g, 1e-9);
      EXPECT_NEAR(d.Fyx, 0.0, 1e-9);
      EXPECT_NEAR(d.Fyy, 1.0, 1e-9);
      EXPECT_NEAR(d.Exx, 0.0, 1e-9);
      EXPECT_NEAR(d.Exy, g / 2, 1e-9);
      EXPECT_NEAR(d.Eyy, g * g / 2, 1e-9);
      EXPECT_NEAR(d.shear, 0.5 * g * std::sqrt(1 + g * g / 4), 1e-9);
      EXPECT_NEAR(d.d2min_m2, 0.0, 1e-15);
    }
    EXPECT_EQ(ok, c.x.size());
  }
}

TEST(Strain, RigidRotationAndTranslationGiveZeroStrain) {
  const Cloud c = cloud(15);
  const double th = 0.6;  // 34 degrees
  std::vector<double> x1, y1;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    x1.push_back(std::cos(th) * c.x[i] - std::sin(th) * c.y[i] + 0.3);
    y1.push_back(std::sin(th) * c.x[i] + std::cos(th) * c.y[i] - 0.1);
  }
  const auto s = disk_strain(c.x, c.y, x1, y1, 0.007);
  for (const DiskStrain& d : s) {
    ASSERT_TRUE(d.ok);
    EXPECT_NEAR(d.shear, 0.0, 1e-10);
    EXPECT_NEAR(d.areal, 0.0, 1e-10);
    EXPECT_NEAR(d.Fxx, std::cos(th), 1e-10);
    EXPECT_NEAR(d.Fyx, std::sin(th), 1e-10);
  }
}

TEST(Strain, UniformStretchAndNonAffineResidual) {
  const Cloud c = cloud(12);
  std::vector<double> x1, y1;
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    x1.push_back(1.1 * c.x[i]);
    y1.push_back(c.y[i]);
  }
  // one disk displaced alone: its neighbours see a non-affine motion
  const std::size_t m = 6 * 12 + 6;
  x1[m] += 0.0005;
  const auto s = disk_strain(c.x, c.y, x1, y1, 0.0065);
  EXPECT_NEAR(s[0].Exx, 0.5 * (1.21 - 1), 1e-9);
  EXPECT_NEAR(s[0].areal, 0.105, 1e-9);
  EXPECT_NEAR(s[0].shear, 0.0525, 1e-9);
  EXPECT_GT(s[m + 1].d2min_m2, 1e-9);
}

TEST(Strain, TooFewNeighboursAndBadInput) {
  std::vector<double> x = {0, 1, 2}, y = {0, 0, 0};  // collinear, far apart
  const auto s = disk_strain(x, y, x, y, 1.5);
  EXPECT_FALSE(s[0].ok);  // one neighbour
  EXPECT_FALSE(s[1].ok);  // two, collinear
  EXPECT_EQ(s[1].neighbours, 2u);
  EXPECT_TRUE(std::isnan(s[1].shear));
  EXPECT_THROW(disk_strain(x, y, x, y, 0.0), std::invalid_argument);
  std::vector<double> shortv = {0};
  EXPECT_THROW(disk_strain(x, y, shortv, y, 1.0), std::invalid_argument);
}
