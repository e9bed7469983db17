// The analysis windows from the geometry (analysis/windows.h), on constructed profiles: where
// they go, when a profile reaches them, and that a metric that depends on a window not reached
// is NaN (null in the summaries).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/windows.h"

using namespace scarp::analysis;

namespace {

FaultGeometry geometry(double dip, bool normal, double left, double right) {
  FaultGeometry g;
  g.height_m = 0.2;
  g.dip_deg = dip;
  g.normal = normal;
  g.throw_m = 0.05;
  g.box_left_m = left;
  g.box_right_m = right;
  return g;
}

// A scarp: dy = (T/2)(1 - tanh((x - xc) / w)) for a reverse fault (the hanging wall at x < xc
// up by T), minus T/2 (1 + tanh) for a normal one (down by T).
std::vector<double> scarp_profile(const std::vector<double>& x, double T, double xc, double w,
                                  bool normal) {
  std::vector<double> y(x.size());
  for (std::size_t k = 0; k < x.size(); ++k) {
    const double s = 0.5 * T * (1.0 - std::tanh((x[k] - xc) / w));
    y[k] = normal ? -s : s;
  }
  return y;
}

std::vector<double> samples(double a, double b, double step) {
  std::vector<double> x;
  for (double v = a; v <= b + 1e-12; v += step) x.push_back(v);
  return x;
}

constexpr double kH = 0.2, kT = 0.05, kDmax = 0.006, kSmooth = 0.02;

// The metrics' options with these windows, smoothed over kSmooth.
SurfaceMetricsOptions smoothed_options(const Windows& w) {
  SurfaceMetricsOptions o;
  o.smoothing_half_width_m = kSmooth;
  return with_windows(o, w);
}

}  // namespace

TEST(Windows, PlacedFromTheGeometry) {
  const FaultGeometry g = geometry(60, false, -0.15, 0.85);
  EXPECT_NEAR(emergence_distance_m(g), kH / std::tan(std::numbers::pi / 3), 1e-15);
  const Windows w = place_windows(g);
  // far field: H / tan 60 + 1.0 H to wall 3 - 0.25 H
  EXPECT_NEAR(w.far_field.x_min_m, 0.2 / std::sqrt(3.0) + 0.2, 1e-12);
  EXPECT_NEAR(w.far_field.x_max_m, 0.85 - 0.05, 1e-12);
  // plateau: 0.1 H past wall 4 moved in by T / tan 60, to -0.3 H
  EXPECT_NEAR(w.plateau.x_min_m, -0.15 + 0.05 / std::sqrt(3.0) + 0.02, 1e-12);
  EXPECT_NEAR(w.plateau.x_max_m, -0.06, 1e-12);
  EXPECT_TRUE(w.far_field.fits);
  EXPECT_TRUE(w.plateau.fits);
  // a shallower fault emerges farther out: 45 degrees needs a longer footwall
  const BoxNeed n60 = box_needed(g), n45 = box_needed(geometry(45, false, -0.15, 0.85));
  EXPECT_NEAR(n60.box_right_m, 0.2 / std::sqrt(3.0) + 0.2 * 1.35, 1e-12);
  EXPECT_NEAR(n45.box_right_m, 0.2 + 0.2 * 1.35, 1e-12);
  EXPECT_NEAR(n45.box_left_m, -0.06 - 0.02 - 0.02 - 0.05, 1e-12);
  // a normal block moves wall 4 away: no inward move, but the active wedge's clearance
  const BoxNeed nn = box_needed(geometry(60, true, -0.15, 0.85));
  EXPECT_NEAR(nn.box_left_m, -0.1 - 0.02 - 0.12, 1e-12);
  // the 500 mm box of the old default example: no far-field window at 60 degrees
  EXPECT_FALSE(place_windows(geometry(60, false, -0.15, 0.35)).far_field.fits);
}

TEST(Windows, AReverseScarpInALongBoxReachesBoth) {
  const FaultGeometry g = geometry(60, false, -0.15, 0.85);
  const std::vector<double> x = samples(-0.15, 0.85, 0.002);
  const std::vector<double> dy = scarp_profile(x, kT, 0.13, 0.03, false);
  const Windows w = check_windows(place_windows(g), g, x, dy, kT, kSmooth, kDmax);
  EXPECT_TRUE(w.far_field.reached) << w.far_field.reason;
  EXPECT_TRUE(w.plateau.reached) << w.plateau.reason;
  EXPECT_NEAR(w.far_field.level_m, 0.0, 1e-6);
  EXPECT_NEAR(w.plateau.level_m, kT, 1e-6);
  const SurfaceMetrics m = only_measured(surface_metrics(x, dy, smoothed_options(w)), w);
  EXPECT_NEAR(m.plateau_uplift_m, kT, 1e-6);
  EXPECT_NEAR(m.scarp_x_m, 0.13, 0.0021);
  EXPECT_LT(m.max_slope, 0.0);  // the surface falls toward the footwall
  EXPECT_TRUE(box_advice(g, w).empty());
}

TEST(Windows, ABoxTooShortGivesNullMetricsAndTheBoxThatWouldDo) {
  // a 45 degree fault in the old 500 mm box: its scarp at 240 mm, past the far-field window's
  // old fixed place (175..300 mm) and where the placed window cannot fit
  const FaultGeometry g = geometry(45, false, -0.15, 0.35);
  const std::vector<double> x = samples(-0.15, 0.35, 0.002);
  const std::vector<double> dy = scarp_profile(x, kT, 0.24, 0.03, false);
  const Windows w = check_windows(place_windows(g), g, x, dy, kT, kSmooth, kDmax);
  EXPECT_FALSE(w.far_field.fits);
  EXPECT_FALSE(w.far_field.reached);
  SurfaceMetricsOptions o;  // the old fixed windows
  o.smoothing_half_width_m = kSmooth;
  o.plateau_x_min_m = -0.13, o.plateau_x_max_m = -0.09;
  o.far_field_x_min_m = 0.175, o.far_field_x_max_m = 0.30;
  const SurfaceMetrics raw = surface_metrics(x, dy, o);
  EXPECT_TRUE(std::isfinite(raw.footwall_level_m));  // a number, but not a measurement
  EXPECT_GT(raw.footwall_level_m, 0.2 * kT);
  const SurfaceMetrics m = only_measured(raw, w);
  for (double v : {m.footwall_level_m, m.plateau_uplift_m, m.scarp_x_m, m.max_slope,
                   m.max_slope_deg, m.zone_start_x_m, m.zone_end_x_m, m.zone_width_m,
                   m.equivalent_width_m})
    EXPECT_TRUE(std::isnan(v));
  const std::string why = box_advice(g, w);
  EXPECT_NE(why.find("far field not reached"), std::string::npos) << why;
  EXPECT_NE(why.find("box_right_m >= 0.470"), std::string::npos) << why;
}

TEST(Windows, AFarFieldThatStillRisesIsNotReached) {
  // the box is long enough on paper, but the footwall still rises across the window (a bulge
  // wider than the estimate): not flat, not reached
  const FaultGeometry g = geometry(60, false, -0.15, 0.85);
  const std::vector<double> x = samples(-0.15, 0.85, 0.002);
  std::vector<double> dy = scarp_profile(x, kT, 0.13, 0.03, false);
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] > 0.2) dy[k] += 0.012 * (0.85 - x[k]) / 0.65;  // 12 mm at 200 mm down to 0
  const Windows w = check_windows(place_windows(g), g, x, dy, kT, kSmooth, kDmax);
  EXPECT_FALSE(w.far_field.reached);
  EXPECT_TRUE(w.plateau.reached);
  EXPECT_NE(w.far_field.reason.find("not flat"), std::string::npos) << w.far_field.reason;
}

TEST(Windows, AFarFieldAtZeroThatLeansIsNotReached) {
  // its median is 0, but it leans by 8 mm across the window: a trend, not flat
  const FaultGeometry g = geometry(60, false, -0.15, 0.85);
  const std::vector<double> x = samples(-0.15, 0.85, 0.002);
  std::vector<double> dy = scarp_profile(x, kT, 0.13, 0.03, false);
  const Windows placed = place_windows(g);
  const double mid = 0.5 * (placed.far_field.x_min_m + placed.far_field.x_max_m);
  const double span = placed.far_field.x_max_m - placed.far_field.x_min_m;
  for (std::size_t k = 0; k < x.size(); ++k)
    if (x[k] >= placed.far_field.x_min_m) dy[k] += 0.008 * (mid - x[k]) / span;
  const Windows w = check_windows(placed, g, x, dy, kT, kSmooth, kDmax);
  EXPECT_NEAR(w.far_field.level_m, 0.0, 2e-4);
  EXPECT_GT(std::fabs(w.far_field.trend_m), 0.003);
  EXPECT_FALSE(w.far_field.reached);
}

TEST(Windows, ANormalFaultProfileGivesThePlateauBelowZero) {
  const FaultGeometry g = geometry(60, true, -0.30, 0.85);
  const std::vector<double> x = samples(-0.30, 0.85, 0.002);
  const std::vector<double> dy = scarp_profile(x, kT, 0.08, 0.025, true);
  const Windows w = check_windows(place_windows(g), g, x, dy, kT, kSmooth, kDmax);
  EXPECT_TRUE(w.plateau.reached) << w.plateau.reason;
  EXPECT_TRUE(w.far_field.reached) << w.far_field.reason;
  EXPECT_NEAR(w.plateau.level_m, -kT, 1e-6);
  const SurfaceMetrics m = only_measured(surface_metrics(x, dy, smoothed_options(w)), w);
  EXPECT_NEAR(m.plateau_uplift_m, -kT, 1e-6);  // a subsidence
  EXPECT_NEAR(m.scarp_x_m, 0.08, 0.0021);
  EXPECT_GT(m.max_slope, 0.0);  // the surface rises toward the footwall
  // the zone straddles the scarp, its hanging-wall edge on the left
  EXPECT_LT(m.zone_start_x_m, 0.08);
  EXPECT_GT(m.zone_end_x_m, 0.08);
  // with a reverse expectation the same profile's plateau is not where it should be
  FaultGeometry rev = g;
  rev.normal = false;
  const Windows wr = check_windows(place_windows(rev), rev, x, dy, kT, kSmooth, kDmax);
  EXPECT_FALSE(wr.plateau.reached);
}
