#include "analysis/statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace scarp::analysis {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of the incomplete beta function (modified Lentz's method).
double beta_continued_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300, eps = 1e-16;
  double c = 1, d = 1 - (a + b) * x / (a + 1);
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 10000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((a + m2 - 1) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (a + b + m) * x / ((a + m2) * (a + m2 + 1));
    d = 1 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1) < eps) break;
  }
  return h;
}

// I_x(a, b), the regularized incomplete beta function, x in [0, 1].
double incomplete_beta(double a, double b, double x) {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front =
      std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) +
               b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1 - front * beta_continued_fraction(b, a, 1 - x) / b;
}

}  // namespace

double student_t_cdf(double t, double dof) {
  if (!(dof >= 1) || !std::isfinite(dof) || std::isnan(t))
    throw std::invalid_argument("student_t_cdf: needs dof >= 1 and a number t");
  if (std::isinf(t)) return t > 0 ? 1.0 : 0.0;
  const double tail = 0.5 * incomplete_beta(dof / 2, 0.5, dof / (dof + t * t));  // P(T > |t|)
  return t >= 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof >= 1) || !std::isfinite(dof))
    throw std::invalid_argument("student_t_quantile: needs p in (0, 1) and dof >= 1");
  if (p < 0.5) return -student_t_quantile(1 - p, dof);
  if (p == 0.5) return 0;
  double lo = 0, hi = 1;
  while (student_t_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2;
    if (hi > 1e300) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 2000 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

SampleStats sample_stats(std::span<const double> v) {
  SampleStats s;
  s.n = v.size();
  if (v.empty()) {
    s.mean = s.sd = s.min = s.max = s.ci95_low = s.ci95_high = kNaN;
    s.no_interval = "no member has this value";
    return s;
  }
  double sum = 0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(s.n);
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  if (s.n < 2) {
    s.sd = s.ci95_low = s.ci95_high = kNaN;
    s.no_interval = "one member only: no standard deviation or interval (n - 1 = 0)";
    return s;
  }
  double ss = 0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(ss / static_cast<double>(s.n - 1));
  const double half = student_t_quantile(0.975, static_cast<double>(s.n - 1)) * s.sd /
                      std::sqrt(static_cast<double>(s.n));
  s.ci95_low = s.mean - half;
  s.ci95_high = s.mean + half;
  return s;
}

SampleStats paired_difference(std::span<const double> a, std::span<const double> b) {
  if (a.size() != b.size())
    throw std::invalid_argument("paired_difference: " + std::to_string(a.size()) + " and " +
                                std::to_string(b.size()) + " values");
  std::vector<double> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::isfinite(a[i]) && std::isfinite(b[i])) d.push_back(a[i] - b[i]);
  return sample_stats(d);
}

Order order_of(const SampleStats& d, int expected_sign) {
  if (!d.no_interval.empty() || !std::isfinite(d.ci95_low) || !std::isfinite(d.ci95_high))
    return Order::not_judged;
  const double lo = expected_sign >= 0 ? d.ci95_low : -d.ci95_high;
  const double hi = expected_sign >= 0 ? d.ci95_high : -d.ci95_low;
  if (lo > 0) return Order::expected;
  if (hi < 0) return Order::opposite;
  return Order::unresolved;
}

const char* order_name(Order o) {
  switch (o) {
    case Order::expected: return "expected";
    case Order::opposite: return "opposite";
    case Order::unresolved: return "unresolved";
    case Order::not_judged: break;
  }
  return "not judged";
}

Order all_of(std::span<const Order> orders) {
  bool all_expected = !orders.empty(), any_judged = false;
  for (const Order o : orders) {
    if (o == Order::opposite) return Order::opposite;
    all_expected = all_expected && o == Order::expected;
    any_judged = any_judged || o != Order::not_judged;
  }
  if (all_expected) return Order::expected;
  return any_judged ? Order::unresolved : Order::not_judged;
}

Trend extreme_trend(std::span<const double> g, const std::vector<std::vector<double>>& by_g,
                    bool at_lowest, int sign) {
  if (g.size() < 2 || by_g.size() != g.size())
    throw std::invalid_argument("extreme_trend: " + std::to_string(g.size()) + " g-levels and " +
                                std::to_string(by_g.size()) + " series (two or more, one each)");
  for (std::size_t k = 1; k < g.size(); ++k)
    if (!(g[k] > g[k - 1])) throw std::invalid_argument("extreme_trend: g-levels not ascending");
  const std::size_t e = at_lowest ? 0 : g.size() - 1;
  Trend t;
  std::vector<Order> orders;
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (k == e) continue;
    TrendDifference d;
    d.extreme_g = g[e];
    d.other_g = g[k];
    d.difference = paired_difference(by_g[e], by_g[k]);
    d.order = order_of(d.difference, sign);
    orders.push_back(d.order);
    t.differences.push_back(d);
  }
  t.order = all_of(orders);
  return t;
}

bool single_run_extreme(std::span<const double> v, bool at_lowest, int sign) {
  if (v.size() < 2) return false;
  const std::size_t e = at_lowest ? 0 : v.size() - 1;
  const double inf = std::numeric_limits<double>::infinity();
  // the extreme as its sign would have it, a missing one losing to everything
  const double x = std::isfinite(v[e]) ? sign * v[e] : -inf;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (k == e) continue;
    const double y = std::isfinite(v[k]) ? sign * v[k] : inf;  // a missing other cannot be beaten
    if (!(x > y)) return false;
  }
  return true;
}

}  // namespace scarp::analysis
