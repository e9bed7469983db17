#include <gtest/gtest.h>

#include "analysis/profile.h"

using namespace scarp::analysis;

TEST(Profile, UniformSamplesAreExactMultiples) {
  const auto x = uniform_samples(-0.15, 0.85, 0.002);
  ASSERT_EQ(x.size(), 501u);
  EXPECT_DOUBLE_EQ(x.front(), -0.15);
  EXPECT_NEAR(x.back(), 0.85, 1e-15);
  EXPECT_DOUBLE_EQ(x[250], -0.15 + 250 * 0.002);
  EXPECT_THROW(uniform_samples(0, 1, 0), std::invalid_argument);
  EXPECT_THROW(uniform_samples(1, 0, 0.1), std::invalid_argument);
}

TEST(Profile, FillGapsInterpolatesAndRespectsMaxGap) {
  std::vector<double> x = {0, 1, 2, 3, 4, 5, 6};
  std::vector<double> y = {kNaN, 1, kNaN, kNaN, 4, kNaN, kNaN};
  EXPECT_EQ(fill_gaps(x, y), 5u);
  EXPECT_DOUBLE_EQ(y[0], 1);
  EXPECT_DOUBLE_EQ(y[2], 2);
  EXPECT_DOUBLE_EQ(y[3], 3);
  EXPECT_DOUBLE_EQ(y[5], 4);
  EXPECT_DOUBLE_EQ(y[6], 4);
  std::vector<double> z = {0, kNaN, kNaN, kNaN, 4, kNaN, 6};
  EXPECT_EQ(fill_gaps(x, z, 2.0, false), 1u);  // the 4-wide gap stays, the 2-wide one closes
  EXPECT_TRUE(std::isnan(z[1]));
  EXPECT_DOUBLE_EQ(z[5], 5);
  std::vector<double> none = {kNaN, kNaN, kNaN, kNaN, kNaN, kNaN, kNaN};
  EXPECT_EQ(fill_gaps(x, none), 0u);
}

TEST(Profile, InterpolateSkipsGaps) {
  std::vector<double> x = {0, 1, 2, 3};
  std::vector<double> y = {0, kNaN, 2, 3};
  EXPECT_DOUBLE_EQ(interpolate(x, y, 0.5), 0.5);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 2.0), 2.0);
  EXPECT_DOUBLE_EQ(interpolate(x, y, 2.5), 2.5);
  EXPECT_TRUE(std::isnan(interpolate(x, y, -0.1)));
  EXPECT_TRUE(std::isnan(interpolate(x, y, 3.1)));
}

TEST(Profile, MedianMeanAndWindow) {
  std::vector<double> v = {5, kNaN, 1, 3, 2};
  EXPECT_DOUBLE_EQ(median(v), 2.5);
  EXPECT_DOUBLE_EQ(mean(v), 2.75);
  std::vector<double> x = {0, 1, 2, 3, 4};
  EXPECT_DOUBLE_EQ(median_in_window(x, v, 1.5, 4), 2);
  EXPECT_TRUE(std::isnan(median(std::vector<double>{})));
}

TEST(Profile, LineFitAndRisingAngle) {
  // the fault plane y = x tan(60): x = y / tan(60)
  std::vector<double> y = {0.0, 0.05, 0.1, 0.2};
  std::vector<double> x;
  for (double v : y) x.push_back(0.01 + v / std::tan(deg_to_rad(60)));
  const LineXofY l = fit_line_x_of_y(x, y);
  EXPECT_NEAR(l.a_m, 0.01, 1e-14);
  EXPECT_NEAR(rising_angle_deg(l.b), 60.0, 1e-10);
  EXPECT_NEAR(rising_angle_deg(0.0), 90.0, 1e-12);
  EXPECT_NEAR(rising_angle_deg(-1.0), 135.0, 1e-12);
}

// b is the line y = x on [0, 10]; a lies 1 above it at x = 1, 3 below it at x = 5, has a NaN
// at x = 7 and a sample at x = 12 beyond b's range: two samples count, RMS sqrt((1 + 9) / 2).
TEST(Profile, MisfitInterpolatesBOntoAAndSkipsWhatIsMissing) {
  const std::vector<double> xb = {0, 10}, yb = {0, 10};
  const std::vector<double> xa = {1, 5, 7, 12};
  const std::vector<double> ya = {2, 2, std::nan(""), 12};
  const ProfileMisfit m = profile_misfit(xa, ya, xb, yb);
  EXPECT_EQ(m.points, 2u);
  EXPECT_DOUBLE_EQ(m.rms_m, std::sqrt(5.0));
  EXPECT_DOUBLE_EQ(m.max_abs_m, 3.0);
  // nothing in common: no RMS, not a zero
  const ProfileMisfit none = profile_misfit(std::vector<double>{20}, std::vector<double>{1}, xb, yb);
  EXPECT_EQ(none.points, 0u);
  EXPECT_TRUE(std::isnan(none.rms_m));
  EXPECT_THROW(profile_misfit(xa, yb, xb, yb), std::invalid_argument);
}
