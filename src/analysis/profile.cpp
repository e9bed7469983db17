#include "analysis/profile.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace scarp::analysis {

std::vector<double> uniform_samples(double x_min_m, double x_max_m, double spacing_m) {
  if (!(spacing_m > 0.0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("uniform_samples: spacing must be > 0");
  if (!(x_max_m >= x_min_m)) throw std::invalid_argument("uniform_samples: x_max < x_min");
  const double n = std::floor((x_max_m - x_min_m) / spacing_m + 1e-9);
  if (n > 1e8) throw std::invalid_argument("uniform_samples: too many samples");
  const auto count = static_cast<std::size_t>(n) + 1;
  std::vector<double> x(count);
  for (std::size_t k = 0; k < count; ++k) x[k] = x_min_m + static_cast<double>(k) * spacing_m;
  return x;
}

std::size_t fill_gaps(Values x_m, std::vector<double>& y_m, double max_gap_m, bool extend_ends) {
  if (x_m.size() != y_m.size()) throw std::invalid_argument("fill_gaps: size mismatch");
  const std::size_t n = y_m.size();
  std::size_t first = n, last = n;
  for (std::size_t k = 0; k < n; ++k)
    if (std::isfinite(y_m[k])) {
      if (first == n) first = k;
      last = k;
    }
  if (first == n) return 0;
  std::size_t filled = 0;
  if (extend_ends) {
    for (std::size_t k = 0; k < first; ++k)
      if (x_m[first] - x_m[k] <= max_gap_m) {
        y_m[k] = y_m[first];
        ++filled;
      }
    for (std::size_t k = last + 1; k < n; ++k)
      if (x_m[k] - x_m[last] <= max_gap_m) {
        y_m[k] = y_m[last];
        ++filled;
      }
  }
  std::size_t prev = first;
  for (std::size_t k = first + 1; k <= last; ++k) {
    if (!std::isfinite(y_m[k])) continue;
    if (k > prev + 1 && x_m[k] - x_m[prev] <= max_gap_m) {
      const double x0 = x_m[prev], x1 = x_m[k], y0 = y_m[prev], y1 = y_m[k];
      for (std::size_t q = prev + 1; q < k; ++q) {
        const double t = (x_m[q] - x0) / (x1 - x0);
        y_m[q] = y0 + t * (y1 - y0);
        ++filled;
      }
    }
    prev = k;
  }
  return filled;
}

std::vector<double> difference(Values a, Values b) {
  if (a.size() != b.size()) throw std::invalid_argument("difference: size mismatch");
  std::vector<double> d(a.size());
  for (std::size_t k = 0; k < a.size(); ++k) d[k] = a[k] - b[k];
  return d;
}

double interpolate(Values x_m, Values y, double xq_m) {
  if (x_m.size() != y.size()) throw std::invalid_argument("interpolate: size mismatch");
  // last valid sample at or below xq, first valid sample at or above it
  std::size_t lo = x_m.size(), hi = x_m.size();
  const auto it = std::lower_bound(x_m.begin(), x_m.end(), xq_m);
  std::size_t k = static_cast<std::size_t>(it - x_m.begin());
  for (std::size_t q = k; q < x_m.size(); ++q)
    if (std::isfinite(y[q])) {
      hi = q;
      break;
    }
  for (std::size_t q = std::min(k + 1, x_m.size()); q-- > 0;)
    if (x_m[q] <= xq_m && std::isfinite(y[q])) {
      lo = q;
      break;
    }
  if (lo == x_m.size() || hi == x_m.size()) return kNaN;
  if (x_m[hi] == x_m[lo]) return y[lo];
  const double t = (xq_m - x_m[lo]) / (x_m[hi] - x_m[lo]);
  return y[lo] + t * (y[hi] - y[lo]);
}

ProfileMisfit profile_misfit(Values xa, Values ya, Values xb, Values yb) {
  if (xa.size() != ya.size()) throw std::invalid_argument("profile_misfit: size mismatch");
  ProfileMisfit m;
  double s2 = 0;
  for (std::size_t i = 0; i < xa.size(); ++i) {
    const double v = interpolate(xb, yb, xa[i]);
    if (!std::isfinite(v) || !std::isfinite(ya[i])) continue;
    const double e = ya[i] - v;
    s2 += e * e;
    m.max_abs_m = std::max(m.max_abs_m, std::fabs(e));
    ++m.points;
  }
  if (m.points) m.rms_m = std::sqrt(s2 / static_cast<double>(m.points));
  return m;
}

double median(Values v) {
  std::vector<double> f;
  f.reserve(v.size());
  for (double a : v)
    if (std::isfinite(a)) f.push_back(a);
  if (f.empty()) return kNaN;
  std::sort(f.begin(), f.end());
  const std::size_t n = f.size();
  return (n % 2 == 1) ? f[n / 2] : 0.5 * (f[n / 2 - 1] + f[n / 2]);
}

double mean(Values v) {
  double s = 0;
  std::size_t n = 0;
  for (double a : v)
    if (std::isfinite(a)) {
      s += a;
      ++n;
    }
  return n ? s / static_cast<double>(n) : kNaN;
}

double median_in_window(Values x_m, Values y, double x_lo_m, double x_hi_m) {
  if (x_m.size() != y.size()) throw std::invalid_argument("median_in_window: size mismatch");
  std::vector<double> w;
  for (std::size_t k = 0; k < x_m.size(); ++k)
    if (x_m[k] >= x_lo_m && x_m[k] <= x_hi_m && std::isfinite(y[k])) w.push_back(y[k]);
  return median(w);
}

LineXofY fit_line_x_of_y(Values x_m, Values y_m) {
  if (x_m.size() != y_m.size()) throw std::invalid_argument("fit_line_x_of_y: size mismatch");
  double sx = 0, sy = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < x_m.size(); ++k)
    if (std::isfinite(x_m[k]) && std::isfinite(y_m[k])) {
      sx += x_m[k];
      sy += y_m[k];
      ++n;
    }
  LineXofY line;
  if (n < 2) return line;
  const double mx = sx / static_cast<double>(n), my = sy / static_cast<double>(n);
  double syy = 0, sxy = 0;
  for (std::size_t k = 0; k < x_m.size(); ++k)
    if (std::isfinite(x_m[k]) && std::isfinite(y_m[k])) {
      syy += (y_m[k] - my) * (y_m[k] - my);
      sxy += (y_m[k] - my) * (x_m[k] - mx);
    }
  if (!(syy > 0.0)) return line;
  line.b = sxy / syy;
  line.a_m = mx - line.b * my;
  return line;
}

double rising_angle_deg(double dx_dy) {
  if (!std::isfinite(dx_dy)) return kNaN;
  return rad_to_deg(std::atan2(1.0, dx_dy));
}

}  // namespace scarp::analysis
