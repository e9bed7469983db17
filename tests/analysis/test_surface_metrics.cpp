#include <gtest/gtest.h>

#include <cmath>

#include "analysis/surface_metrics.h"

using namespace scarp::analysis;

namespace {
// (P/2) (1 - tanh((x - x0)/w)): plateau P on the hanging wall, 0 on the footwall
std::vector<double> tanh_profile(const std::vector<double>& x, double P, double x0, double w) {
  std::vector<double> y;
  for (double v : x) y.push_back(0.5 * P * (1.0 - std::tanh((v - x0) / w)));
  return y;
}
}  // namespace

TEST(SurfaceMetrics, TanhScarp) {
  const double P = 0.02, x0 = 0.01, w = 0.02;
  const auto x = uniform_samples(-0.15, 0.85, 0.001);
  const auto dy = tanh_profile(x, P, x0, w);
  SurfaceMetricsOptions o;
  o.smoothing_half_width_m = 0.005;
  const SurfaceMetrics m = surface_metrics(x, dy, o);
  EXPECT_NEAR(m.footwall_level_m, 0.0, 1e-9);
  EXPECT_NEAR(m.plateau_uplift_m, P, 1e-4 * P);
  EXPECT_NEAR(m.scarp_x_m, x0, 1e-3);
  const double smax = P / (2 * w);  // max |slope| of the tanh profile
  // the smoothing (h = w/4) flattens the peak slope by ~0.7 %
  EXPECT_NEAR(m.max_slope, -smax, 1e-2 * smax);
  EXPECT_NEAR(m.angular_distortion, smax, 1e-2 * smax);
  EXPECT_NEAR(m.max_slope_deg, rad_to_deg(std::atan(smax)), 0.2);
  EXPECT_NEAR(m.equivalent_width_m, 2 * w, 1e-2 * 2 * w);
  // 2 % / 98 % points: tanh(z) = -+0.96
  const double z = std::atanh(0.96);
  EXPECT_NEAR(m.zone_start_x_m, x0 - z * w, 5e-4);
  EXPECT_NEAR(m.zone_end_x_m, x0 + z * w, 5e-4);
  EXPECT_NEAR(m.zone_width_m, 2 * z * w, 1e-3);
  // slope zone: |slope| = smax (1 - tanh^2) > 0.01 -> |z| < atanh(sqrt(1 - 0.01/smax))
  const double zs = std::atanh(std::sqrt(1.0 - 0.01 / smax));
  EXPECT_NEAR(m.slope_zone_start_x_m, x0 - zs * w, 1.5e-3);
  EXPECT_NEAR(m.slope_zone_end_x_m, x0 + zs * w, 1.5e-3);
}

TEST(SurfaceMetrics, LinearRampEquivalentWidthAndEdges) {
  // plateau 10 mm for x < -0.06, linear down to 0 at x = 0.04
  const auto x = uniform_samples(-0.15, 0.85, 0.002);
  std::vector<double> dy;
  for (double v : x) dy.push_back(v <= -0.06 ? 0.01 : (v >= 0.04 ? 0.0 : 0.01 * (0.04 - v) / 0.1));
  const SurfaceMetrics m = surface_metrics(x, dy);
  EXPECT_NEAR(m.plateau_uplift_m, 0.01, 1e-12);
  EXPECT_NEAR(m.angular_distortion, 0.1, 1e-9);
  EXPECT_NEAR(m.equivalent_width_m, 0.1, 1e-7);
  // the deformation begins at the ramp's top corner (smoothing rounds it by < h)
  EXPECT_NEAR(m.zone_start_x_m, -0.06, 0.004);
  EXPECT_NEAR(m.zone_end_x_m, 0.04, 0.004);
}

TEST(SurfaceMetrics, GapsAndAbsoluteTolerance) {
  const auto x = uniform_samples(-0.15, 0.85, 0.002);
  auto dy = tanh_profile(x, 0.01, 0.0, 0.02);
  for (std::size_t k = 0; k < dy.size(); k += 9) dy[k] = kNaN;  // scanner gaps
  SurfaceMetricsOptions o;
  o.edge_tolerance_m = 0.001;  // 10 % of the plateau
  const SurfaceMetrics m = surface_metrics(x, dy, o);
  const double z = std::atanh(0.8);  // 10 % / 90 % points
  EXPECT_NEAR(m.zone_start_x_m, -z * 0.02, 1e-3);
  EXPECT_NEAR(m.zone_end_x_m, z * 0.02, 1e-3);
  EXPECT_NEAR(m.plateau_uplift_m, 0.01, 1e-5);
}

TEST(SurfaceMetrics, NoUpliftGivesNoZone) {
  const auto x = uniform_samples(-0.15, 0.85, 0.002);
  std::vector<double> dy(x.size(), 0.0);
  const SurfaceMetrics m = surface_metrics(x, dy);
  EXPECT_NEAR(m.plateau_uplift_m, 0.0, 1e-15);
  EXPECT_TRUE(std::isnan(m.slope_zone_start_x_m));
}

TEST(SurfaceMetrics, HorizontalStrainOfUniformStretchAndShortening) {
  // surface disks at x0, moved by ux = e (x0 - 0.1) + 0.003: strain e everywhere
  std::vector<double> x0, x1;
  const double e = -0.02;
  for (int k = 0; k < 300; ++k) {
    const double v = -0.15 + 0.0033 * k;
    x0.push_back(v);
    x1.push_back(v + e * (v - 0.1) + 0.003);
  }
  const auto s = uniform_samples(-0.1, 0.8, 0.01);
  const HorizontalStrain h = horizontal_strain(x0, x1, s, 0.01);
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_NEAR(h.strain[k], e, 1e-10);
    EXPECT_NEAR(h.ux_m[k], e * (s[k] - 0.1) + 0.003, 1e-12);
  }
  // a subset of the disks, in reverse order
  std::vector<std::size_t> sel;
  for (std::size_t k = x0.size(); k-- > 0;)
    if (k % 2 == 0) sel.push_back(k);
  const HorizontalStrain hs = horizontal_strain(x0, x1, s, 0.012, sel);
  EXPECT_NEAR(hs.strain[5], e, 1e-10);
}

// Grain-scale bumps on the plateau and the footwall, as large as tol (1.5 x), do not end the
// zone early: its edges are still the tanh profile's 2 % / 98 % points.
TEST(SurfaceMetrics, BumpsOutsideTheZoneDoNotMoveItsEdges) {
  const double P = 0.05, x0 = 0.12, w = 0.03;
  const auto x = uniform_samples(-0.15, 0.85, 0.002);
  auto dy = tanh_profile(x, P, x0, w);
  const double tol = 0.02 * P, z = std::atanh(0.96);
  for (std::size_t k = 0; k < x.size(); ++k)  // 20 mm bumps away from the zone
    if (std::fabs(x[k] - x0) > z * w + 0.03)
      dy[k] += 1.5 * tol * std::sin(2 * 3.141592653589793 * x[k] / 0.02);
  SurfaceMetricsOptions o;
  o.smoothing_half_width_m = 0.005;
  const SurfaceMetrics m = surface_metrics(x, dy, o);
  EXPECT_NEAR(m.plateau_uplift_m, P, 0.03 * P);
  EXPECT_NEAR(m.zone_start_x_m, x0 - z * w, 3e-3);
  EXPECT_NEAR(m.zone_end_x_m, x0 + z * w, 3e-3);
}

TEST(HorizontalStrain, ExtremesInsideTheWindowOnly) {
  HorizontalStrain hs;
  hs.x_m = {-0.2, -0.1, 0.0, 0.1, 0.2, 0.3};
  hs.strain = {0.9, 0.01, std::nan(""), -0.02, 0.03, -0.8};
  hs.ux_m.assign(6, 0.0);
  // the window [-0.1, 0.2] leaves out the two largest values and skips the gap
  const StrainExtremes e = strain_extremes(hs, -0.1, 0.2);
  EXPECT_DOUBLE_EQ(e.max_extension, 0.03);
  EXPECT_DOUBLE_EQ(e.x_max_extension_m, 0.2);
  EXPECT_DOUBLE_EQ(e.max_shortening, -0.02);
  EXPECT_DOUBLE_EQ(e.x_max_shortening_m, 0.1);
  // a tie keeps the first sample
  hs.strain = {0.0, 0.05, 0.05, 0.0, 0.0, 0.0};
  EXPECT_DOUBLE_EQ(strain_extremes(hs, -1, 1).x_max_extension_m, -0.1);
  // nothing finite in the window: missing, not a number
  const StrainExtremes none = strain_extremes(hs, 1.0, 2.0);
  EXPECT_TRUE(std::isnan(none.max_extension) && std::isnan(none.x_max_extension_m));
  EXPECT_TRUE(std::isnan(none.max_shortening) && std::isnan(none.x_max_shortening_m));
}
