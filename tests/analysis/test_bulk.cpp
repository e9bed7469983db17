#include <gtest/gtest.h>

#include <cmath>

#include "analysis/bulk.h"

using namespace scarp;
using namespace scarp::analysis;

namespace {
// fine-sampling reference for the overlap area
template <class Region>
double sampled_area(double xc, double yc, double r, const Region& g, int n = 1500) {
  double s = 0;
  const double h = 2 * r / n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double px = xc - r + (i + 0.5) * h, py = yc - r + (j + 0.5) * h;
      if ((px - xc) * (px - xc) + (py - yc) * (py - yc) <= r * r && g.contains(px, py))
        s += h * h;
    }
  return s;
}
}  // namespace

TEST(Bulk, DiskRectangleOverlapExactCases) {
  const double r = 0.002, A = kPi * r * r;
  const Rect big{-1, 1, -1, 1};
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, big), A, 1e-18);
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, Rect{0, 1, -1, 1}), A / 2, 1e-18);   // half
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, Rect{0, 1, 0, 1}), A / 4, 1e-18);    // quadrant
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, Rect{-1, 0, 0, 1}), A / 4, 1e-18);
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, Rect{0.003, 1, -1, 1}), 0.0, 1e-18);
  // a circular segment: cut at x = r/2: r^2 (acos(1/2) - (1/2) sqrt(3/4))
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, r, Rect{r / 2, 1, -1, 1}),
              r * r * (std::acos(0.5) - 0.5 * std::sqrt(0.75)), 1e-18);
  // a small square inside the disk
  EXPECT_NEAR(disk_overlap_area_m2(0.0001, -0.0002, r, Rect{-0.001, 0.001, -0.001, 0.0005}),
              0.002 * 0.0015, 1e-18);
}

TEST(Bulk, DiskOverlapAgainstFineSampling) {
  const double r = 0.0015;
  const Rect g{0.0, 0.010, 0.0, 0.004};
  const Circle c{0.0, 0.0, 0.004};
  for (auto [x, y] : {std::pair{0.0005, 0.0003}, std::pair{0.0099, 0.0035},
                      std::pair{0.005, -0.001}, std::pair{-0.0012, 0.0041},
                      std::pair{0.0036, 0.0012}}) {
    EXPECT_NEAR(disk_overlap_area_m2(x, y, r, g), sampled_area(x, y, r, g), 2e-3 * kPi * r * r);
    EXPECT_NEAR(disk_overlap_area_m2(x, y, r, c), sampled_area(x, y, r, c), 2e-3 * kPi * r * r);
  }
  EXPECT_NEAR(disk_overlap_area_m2(0.001, 0, 0.001, Circle{0, 0, 0.01}), kPi * 1e-6, 1e-18);
  EXPECT_NEAR(disk_overlap_area_m2(0, 0, 0.02, Circle{0.001, 0, 0.01}), kPi * 1e-4, 1e-18);
  EXPECT_NEAR(disk_overlap_area_m2(0.03, 0, 0.01, Circle{0, 0, 0.01}), 0.0, 0.0);
}

TEST(Bulk, SolidFractionOfASquarePackingAndUnitWeight) {
  // square packing of diameter d: pi/4 in any region made of whole cells, cut anywhere
  const double a = 0.001, d = 2 * a;
  std::vector<double> x, y, r;
  for (int j = -5; j < 40; ++j)
    for (int i = -5; i < 40; ++i) {
      x.push_back(i * d);
      y.push_back(j * d);
      r.push_back(a);
    }
  const Rect cells{0.37 * d, 20.37 * d, 0.81 * d, 30.81 * d};
  EXPECT_NEAR(solid_fraction(x, y, r, cells), kPi / 4, 1e-12);
  const Circle c{17 * d, 17 * d, 12 * d};
  EXPECT_NEAR(solid_fraction(x, y, r, c), kPi / 4, 0.01);
  // MODEL.md section 4: rho 1850 at 1 g needs 0.846 for 15.35 kN/m^3
  EXPECT_NEAR(unit_weight_kN_m3(1850, 0.846), 15.35, 0.005);
  EXPECT_NEAR(density_for_unit_weight_kg_m3(15.35, 0.846), 1850, 1.0);
  EXPECT_NEAR(porosity(0.8), 0.2, 1e-15);
  EXPECT_NEAR(void_ratio(0.8), 0.25, 1e-15);
  EXPECT_THROW(solid_fraction(x, y, r, Rect{0, 0, 0, 1}), std::invalid_argument);
}

TEST(Bulk, CoordinationNumbers) {
  // a chain 0-1-2 on a floor wall under 0, and a rattler 3 touching only 2
  std::vector<ContactRecord> c(4);
  c[0].i = 0; c[0].j = 1;
  c[1].i = 1; c[1].j = 2;
  c[2].i = 0; c[2].j = -1;  // wall
  c[3].i = 2; c[3].j = 3;
  EXPECT_DOUBLE_EQ(coordination_number(c, 4), (2 + 2 + 1 + 2) / 4.0);
  // rattler 3 (1 contact) removed, then ball 2 has 1 contact: removed, then ball 1 ...
  // until only what is held by >= 2 contacts remains: here nothing
  EXPECT_TRUE(std::isnan(mechanical_coordination_number(c, 4)));
  // a triangle 0-1-2 plus the rattler 3
  std::vector<ContactRecord> t(4);
  t[0].i = 0; t[0].j = 1;
  t[1].i = 1; t[1].j = 2;
  t[2].i = 0; t[2].j = 2;
  t[3].i = 2; t[3].j = 3;
  EXPECT_DOUBLE_EQ(mechanical_coordination_number(t, 4), 2.0);
  std::vector<double> x = {0, 1, 2, 3}, y = {0, 0, 0, 0};
  EXPECT_DOUBLE_EQ(coordination_number(t, x, y, Rect{-0.5, 1.5, -1, 1}), (2 + 2) / 2.0);
}

TEST(Bulk, InertialNumber) {
  // v = 1e-3 m/s across a 30 mm band, d = 2.98 mm, rho 1850, p = 10 kPa
  const double gd = band_shear_rate_1_s(1e-3, 0.03);
  EXPECT_NEAR(gd, 1.0 / 30.0, 1e-15);
  EXPECT_NEAR(inertial_number(gd, 2.98e-3, 1850, 1e4), gd * 2.98e-3 * std::sqrt(0.185), 1e-15);
}

// kappa = Kn / (p t), with the bed's Eq. 13 numbers of issue 15: Kn0 = 5e6 N/m, m = 0.4,
// D_ref = 10 mm, mid-depth of a 200 mm bed, p about 0.99 kPa per g: about 6 300 at 1 g and 460
// at 80 g, falling as N^-0.6.
TEST(Bulk, DimensionlessStiffness) {
  EXPECT_DOUBLE_EQ(dimensionless_stiffness(1e7, 1e4), 1000.0);
  EXPECT_DOUBLE_EQ(dimensionless_stiffness(1e7, 1e4, 0.5), 2000.0);
  auto kappa = [](double N) {
    const double kn_ball = 5e6 * std::pow(N * 0.1 / 0.01, 0.4);
    return dimensionless_stiffness(0.5 * kn_ball, 990.0 * N);
  };
  EXPECT_NEAR(kappa(1), 6343, 5);
  EXPECT_NEAR(kappa(80), 457, 2);
  EXPECT_NEAR(kappa(80) / kappa(1), std::pow(80.0, -0.6), 1e-12);
}
