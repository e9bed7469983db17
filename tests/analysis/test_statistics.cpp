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
