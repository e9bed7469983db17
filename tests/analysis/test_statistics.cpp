// The sweep's ensemble statistics against hand-worked values and published t tables.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/statistics.h"

using namespace scarp::analysis;

TEST(Statistics, StudentTQuantilesMatchTables) {
  // two-sided 95 % critical values (t tables, 4 decimals) and closed forms
  EXPECT_NEAR(student_t_quantile(0.975, 1), 12.7062, 5e-5);  // tan(0.475 pi)
  EXPECT_NEAR(student_t_quantile(0.975, 1), std::tan(0.475 * std::numbers::pi), 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 2), 4.3027, 5e-5);   // closed form for 2 dof: (2p - 1) / sqrt(2 p (1 - p))
  EXPECT_NEAR(student_t_quantile(0.975, 2), 0.95 / std::sqrt(2 * 0.025 * 0.975), 1e-9);
  EXPECT_NEAR(student_t_quantile(0.975, 4), 2.7764, 5e-5);
  EXPECT_NEAR(student_t_quantile(0.975, 10), 2.2281, 5e-5);
  EXPECT_NEAR(student_t_quantile(0.975, 30), 2.0423, 5e-5);
  EXPECT_NEAR(student_t_quantile(0.95, 4), 2.1318, 5e-5);
  EXPECT_NEAR(student_t_quantile(0.975, 1e7), 1.95996, 5e-5);  // the normal limit
  EXPECT_DOUBLE_EQ(student_t_quantile(0.5, 3), 0.0);
  EXPECT_NEAR(student_t_quantile(0.025, 4), -2.7764, 5e-5);
  EXPECT_NEAR(student_t_cdf(2.7764451, 4), 0.975, 1e-7);
  EXPECT_NEAR(student_t_cdf(0, 7), 0.5, 1e-15);
  EXPECT_THROW(student_t_quantile(1.0, 4), std::invalid_argument);
  EXPECT_THROW(student_t_quantile(0.975, 0), std::invalid_argument);
}

TEST(Statistics, SampleStatsByHand) {
  // 2, 4, 4, 4, 5, 5, 7, 9: mean 5, sum of squares 32, sd sqrt(32/7)
  const std::vector<double> v = {2, 4, 4, 4, 5, 5, 7, 9};
  const SampleStats s = sample_stats(v);
  EXPECT_EQ(s.n, 8u);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.sd, std::sqrt(32.0 / 7.0), 1e-14);
  EXPECT_EQ(s.min, 2);
  EXPECT_EQ(s.max, 9);
  const double half = 2.364624251592785 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);  // t(0.975, 7)
  EXPECT_NEAR(s.ci95_low, 5 - half, 1e-9);
  EXPECT_NEAR(s.ci95_high, 5 + half, 1e-9);
  EXPECT_TRUE(s.no_interval.empty());

  // five values: t(0.975, 4) = 2.7764
  const std::vector<double> w = {1, 2, 3, 4, 5};
  const SampleStats t = sample_stats(w);
  EXPECT_NEAR(t.sd, std::sqrt(2.5), 1e-14);
  EXPECT_NEAR(t.ci95_high - t.mean, 2.7764451 * std::sqrt(2.5) / std::sqrt(5.0), 1e-6);
}

TEST(Statistics, OneOrNoValueGivesNoInterval) {
  const std::vector<double> one = {3.5};
  const SampleStats s = sample_stats(one);
  EXPECT_EQ(s.n, 1u);
  EXPECT_EQ(s.mean, 3.5);
  EXPECT_EQ(s.min, 3.5);
  EXPECT_TRUE(std::isnan(s.sd));
  EXPECT_TRUE(std::isnan(s.ci95_low));
  EXPECT_FALSE(s.no_interval.empty());
  const SampleStats e = sample_stats(std::vector<double>{});
  EXPECT_EQ(e.n, 0u);
  EXPECT_TRUE(std::isnan(e.mean));
  EXPECT_FALSE(e.no_interval.empty());
}

// Five beds whose bands are 10 mm wider at 1 g than at 80 g give or take 1 mm, while the beds
// themselves scatter by 20 mm: the paired difference resolves the change that two independent
// intervals cannot.
TEST(Statistics, PairedDifferenceRemovesTheBedScatter) {
  const std::vector<double> bed = {30, 50, 40, 70, 60};
  const std::vector<double> noise = {1, -1, 0.5, -0.5, 0};
  std::vector<double> at1, at80;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    at1.push_back(bed[i] + 10 + noise[i]);
    at80.push_back(bed[i]);
  }
  const SampleStats a = sample_stats(at1), b = sample_stats(at80);
  EXPECT_LT(a.ci95_low, b.ci95_high);  // independent intervals overlap
  const SampleStats d = paired_difference(at1, at80);
  EXPECT_EQ(d.n, 5u);
  EXPECT_NEAR(d.mean, 10.0, 1e-12);
  // sd of the noise: sum of squares 2.5 over 4
  EXPECT_NEAR(d.sd, std::sqrt(2.5 / 4.0), 1e-12);
  EXPECT_NEAR(d.ci95_low, 10.0 - 2.7764451 * std::sqrt(2.5 / 4.0) / std::sqrt(5.0), 1e-6);
  EXPECT_EQ(order_of(d, +1), Order::expected);
  EXPECT_EQ(order_of(d, -1), Order::opposite);
  EXPECT_STREQ(order_name(order_of(d, -1)), "opposite");
}

TEST(Statistics, PairsWithAMissingValueAreLeftOut) {
  const double nan = std::nan("");
  const std::vector<double> a = {5, nan, 7, 9}, b = {4, 3, nan, 6};
  const SampleStats d = paired_difference(a, b);
  EXPECT_EQ(d.n, 2u);  // (5 - 4) and (9 - 6)
  EXPECT_DOUBLE_EQ(d.mean, 2.0);
  EXPECT_THROW(paired_difference(a, std::vector<double>{1}), std::invalid_argument);
}

TEST(Statistics, AnIntervalAcrossZeroOrMissingIsNotAnOrder) {
  const SampleStats straddles = sample_stats(std::vector<double>{-1, 2, 1, -2, 1});
  EXPECT_EQ(order_of(straddles, +1), Order::unresolved);
  EXPECT_EQ(order_of(straddles, -1), Order::unresolved);
  const SampleStats one = sample_stats(std::vector<double>{3});
  EXPECT_EQ(order_of(one, +1), Order::not_judged);
  EXPECT_STREQ(order_name(Order::not_judged), "not judged");
  const SampleStats below = sample_stats(std::vector<double>{-3, -4, -5});
  EXPECT_EQ(order_of(below, +1), Order::opposite);
  EXPECT_EQ(order_of(below, -1), Order::expected);
}

TEST(Statistics, SeveralDifferencesMustAllHaveTheExpectedSign) {
  using O = Order;
  EXPECT_EQ(all_of(std::vector<O>{O::expected, O::expected}), O::expected);
  EXPECT_EQ(all_of(std::vector<O>{O::expected, O::unresolved}), O::unresolved);
  EXPECT_EQ(all_of(std::vector<O>{O::expected, O::opposite}), O::opposite);
  EXPECT_EQ(all_of(std::vector<O>{O::unresolved, O::opposite}), O::opposite);
  EXPECT_EQ(all_of(std::vector<O>{O::not_judged, O::expected}), O::unresolved);
  EXPECT_EQ(all_of(std::vector<O>{O::not_judged}), O::not_judged);
  EXPECT_EQ(all_of(std::vector<O>{}), O::not_judged);
}

// Three g-levels, four seeds: bands 12 and 6 mm wider at 1 g than at 40 and 80 g in every
// seed except for a constructed spread, so "widest at the lowest g" holds; "narrowest at the
// highest g" fails on the 40 g - 80 g pair, which straddles zero.
TEST(Statistics, AnExtremeTrendIsJudgedOnEveryOtherLevel) {
  const std::vector<double> g = {1, 40, 80};
  const std::vector<double> bed = {40, 60, 50, 70};
  const std::vector<double> at40_minus_80 = {2, -2, 1, -1};
  std::vector<std::vector<double>> by_g(3);
  for (std::size_t i = 0; i < bed.size(); ++i) {
    by_g[2].push_back(bed[i]);
    by_g[1].push_back(bed[i] + at40_minus_80[i]);
    by_g[0].push_back(bed[i] + 6 + (i % 2 ? 0.5 : -0.5));
  }
  const Trend widest = extreme_trend(g, by_g, true, +1);
  ASSERT_EQ(widest.differences.size(), 2u);
  EXPECT_EQ(widest.differences[0].extreme_g, 1);
  EXPECT_EQ(widest.differences[0].other_g, 40);
  EXPECT_EQ(widest.differences[1].other_g, 80);
  EXPECT_NEAR(widest.differences[1].difference.mean, 6.0, 1e-12);
  EXPECT_EQ(widest.differences[1].order, Order::expected);
  EXPECT_EQ(widest.differences[0].order, Order::expected);  // 6 +- 0.5 - (+-2): still > 0
  EXPECT_EQ(widest.order, Order::expected);

  const Trend narrowest = extreme_trend(g, by_g, false, -1);
  ASSERT_EQ(narrowest.differences.size(), 2u);
  EXPECT_EQ(narrowest.differences[0].extreme_g, 80);
  EXPECT_EQ(narrowest.differences[0].order, Order::expected);    // 80 g below 1 g
  EXPECT_EQ(narrowest.differences[1].order, Order::unresolved);  // 80 g against 40 g
  EXPECT_EQ(narrowest.order, Order::unresolved);

  // the opposite ordering: every bed widest at 80 g
  const std::vector<std::vector<double>> flipped = {by_g[2], by_g[1], by_g[0]};
  EXPECT_EQ(extreme_trend(g, flipped, true, +1).order, Order::opposite);

  EXPECT_THROW(extreme_trend(std::vector<double>{1}, {by_g[0]}, true, +1), std::invalid_argument);
  EXPECT_THROW(extreme_trend(std::vector<double>{40, 1}, {by_g[0], by_g[1]}, true, +1),
               std::invalid_argument);
}

TEST(Statistics, SingleRunExtremeAtEitherEndAndMissingValuesLose) {
  const double nan = std::nan("");
  const std::vector<double> wide_at_1g = {0.05, 0.04, 0.03};  // ascending g
  EXPECT_TRUE(single_run_extreme(wide_at_1g, true, +1));    // widest at the lowest g
  EXPECT_TRUE(single_run_extreme(wide_at_1g, false, -1));   // narrowest at the highest g
  EXPECT_FALSE(single_run_extreme(wide_at_1g, true, -1));
  EXPECT_FALSE(single_run_extreme(wide_at_1g, false, +1));
  // the extreme must be strict; the middle level counts too
  EXPECT_FALSE(single_run_extreme(std::vector<double>{0.05, 0.05, 0.03}, true, +1));
  EXPECT_FALSE(single_run_extreme(std::vector<double>{0.05, 0.06, 0.03}, true, +1));
  // a missing extreme is no extreme; a missing other value cannot be beaten
  EXPECT_FALSE(single_run_extreme(std::vector<double>{nan, 0.04, 0.03}, true, +1));
  EXPECT_FALSE(single_run_extreme(std::vector<double>{0.05, nan, 0.03}, true, +1));
  EXPECT_FALSE(single_run_extreme(std::vector<double>{0.05, nan, 0.03}, false, -1));
  // one run is no ordering
  EXPECT_FALSE(single_run_extreme(std::vector<double>{0.05}, true, +1));
}
