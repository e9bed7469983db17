// Ensemble statistics of a granular sweep (src/experiment/sweep.h): a metric measured on the n
// members of a group (the same settings, different seeds) summarised as mean, sample standard
// deviation, range and a Student-t confidence interval for the mean.  Pure functions.
#pragma once

#include <cstddef>
#include <span>
#include <string>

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

}  // namespace scarp::analysis
