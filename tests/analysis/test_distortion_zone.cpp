#include <gtest/gtest.h>

#include "analysis/distortion_zone.h"

using namespace scarp::analysis;

namespace {
double step(double x, double x1, double x2, double y0, double u) {
  if (x <= x1) return y0 + u;
  if (x >= x2) return y0;
  return y0 + u * (x2 - x) / (x2 - x1);
}
}  // namespace

// A tilted band of known width W and dip theta: every layer at elevation y_k steps down by u
// between x = y/tan(theta) - W/2 and y/tan(theta) + W/2.
TEST(DistortionZone, TiltedBandOfKnownWidthAndDip) {
  const double W = 0.03, theta = deg_to_rad(60.0), u = 0.015;
  const auto x = uniform_samples(-0.15, 0.5, 0.002);
  std::vector<LayerHinges> layers;
  for (int k = 1; k <= 10; ++k) {
    const double yk = 0.02 * k, xc = yk / std::tan(theta);
    std::vector<double> y;
    for (double v : x) y.push_back(step(v, xc - W / 2, xc + W / 2, yk, u));
    LayerHinges l;
    l.tag = k;
    l.elevation_m = yk;
    l.hinges = find_hinges(x, y);
    layers.push_back(l);
  }
  const DistortionZone z = distortion_zone(layers);
  ASSERT_EQ(z.levels.size(), 10u);
  for (const ZoneLevel& v : z.levels) {
    const double xc = v.elevation_m / std::tan(theta);
    EXPECT_NEAR(v.width_m, W, 2e-3);
    EXPECT_NEAR(v.upper_x_m, xc - W / 2, 1e-3);
    EXPECT_NEAR(v.lower_x_m, xc + W / 2, 1e-3);
    EXPECT_NEAR(v.upper_y_m, v.elevation_m + u, 1e-3);
    EXPECT_NEAR(v.lower_y_m, v.elevation_m, 1e-3);
    EXPECT_NEAR(v.centre_x_m, xc, 1e-3);
  }
  EXPECT_NEAR(z.mean_width_m, W, 2e-3);
  EXPECT_NEAR(z.near_surface_dip_deg, 60.0, 1.0);
  EXPECT_EQ(z.levels.back().tag, 10);
  // bounds between layers: the upper bound runs through (y/tan - W/2, y + u)
  const double yq = 0.13 + u;
  EXPECT_NEAR(bound_x_at(z, true, yq), 0.13 / std::tan(theta) - W / 2, 1.5e-3);
  // at one elevation the bounds are W + u / tan(theta) apart horizontally
  EXPECT_NEAR(zone_width_at(z, 0.11 + u / 2), W + u / std::tan(theta), 3e-3);
  EXPECT_NEAR(z.levels[4].band_width_m, W + u / std::tan(theta), 3e-3);
  EXPECT_TRUE(std::isnan(z.levels[0].band_width_m));  // lowest centre: below the upper bound
  EXPECT_NEAR(z.mean_band_width_m, W + u / std::tan(theta), 3e-3);
  EXPECT_TRUE(std::isnan(bound_x_at(z, true, 0.5)));
}

TEST(DistortionZone, RuptureCurvingOverTheFootwallFlattensTheNearSurfaceDip) {
  // centres on x = y/tan(60) below 0.14 m, then along a 45 degree line above it
  std::vector<LayerHinges> layers;
  for (int k = 1; k <= 10; ++k) {
    const double yk = 0.02 * k;
    const double xc = yk <= 0.14 ? yk / std::tan(deg_to_rad(60))
                                 : 0.14 / std::tan(deg_to_rad(60)) + (yk - 0.14);
    LayerHinges l;
    l.tag = k;
    l.elevation_m = yk;
    l.hinges.hanging_wall = Hinge{true, xc - 0.01, yk, -10.0, 0.1, 0};
    l.hinges.footwall = Hinge{true, xc + 0.01, yk, 10.0, 0.1, 0};
    layers.push_back(l);
  }
  layers[4].hinges.footwall.found = false;  // a layer with one hinge only is left out
  const DistortionZone z = distortion_zone(layers, 3);
  EXPECT_EQ(z.levels.size(), 9u);
  EXPECT_NEAR(z.near_surface_dip_deg, 45.0, 1e-9);
  EXPECT_NEAR(distortion_zone(layers, 2).near_surface_dip_deg, 45.0, 1e-9);
  EXPECT_TRUE(std::isnan(distortion_zone(std::vector<LayerHinges>{}).near_surface_dip_deg));
  // the surface layer's hanging-wall hinge far back over the hanging wall makes the line lean
  // back (> 90): no dip of a rupture, so not found (never a number outside (0, 90)); left out
  // by dip_max_elevation_m, the dip is that of the layers below
  // (with the bounds' continuity rule off: with it on, that hinge is set aside first)
  layers[9].hinges.hanging_wall.x_m -= 0.15;
  ContinuityOptions off;
  off.enabled = false;
  const DistortionZone back = distortion_zone(layers, 3, kInf, off);
  EXPECT_TRUE(std::isnan(back.near_surface_dip_deg));
  EXPECT_NE(back.dip_not_found.find("outside (0, 90)"), std::string::npos) << back.dip_not_found;
  EXPECT_TRUE(distortion_zone(layers, 3, 0.19, off).dip_not_found.empty());
  EXPECT_NEAR(distortion_zone(layers, 3, 0.19, off).near_surface_dip_deg, 45.0, 1e-9);
  // layers 8, 7 and 6 (0.16, 0.14, 0.12 m): one of them on the 60 degree part
  const double d3 = distortion_zone(layers, 3, 0.17, off).near_surface_dip_deg;
  EXPECT_GT(d3, 45.0);
  EXPECT_LT(d3, 60.0);
  EXPECT_EQ(distortion_zone(layers, 3, 0.19, off).levels.size(), 9u);  // the bounds keep every layer
  // with the rule on, the top layer's jump back of 150 mm is set aside (and no other level) and
  // the dip is the 45 degrees of the layers below it
  const DistortionZone kept = distortion_zone(layers, 3);
  ASSERT_EQ(kept.set_aside.size(), 1u);
  EXPECT_EQ(kept.set_aside[0].tag, 10);
  EXPECT_NEAR(kept.near_surface_dip_deg, 45.0, 1e-9);
}

TEST(DistortionZone, LayerHingesFromShapes) {
  const auto x = uniform_samples(-0.15, 0.5, 0.003);
  std::vector<LayerShape> now, initial;
  for (int k = 1; k <= 3; ++k) {
    LayerShape s, s0;
    s.tag = s0.tag = k;
    s.x_m = s0.x_m = x;
    for (double v : x) {
      s.y_m.push_back(step(v, -0.02 + 0.01 * k, 0.02 + 0.01 * k, 0.05 * k, 0.01));
      s0.y_m.push_back(0.05 * k);
    }
    s.y_m[60] = kNaN;  // a gap is filled before the curvature
    s.mean_y_m = 0.05 * k + 0.005;
    s0.mean_y_m = 0.05 * k;
    now.push_back(s);
    initial.push_back(s0);
  }
  const auto lh = layer_hinges(now, initial);
  ASSERT_EQ(lh.size(), 3u);
  for (int k = 1; k <= 3; ++k) {
    const LayerHinges& l = lh[static_cast<std::size_t>(k - 1)];
    EXPECT_EQ(l.tag, k);
    EXPECT_DOUBLE_EQ(l.elevation_m, 0.05 * k);
    ASSERT_TRUE(l.hinges.found());
    EXPECT_NEAR(l.hinges.hanging_wall.x_m, -0.02 + 0.01 * k, 1.5e-3);
    EXPECT_NEAR(l.hinges.footwall.x_m, 0.02 + 0.01 * k, 1.5e-3);
  }
}

namespace {
// Increments: broad (buried fault) up to 10 mm of throw, localised above.
struct Sequence {
  std::vector<double> x, throws;
  std::vector<std::vector<double>> profiles;
};
Sequence make_sequence(double broad_until_m, int spoil_index = -1) {
  Sequence s;
  s.x = uniform_samples(-0.15, 0.85, 0.002);
  std::vector<double> dy(s.x.size(), 0.0);
  const double dh = 0.0025;
  for (int k = 1; k <= 10; ++k) {
    const double h = dh * k;
    const bool broad = h <= broad_until_m + 1e-12 || k == spoil_index;
    const double w = broad ? 0.1 : 0.005, xc = broad ? 0.0 : 0.02;
    for (std::size_t q = 0; q < s.x.size(); ++q)
      dy[q] += 0.5 * dh * (1.0 - std::tanh((s.x[q] - xc) / w));
    s.throws.push_back(h);
    s.profiles.push_back(dy);
  }
  return s;
}
}  // namespace

TEST(DistortionZone, ThrowAtWhichTheRuptureReachesTheSurface) {
  const Sequence s = make_sequence(0.010);
  OutcropOptions o;
  o.metrics.smoothing_half_width_m = 0.004;
  const OutcropResult r = rupture_outcrop_throw(s.throws, s.x, s.profiles, o);
  ASSERT_TRUE(r.reached);
  EXPECT_NEAR(r.throw_m, 0.0125, 1e-12);
  EXPECT_EQ(r.index, 4u);
  EXPECT_GT(r.increment_width_m[0], 0.15);  // ~ 0.9 * 2w of the broad increment
  EXPECT_NEAR(r.increment_width_m[6], 0.010, 1e-3);  // 2w of the sharp one
  // a broad increment after the first localised one: with persist, outcrop moves past it
  const Sequence t = make_sequence(0.010, 7);
  EXPECT_NEAR(rupture_outcrop_throw(t.throws, t.x, t.profiles, o).throw_m, 0.020, 1e-12);
  o.persist = false;
  EXPECT_NEAR(rupture_outcrop_throw(t.throws, t.x, t.profiles, o).throw_m, 0.0125, 1e-12);
  // never localised
  const Sequence b = make_sequence(1.0);
  EXPECT_FALSE(rupture_outcrop_throw(b.throws, b.x, b.profiles, o).reached);
}

TEST(DistortionZone, FirstThrowSlopeExceeds) {
  const Sequence s = make_sequence(0.010);
  SurfaceMetricsOptions o;
  o.smoothing_half_width_m = 0.004;
  // broad part: max slope = h / (2 * 0.1); at 10 mm: 0.05 (2.9 deg); the first sharp increment
  // adds 2.5 mm / 0.01 = 0.25
  EXPECT_NEAR(first_throw_slope_exceeds(s.throws, s.x, s.profiles, 10.0, o), 0.0125, 1e-12);
  EXPECT_NEAR(first_throw_slope_exceeds(s.throws, s.x, s.profiles, 2.0, o), 0.0075, 1e-12);
  EXPECT_TRUE(std::isnan(first_throw_slope_exceeds(s.throws, s.x, s.profiles, 89.0, o)));
  std::vector<double> bad = {0.01, 0.005};
  EXPECT_THROW(first_throw_slope_exceeds(bad, s.x, std::span(s.profiles).first(2), 10.0, o),
               std::invalid_argument);
}

namespace {
// Layers whose hinges are given directly: upper at x_up(k), lower 30 mm beyond, 20 mm apart.
std::vector<LayerHinges> given_hinges(const std::vector<double>& x_up, double uplift = 0.01) {
  std::vector<LayerHinges> layers;
  for (std::size_t k = 0; k < x_up.size(); ++k) {
    LayerHinges l;
    l.tag = static_cast<int>(k + 1);
    l.elevation_m = 0.02 * static_cast<double>(k + 1);
    l.hinges.hanging_wall.found = l.hinges.footwall.found = true;
    l.hinges.hanging_wall.x_m = x_up[k];
    l.hinges.hanging_wall.y_m = l.elevation_m + uplift;
    l.hinges.footwall.x_m = x_up[k] + 0.03;
    l.hinges.footwall.y_m = l.elevation_m;
    layers.push_back(l);
  }
  return layers;
}
}  // namespace

// The case: the hanging-wall hinge at 110 mm on the layers around one at 140 mm (a
// secondary bend picked on one layer): that level is set aside, the rest keep a 30 mm width.
TEST(DistortionZone, AHingeThatJumpsAwayAndBackIsSetAside) {
  std::vector<double> x;
  for (int k = 0; k < 9; ++k) x.push_back(0.10 + 0.0115 * k);  // a 60 degree bound
  x[4] += 0.030;                                               // one layer's hinge 30 mm off
  const DistortionZone z = distortion_zone(given_hinges(x));
  ASSERT_EQ(z.set_aside.size(), 1u);
  EXPECT_EQ(z.set_aside[0].tag, 5);
  EXPECT_TRUE(z.set_aside[0].upper);
  EXPECT_NEAR(z.set_aside[0].residual_m, 0.030 - 0.0115, 1e-9);  // beyond the layer above
  EXPECT_DOUBLE_EQ(z.set_aside[0].tolerance_m, 0.015);
  ASSERT_EQ(z.levels.size(), 8u);
  for (const ZoneLevel& v : z.levels) EXPECT_NE(v.tag, 5);
  // the same layer with the footwall-side hinge off instead: the lower bound's outlier
  std::vector<LayerHinges> l2 = given_hinges(std::vector<double>(x.begin(), x.end()));
  l2[4].hinges.hanging_wall.x_m -= 0.030;  // back in line
  l2[4].hinges.footwall.x_m -= 0.030 + 0.035;  // 35 mm short of its bound
  const DistortionZone z2 = distortion_zone(l2);
  ASSERT_EQ(z2.set_aside.size(), 1u);
  EXPECT_FALSE(z2.set_aside[0].upper);
  EXPECT_NEAR(z2.set_aside[0].residual_m, -(0.035 - 0.0115), 1e-9);
}

// A bound that bends steadily (a band flattening toward the surface) and one with grain-scale
// scatter (+-3 mm) lose no level; a jump back is set aside, inside or at the top.
TEST(DistortionZone, SmoothOrScatteredBoundsKeepEveryLevel) {
  std::vector<double> curved, scattered;
  for (int k = 0; k < 10; ++k) {
    curved.push_back(0.10 + 0.01 * k + 0.0015 * k * k);           // steadily flatter
    scattered.push_back(0.10 + 0.0115 * k + (k % 2 ? 0.003 : -0.003));  // +-3 mm
  }
  EXPECT_TRUE(distortion_zone(given_hinges(curved)).set_aside.empty());
  EXPECT_TRUE(distortion_zone(given_hinges(scattered)).set_aside.empty());
  EXPECT_EQ(distortion_zone(given_hinges(curved)).levels.size(), 10u);
  // the case in a steadily flattening bound: one layer back at the hinge of the layer
  // below it and 20 mm more; at the top level the same jump back is an outlier too
  std::vector<double> top = curved;
  top[8] = top[6] - 0.02;  // back beyond the layer below it
  const DistortionZone z = distortion_zone(given_hinges(top));
  ASSERT_EQ(z.set_aside.size(), 1u);
  EXPECT_EQ(z.set_aside[0].tag, 9);
  std::vector<double> end = curved;
  end[9] = end[7] - 0.02;  // (further back than the level below it: the top level is the outlier)
  const DistortionZone ze = distortion_zone(given_hinges(end));
  ASSERT_EQ(ze.set_aside.size(), 1u);
  EXPECT_EQ(ze.set_aside[0].tag, 10);
  // off: every level stays
  ContinuityOptions off;
  off.enabled = false;
  EXPECT_EQ(distortion_zone(given_hinges(top), 3, kInf, off).levels.size(), 10u);
  // three levels: nothing to compare with, nothing set aside
  EXPECT_TRUE(distortion_zone(given_hinges({0.1, 0.2, 0.1})).set_aside.empty());
}
