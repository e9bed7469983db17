// Ensemble statistics of a granular sweep (src/experiment/sweep.h): a metric measured on the n
// members of a group (the same settings, different seeds) summarised as mean, sample standard
// deviation, range and a Student-t confidence interval for the mean.  Pure functions.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace scarp::analysis {

// The Student t distribution with `dof` degrees of freedom (dof >= 1): its CDF, and its
// quantile (the t with P(T <= t) = p, for p in (0, 1)), computed from the regularized
// incomplete beta function (continued fraction) and inverted by bisection to double precision:
// student_t_quantile(0.975, 4) = 2.7764451...  Throws std::invalid_argument outside the domain.
double student_t_cdf(double t, double dof);
double student_t_quantile(double p, double dof);

// Summary of a sample.  mean, min, max need n >= 1; sd (with n - 1) and the confidence
// interval need n >= 2: with fewer they are NaN and `no_interval` says why.
struct SampleStats {
  std::size_t n = 0;
  double mean = 0, sd = 0, min = 0, max = 0;
  double ci95_low = 0, ci95_high = 0;  // mean -+ t(0.975, n - 1) sd / sqrt(n)
  std::string no_interval;             // empty when the interval exists
};
SampleStats sample_stats(std::span<const double> values);

// A paired comparison: the same seeds measured two ways (a bed faulted at two g-levels), the
// statistics of the differences a[i] - b[i] over the pairs where both are finite.  Pairing
// removes the bed-to-bed scatter that both share, so it resolves a smaller change than two
// independent intervals would.  `a` and `b` have one length (std::invalid_argument if not).
SampleStats paired_difference(std::span<const double> a, std::span<const double> b);

// What a difference's 95 % interval says about an expected sign: the interval lies wholly on
// the expected side, wholly on the other, straddles zero, or does not exist (n < 2).
enum class Order { expected, opposite, unresolved, not_judged };
Order order_of(const SampleStats& difference, int expected_sign);
const char* order_name(Order o);  // "expected", "opposite", "unresolved", "not judged"

// Several differences that must all have the expected sign (the band widest at 1 g: wider
// than at 40 g and than at 80 g): `expected` when every one is, `opposite` when any is
// resolved the other way, `not_judged` when none can be judged, else `unresolved`.
Order all_of(std::span<const Order> orders);

// "The extreme of a metric is at the lowest (or highest) g-level", judged on paired seeds:
// by_g[k][i] is the metric of seed i at g_levels[k] (NaN where missing); each other level
// gives the difference value(extreme) - value(other), expected to have `sign` (+1: the extreme
// is the largest).  g_levels ascending, at least two, every by_g[k] one length
// (std::invalid_argument otherwise).
struct TrendDifference {
  double extreme_g = 0, other_g = 0;
  SampleStats difference;
  Order order = Order::not_judged;
};
struct Trend {
  std::vector<TrendDifference> differences;
  Order order = Order::not_judged;  // all_of the differences' orders
};
Trend extreme_trend(std::span<const double> g_levels, const std::vector<std::vector<double>>& by_g,
                    bool at_lowest, int sign);

// The same statement on one run per g-level (values ascending by g): whether the value at
// the lowest (at_lowest) or highest g-level is the strict extreme, the largest (sign +1) or
// the smallest (sign -1) of all.  A missing value (NaN) loses: a missing extreme is no
// extreme, and a missing other value cannot be beaten.  False with fewer than two values.
bool single_run_extreme(std::span<const double> values_by_g, bool at_lowest, int sign);

}  // namespace scarp::analysis
