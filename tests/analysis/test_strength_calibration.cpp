// The strength calibration's pick and interpolation on constructed grids whose answers are
// worked by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "analysis/strength_calibration.h"

using namespace scarp::analysis;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// a mu_r sweep at one friction: phi rises 30 -> 44, psi rises 15 -> 28 (as disks do)
std::vector<StrengthPoint> sweep() {
  return {{0.73, 0.0, 30.0, 15.0}, {0.73, 0.1, 35.0, 18.0}, {0.73, 0.2, 38.5, 22.0},
          {0.73, 0.3, 41.2, 25.0}, {0.73, 0.5, 44.0, 28.0}};
}
}  // namespace

TEST(StrengthPick, StrengthFirstThenDilation) {
  const auto p = sweep();
  // only mu_r = 0.3 is within 1 deg of 41: picked although mu_r = 0 has the nearer dilation
  const StrengthPick k = pick_strength(p, 41.0, 6.0, 1.0);
  ASSERT_TRUE(k.found);
  EXPECT_TRUE(k.within_tolerance);
  EXPECT_EQ(k.index, 3u);
  EXPECT_NE(k.why.find("within 1°"), std::string::npos) << k.why;
  // a wider tolerance admits 0.2 (38.5) and 0.5 (44.0 is 3 away: no) -> 0.2 has psi nearer 6
  EXPECT_EQ(pick_strength(p, 41.0, 6.0, 2.6).index, 2u);
}

TEST(StrengthPick, AmongEqualStrengthsTheNearerDilationWins) {
  // a friction sweep at one mu_r: two points reach 41 within tolerance, the lower-mu one
  // dilates less
  const std::vector<StrengthPoint> p = {
      {0.5, 0.3, 40.6, 19.0}, {0.73, 0.3, 41.2, 25.0}, {1.0, 0.3, 43.5, 27.0}};
  const StrengthPick k = pick_strength(p, 41.0, 6.0, 1.0);
  ASSERT_TRUE(k.found);
  EXPECT_EQ(k.index, 0u);
  // equal dilation distance: the nearer peak wins; equal both: the first
  const std::vector<StrengthPoint> q = {{0.5, 0.3, 40.5, 10.0}, {0.6, 0.3, 41.2, 2.0},
                                        {0.7, 0.3, 41.2, 2.0}};
  EXPECT_EQ(pick_strength(q, 41.0, 6.0, 1.0).index, 1u);
}

TEST(StrengthPick, NoneWithinToleranceGivesTheNearestPeakAndSaysSo) {
  const std::vector<StrengthPoint> p = {{0.73, 0.0, 30.0, 15.0}, {0.73, 0.1, 35.0, 18.0}};
  const StrengthPick k = pick_strength(p, 41.0, 6.0, 1.0);
  ASSERT_TRUE(k.found);
  EXPECT_FALSE(k.within_tolerance);
  EXPECT_EQ(k.index, 1u);
  EXPECT_NE(k.why.find("no point's peak friction angle is within"), std::string::npos) << k.why;
}

TEST(StrengthPick, UnmeasuredPointsAreNeverPicked) {
  const std::vector<StrengthPoint> p = {{0.73, 0.3, kNaN, 6.0}, {0.73, 0.2, 41.0, kNaN},
                                        {0.73, 0.0, 30.0, 15.0}};
  const StrengthPick k = pick_strength(p, 41.0, 6.0, 1.0);
  ASSERT_TRUE(k.found);
  EXPECT_EQ(k.index, 2u);
  const std::vector<StrengthPoint> none = {{0.73, 0.3, kNaN, kNaN}};
  EXPECT_FALSE(pick_strength(none, 41.0, 6.0, 1.0).found);
  EXPECT_FALSE(pick_strength({}, 41.0, 6.0, 1.0).found);
}

TEST(StrengthInterpolation, LinearOnTheBracketingSegment) {
  const auto p = sweep();
  // 41 lies between 38.5 (0.2) and 41.2 (0.3): 0.2 + 0.1 * 2.5 / 2.7
  const Interpolated r = rolling_friction_for_peak(p, 0.73, 41.0);
  EXPECT_TRUE(r.missing.empty()) << r.missing;
  EXPECT_NEAR(r.value, 0.2 + 0.1 * 2.5 / 2.7, 1e-12);
  // a grid point exactly at the target, and grid order not sorted
  std::vector<StrengthPoint> shuffled = {p[4], p[0], p[2], p[1], p[3]};
  EXPECT_DOUBLE_EQ(rolling_friction_for_peak(shuffled, 0.73, 35.0).value, 0.1);
  EXPECT_NEAR(rolling_friction_for_peak(shuffled, 0.73, 32.5).value, 0.05, 1e-12);
}

TEST(StrengthInterpolation, NotExtrapolated) {
  const auto p = sweep();
  const Interpolated hi = rolling_friction_for_peak(p, 0.73, 46.0);
  EXPECT_TRUE(std::isnan(hi.value));
  EXPECT_NE(hi.missing.find("do not reach 46°"), std::string::npos) << hi.missing;
  EXPECT_TRUE(std::isnan(rolling_friction_for_peak(p, 0.73, 25.0).value));
  const Interpolated other = rolling_friction_for_peak(p, 0.5, 41.0);
  EXPECT_TRUE(std::isnan(other.value));
  EXPECT_NE(other.missing.find("no measured point at friction 0.5"), std::string::npos);
}
