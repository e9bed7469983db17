#include <gtest/gtest.h>

#include <cstdint>

#include "analysis/surface.h"

using namespace scarp::analysis;

TEST(Surface, SingleDiskIsExactAndOutsideIsAGap) {
  std::vector<double> x = {0.01}, y = {0.1}, r = {0.002};
  std::vector<double> s = {0.008, 0.009, 0.01, 0.0115, 0.012, 0.0125, 0.02};
  const SurfaceScan sc = scan_surface(x, y, r, s);
  EXPECT_NEAR(sc.y_m[0], 0.1, 1e-15);  // tangent point
  EXPECT_NEAR(sc.y_m[1], 0.1 + std::sqrt(0.002 * 0.002 - 0.001 * 0.001), 1e-15);
  EXPECT_DOUBLE_EQ(sc.y_m[2], 0.102);
  EXPECT_NEAR(sc.y_m[3], 0.1 + std::sqrt(4e-6 - 0.0015 * 0.0015), 1e-15);
  EXPECT_TRUE(std::isnan(sc.y_m[5]));
  EXPECT_TRUE(std::isnan(sc.y_m[6]));
  EXPECT_EQ(sc.top_disk[2], 0);
  EXPECT_EQ(sc.top_disk[6], -1);
}

TEST(Surface, HighestDiskWinsAndSampleOrderIsFree) {
  // two stacked disks and one lower neighbour; samples in a scrambled order
  std::vector<double> x = {0.0, 0.0, 0.004}, y = {0.1, 0.104, 0.1}, r = {0.002, 0.002, 0.002};
  std::vector<double> s = {0.004, 0.0, 0.003, -0.001};
  const SurfaceScan sc = scan_surface(x, y, r, s);
  EXPECT_DOUBLE_EQ(sc.y_m[0], 0.102);
  EXPECT_EQ(sc.top_disk[0], 2);
  EXPECT_DOUBLE_EQ(sc.y_m[1], 0.106);
  EXPECT_EQ(sc.top_disk[1], 1);
  EXPECT_NEAR(sc.y_m[3], 0.104 + std::sqrt(4e-6 - 1e-6), 1e-15);
  const auto d = surface_disks(sc);
  EXPECT_EQ(d, (std::vector<std::size_t>{1, 2}));
}

TEST(Surface, ProbeBridgesTheDipsBetweenGrains) {
  // a row of touching disks radius a: the exact top dips to y0 between them; a probe of
  // radius rho rests on two neighbours: height y0 + sqrt((a+rho)^2 - a^2) - rho
  const double a = 0.0015, rho = 0.001, y0 = 0.2;
  std::vector<double> x, y, r;
  for (int k = 0; k < 20; ++k) {
    x.push_back(2 * a * k);
    y.push_back(y0);
    r.push_back(a);
  }
  std::vector<double> s = {2 * a * 5 + a};  // midway between disks 5 and 6
  EXPECT_NEAR(scan_surface(x, y, r, s).y_m[0], y0, 1e-12);
  ScanOptions o;
  o.probe_radius_m = rho;
  EXPECT_NEAR(scan_surface(x, y, r, s, o).y_m[0],
              y0 + std::sqrt((a + rho) * (a + rho) - a * a) - rho, 1e-12);
  o.probe_radius_m = -1;
  EXPECT_THROW(scan_surface(x, y, r, s, o), std::invalid_argument);
}

TEST(Surface, ChangeAndPrototypeScale) {
  std::vector<double> x = {0.0, 0.01}, y = {0.1, 0.1}, r = {0.002, 0.002};
  const auto samples = uniform_samples(-0.004, 0.014, 0.001);
  const SurfaceScan s0 = scan_surface(x, y, r, samples);
  std::vector<double> y1 = {0.105, 0.1};
  const SurfaceScan s1 = scan_surface(x, y1, r, samples);
  const auto dy = surface_change(s1, s0);
  EXPECT_NEAR(dy[4], 0.005, 1e-15);   // x = 0: over the raised disk
  EXPECT_NEAR(dy[14], 0.0, 1e-15);    // x = 0.01
  EXPECT_TRUE(std::isnan(dy[9]));     // x = 0.005: a gap in both
  const SurfaceScan other = scan_surface(x, y, r, std::vector<double>{0.0});
  EXPECT_THROW(surface_change(s1, other), std::invalid_argument);
  EXPECT_DOUBLE_EQ(to_prototype_m(0.02, 80), 1.6);
  EXPECT_DOUBLE_EQ(to_model_m(1.2, 80), 0.015);
}

TEST(Surface, EightyThousandDisksFiveHundredSamplesIsFast) {
  std::vector<double> x, y, r;
  std::uint64_t s = 1;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / static_cast<double>(1ull << 53);
  };
  for (int k = 0; k < 80000; ++k) {
    x.push_back(-0.15 + 1.0 * u());
    y.push_back(0.2 * u());
    r.push_back(0.00074 + 0.00075 * u());
  }
  const auto samples = uniform_samples(-0.15, 0.85, 0.002);
  // (a few ms in practice; timings never go into tests)
  const SurfaceScan sc = scan_surface(x, y, r, samples);
  // brute force at a few samples
  for (std::size_t k = 0; k < samples.size(); k += 97) {
    double best = -kInf;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double dx = samples[k] - x[i];
      if (std::fabs(dx) <= r[i]) best = std::max(best, y[i] + std::sqrt(r[i] * r[i] - dx * dx));
    }
    EXPECT_DOUBLE_EQ(sc.y_m[k], best);
  }
}
