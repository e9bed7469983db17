#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "analysis/curvature.h"

using namespace scarp::analysis;

namespace {
// deterministic noise in [-1, 1]
double noise(std::uint64_t& s) {
  s = s * 6364136223846793005ull + 1442695040888963407ull;
  return static_cast<double>(s >> 11) / static_cast<double>(1ull << 53) * 2.0 - 1.0;
}
// a layer stepping down from y0 + u (x < x1) to y0 (x > x2), linear between
double step(double x, double x1, double x2, double y0, double u) {
  if (x <= x1) return y0 + u;
  if (x >= x2) return y0;
  return y0 + u * (x2 - x) / (x2 - x1);
}
}  // namespace

TEST(Curvature, ParabolaRadiusAtVertexIsOneOverTwoA) {
  const double a = 2.0, x0 = 0.013;
  const auto x = uniform_samples(-0.1, 0.1, 0.002);
  std::vector<double> y;
  for (double v : x) y.push_back(0.2 + a * (v - x0) * (v - x0));
  for (Weighting w : {Weighting::Tricube, Weighting::Uniform}) {
    const LocalFit f = local_quadratic(x, y, x0, 0.02, w);
    ASSERT_TRUE(f.ok);
    EXPECT_NEAR(f.value, 0.2, 1e-12);
    EXPECT_NEAR(f.slope, 0.0, 1e-10);
    EXPECT_NEAR(f.second, 2 * a, 1e-8);
    EXPECT_NEAR(radius_of_curvature_m(f.slope, f.second), 1.0 / (2 * a), 1e-9);
    EXPECT_GT(curvature_1_m(f.slope, f.second), 0.0);  // concave up
  }
  // away from the vertex: R = (1 + y'^2)^1.5 / |y''| with y' = 2a(x - x0)
  const CurvatureProfile c = curvature_profile(x, y, 0.01);
  for (std::size_t k = 10; k + 10 < x.size(); k += 7) {
    const double yp = 2 * a * (x[k] - x0);
    EXPECT_NEAR(c.radius_m[k], std::pow(1 + yp * yp, 1.5) / (2 * a), 1e-7);
  }
}

TEST(Curvature, CircleArc) {
  const double R = 0.5;
  const auto x = uniform_samples(-0.1, 0.1, 0.001);
  std::vector<double> y;
  for (double v : x) y.push_back(std::sqrt(R * R - v * v));
  const CurvatureProfile c = curvature_profile(x, y, 0.01);
  for (std::size_t k = 20; k + 20 < x.size(); k += 10) {
    EXPECT_NEAR(c.curvature_1_m[k], -1.0 / R, 2e-3);  // concave down
    EXPECT_NEAR(c.radius_m[k], R, 1e-3);
  }
  EXPECT_TRUE(std::isinf(radius_of_curvature_m(0.3, 0.0)));
}

TEST(Curvature, FitNeedsThreePointsAndSortedInput) {
  std::vector<double> x = {0, 1, 2, 3}, y = {0, kNaN, kNaN, 3};
  EXPECT_FALSE(local_quadratic(x, y, 1.5, 5.0).ok);
  std::vector<double> xu = {0, 2, 1}, yu = {0, 1, 2};
  EXPECT_THROW(local_quadratic(xu, yu, 1, 1), std::invalid_argument);
  EXPECT_THROW(local_quadratic(x, y, 1, 0), std::invalid_argument);
}

TEST(Curvature, StepLayerHingesAtTheCorners) {
  const double x1 = -0.031, x2 = 0.017;  // corners (not on the sample grid)
  const auto x = uniform_samples(-0.15, 0.4, 0.002);
  std::vector<double> y;
  for (double v : x) y.push_back(step(v, x1, x2, 0.1, 0.02));
  const HingePair h = find_hinges(x, y);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.hanging_wall.x_m, x1, 1e-3);
  EXPECT_NEAR(h.footwall.x_m, x2, 1e-3);
  EXPECT_LT(h.hanging_wall.curvature_1_m, 0.0);
  EXPECT_GT(h.footwall.curvature_1_m, 0.0);
  EXPECT_NEAR(h.hanging_wall.y_m, 0.12, 1e-3);
  EXPECT_NEAR(h.footwall.y_m, 0.10, 1e-3);
  EXPECT_GT(h.hanging_wall.radius_m, 0.0);
}

TEST(Curvature, NoisyStepStillFindsTheHinges) {
  const double x1 = -0.04, x2 = 0.01;
  const auto x = uniform_samples(-0.15, 0.4, 0.002);
  std::vector<double> y;
  std::uint64_t s = 7;
  for (double v : x) y.push_back(step(v, x1, x2, 0.1, 0.01) + 2e-4 * noise(s));
  HingeOptions o;
  o.half_width_m = 0.012;
  const HingePair h = find_hinges(x, y, o);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.hanging_wall.x_m, x1, 4e-3);
  EXPECT_NEAR(h.footwall.x_m, x2, 4e-3);
}

TEST(Curvature, FlatLayerHasNoHingesWithARadiusLimit) {
  const auto x = uniform_samples(-0.15, 0.4, 0.002);
  std::vector<double> y;
  std::uint64_t s = 3;
  for (std::size_t k = 0; k < x.size(); ++k) y.push_back(0.1 + 1e-5 * noise(s));
  HingeOptions o;
  o.max_radius_m = 0.3;  // hinges must bend tighter than 0.3 m (a 10 mm step: ~0.05 m)
  const HingePair h = find_hinges(x, y, o);
  EXPECT_FALSE(h.hanging_wall.found);
  EXPECT_FALSE(h.footwall.found);
}

TEST(Curvature, SensesSwapForARisingLayerAndSearchWindowApplies) {
  const auto x = uniform_samples(-0.15, 0.4, 0.002);
  std::vector<double> y;
  for (double v : x) y.push_back(0.12 - step(v, -0.02, 0.03, 0.0, 0.02));  // rises with x
  HingeOptions o;
  EXPECT_FALSE(find_hinges(x, y, o).found());  // wrong order for a reverse-fault monocline
  o.left_hinge_concave_down = false;
  const HingePair h = find_hinges(x, y, o);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.hanging_wall.x_m, -0.02, 1e-3);
  EXPECT_NEAR(h.footwall.x_m, 0.03, 1e-3);
  // only one hinge inside the search window
  o.x_max_m = 0.0;
  const HingePair one = find_hinges(x, y, o);
  EXPECT_TRUE(one.hanging_wall.found);
  EXPECT_FALSE(one.footwall.found);
}

TEST(Curvature, StrongestPairWins) {
  // a weak monocline far left and a strong one near the tip
  const auto x = uniform_samples(-0.15, 0.4, 0.002);
  std::vector<double> y;
  for (double v : x)
    y.push_back(step(v, -0.13, -0.07, 0.0, 0.001) + step(v, -0.01, 0.03, 0.1, 0.02));
  const HingePair h = find_hinges(x, y);
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.hanging_wall.x_m, -0.01, 1e-3);
  EXPECT_NEAR(h.footwall.x_m, 0.03, 1e-3);
}

TEST(Curvature, ScatteredPointsOnAGrid) {
  // a parabola sampled at irregular, repeated x: exact at every grid point
  std::vector<double> x, y;
  for (int k = 0; k < 300; ++k) {
    const double v = -0.1 + 0.2 * ((k * 37) % 300) / 300.0;
    x.push_back(v);
  }
  std::sort(x.begin(), x.end());
  x[100] = x[101];  // a repeat
  for (double v : x) y.push_back(-3.0 * v * v + 0.1 * v + 0.2);
  const auto grid = uniform_samples(-0.08, 0.08, 0.01);
  const CurvatureProfile c = curvature_profile_at(x, y, grid, 0.015);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    EXPECT_NEAR(c.second_1_m[k], -6.0, 1e-7);
    EXPECT_NEAR(c.slope[k], -6.0 * grid[k] + 0.1, 1e-9);
  }
  std::vector<double> bad = {0.0, 0.0};
  EXPECT_THROW(curvature_profile_at(x, y, bad, 0.01), std::invalid_argument);
  // a step through scattered points
  std::vector<double> xs, ys;
  for (int k = 0; k < 400; ++k) {
    xs.push_back(-0.15 + 0.55 * k / 400.0);
    ys.push_back(step(xs.back(), -0.02, 0.03, 0.1, 0.01));
  }
  const HingePair h = find_hinges(xs, ys, uniform_samples(-0.15, 0.4, 0.001), HingeOptions{});
  ASSERT_TRUE(h.found());
  EXPECT_NEAR(h.hanging_wall.x_m, -0.02, 1e-3);
  EXPECT_NEAR(h.footwall.x_m, 0.03, 1e-3);
}
