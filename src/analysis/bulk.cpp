#include "analysis/bulk.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace scarp::analysis {
namespace {

// F(x) = integral of sqrt(r^2 - x^2) dx, for |x| <= r.
double F(double x, double r) {
  const double xc = std::clamp(x, -r, r);
  const double s = std::sqrt(std::max(0.0, r * r - xc * xc));
  return 0.5 * (xc * s + r * r * std::asin(xc / r));
}

// integral over [u, v] intersected with [-r, r] of sqrt(r^2 - x^2)
double S(double u, double v, double r) {
  u = std::max(u, -r);
  v = std::min(v, r);
  return v > u ? F(v, r) - F(u, r) : 0.0;
}

// Area of the disk of radius r at the origin with x <= a and y <= b.
double Q(double a, double b, double r) {
  if (a <= -r || b <= -r) return 0.0;
  const double ac = std::min(a, r);
  if (b >= r) return 2.0 * S(-r, ac, r);
  // |b| < r: for |x| <= xb the vertical chord is cut (length b + s); outside it the chord is
  // entirely below b (b > 0: length 2s) or entirely above (b < 0: 0).
  const double xb = std::sqrt(r * r - b * b);
  double area = 0.0;
  const double lo = -xb, hi = std::min(xb, ac);
  if (hi > lo) area += b * (hi - lo) + S(lo, hi, r);
  if (b > 0.0) {
    area += 2.0 * S(-r, std::min(-xb, ac), r);
    if (ac > xb) area += 2.0 * S(xb, ac, r);
  }
  return area;
}

}  // namespace

double disk_overlap_area_m2(double xc_m, double yc_m, double r_m, const Rect& g) {
  if (!(r_m > 0.0)) return 0.0;
  const double x0 = g.x_min_m - xc_m, x1 = g.x_max_m - xc_m;
  const double y0 = g.y_min_m - yc_m, y1 = g.y_max_m - yc_m;
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const double a = Q(x1, y1, r_m) - Q(x0, y1, r_m) - Q(x1, y0, r_m) + Q(x0, y0, r_m);
  return std::clamp(a, 0.0, kPi * r_m * r_m);
}

double disk_overlap_area_m2(double xc_m, double yc_m, double r_m, const Circle& c) {
  const double R = c.radius_m;
  if (!(r_m > 0.0) || !(R > 0.0)) return 0.0;
  const double d = std::hypot(xc_m - c.x_m, yc_m - c.y_m);
  if (d >= r_m + R) return 0.0;
  if (d <= std::fabs(R - r_m)) {
    const double m = std::min(r_m, R);
    return kPi * m * m;
  }
  const double c1 = std::clamp((d * d + r_m * r_m - R * R) / (2.0 * d * r_m), -1.0, 1.0);
  const double c2 = std::clamp((d * d + R * R - r_m * r_m) / (2.0 * d * R), -1.0, 1.0);
  const double k = (-d + r_m + R) * (d + r_m - R) * (d - r_m + R) * (d + r_m + R);
  return r_m * r_m * std::acos(c1) + R * R * std::acos(c2) - 0.5 * std::sqrt(std::max(0.0, k));
}

namespace {
template <class Region>
double fraction(Values x, Values y, Values r, const Region& g) {
  if (x.size() != y.size() || x.size() != r.size())
    throw std::invalid_argument("solid_fraction: x, y, r differ in size");
  const double A = g.area_m2();
  if (!(A > 0.0)) throw std::invalid_argument("solid_fraction: empty region");
  double s = 0;
  for (std::size_t i = 0; i < x.size(); ++i) s += disk_overlap_area_m2(x[i], y[i], r[i], g);
  return s / A;
}
}  // namespace

double solid_fraction(Values x_m, Values y_m, Values r_m, const Rect& region) {
  return fraction(x_m, y_m, r_m, region);
}
double solid_fraction(Values x_m, Values y_m, Values r_m, const Circle& region) {
  return fraction(x_m, y_m, r_m, region);
}

double coordination_number(std::span<const ContactRecord> contacts, std::size_t n_balls) {
  if (n_balls == 0) return kNaN;
  double ends = 0;
  for (const ContactRecord& c : contacts) ends += c.j >= 0 ? 2.0 : 1.0;
  return ends / static_cast<double>(n_balls);
}

double coordination_number(std::span<const ContactRecord> contacts, Values x_m, Values y_m,
                           const Rect& region) {
  if (x_m.size() != y_m.size()) throw std::invalid_argument("coordination_number: size mismatch");
  std::vector<char> in(x_m.size(), 0);
  std::size_t n = 0;
  for (std::size_t i = 0; i < x_m.size(); ++i)
    if (region.contains(x_m[i], y_m[i])) {
      in[i] = 1;
      ++n;
    }
  if (n == 0) return kNaN;
  double ends = 0;
  auto inside = [&](int b) { return b >= 0 && static_cast<std::size_t>(b) < in.size() && in[b]; };
  for (const ContactRecord& c : contacts) {
    if (inside(c.i)) ends += 1.0;
    if (inside(c.j)) ends += 1.0;
  }
  return ends / static_cast<double>(n);
}

double mechanical_coordination_number(std::span<const ContactRecord> contacts,
                                      std::size_t n_balls) {
  std::vector<char> alive_c(contacts.size(), 1), alive_b(n_balls, 1);
  std::vector<int> deg(n_balls, 0);
  auto ball = [&](int b) { return b >= 0 && static_cast<std::size_t>(b) < n_balls; };
  for (const ContactRecord& c : contacts) {
    if (ball(c.i)) ++deg[static_cast<std::size_t>(c.i)];
    if (ball(c.j)) ++deg[static_cast<std::size_t>(c.j)];
  }
  bool changed = true;
  while (changed) {
    changed = false;
    for (std::size_t b = 0; b < n_balls; ++b)
      if (alive_b[b] && deg[b] < 2) {
        alive_b[b] = 0;
        changed = true;
      }
    if (!changed) break;
    for (std::size_t k = 0; k < contacts.size(); ++k) {
      if (!alive_c[k]) continue;
      const ContactRecord& c = contacts[k];
      const bool di = ball(c.i) && !alive_b[static_cast<std::size_t>(c.i)];
      const bool dj = ball(c.j) && !alive_b[static_cast<std::size_t>(c.j)];
      if (di || dj) {
        alive_c[k] = 0;
        if (ball(c.i)) --deg[static_cast<std::size_t>(c.i)];
        if (ball(c.j)) --deg[static_cast<std::size_t>(c.j)];
      }
    }
  }
  std::size_t n = 0;
  for (std::size_t b = 0; b < n_balls; ++b) n += alive_b[b] ? 1 : 0;
  if (n == 0) return kNaN;
  double ends = 0;
  for (std::size_t k = 0; k < contacts.size(); ++k)
    if (alive_c[k]) ends += contacts[k].j >= 0 ? 2.0 : 1.0;
  return ends / static_cast<double>(n);
}

}  // namespace scarp::analysis
