#include "analysis/stress.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/bulk.h"

namespace scarp::analysis {
namespace {

template <class Region>
StressTensor love_weber(std::span<const ContactRecord> contacts, const Region& g) {
  const double A = g.area_m2();
  if (!(A > 0.0)) throw std::invalid_argument("contact_stress: empty region");
  double sxx = 0, sxy = 0, syx = 0, syy = 0;
  StressTensor s;
  for (const ContactRecord& c : contacts) {
    if (!g.contains(c.cx, c.cy)) continue;
    double fx, fy;
    contact_force(c, fx, fy);
    if (c.j < 0) {  // F is on the ball; the wall (head of l) gets -F
      fx = -fx;
      fy = -fy;
    }
    sxx += fx * c.lx;
    sxy += fx * c.ly;
    syx += fy * c.lx;
    syy += fy * c.ly;
    ++s.contacts;
  }
  s.xx_Pa = sxx / A;
  s.xy_Pa = sxy / A;
  s.yx_Pa = syx / A;
  s.yy_Pa = syy / A;
  return s;
}

}  // namespace

StressTensor contact_stress(std::span<const ContactRecord> contacts, const Circle& region) {
  return love_weber(contacts, region);
}
StressTensor contact_stress(std::span<const ContactRecord> contacts, const Rect& region) {
  return love_weber(contacts, region);
}

StressTensor pfc_circle_stress(std::span<const ContactRecord> contacts, Values x_m, Values y_m,
                               Values r_m, const Circle& region) {
  if (x_m.size() != y_m.size() || x_m.size() != r_m.size())
    throw std::invalid_argument("pfc_circle_stress: x, y, r differ in size");
  const std::size_t n = x_m.size();
  std::vector<char> in(n, 0);
  double sum_area = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (region.contains(x_m[i], y_m[i])) {
      in[i] = 1;
      sum_area += kPi * r_m[i] * r_m[i];
    }
  StressTensor s;
  if (!(sum_area > 0.0)) return s;
  const double solid = solid_fraction(x_m, y_m, r_m, region);
  double sxx = 0, sxy = 0, syx = 0, syy = 0;
  // one ball's term: -f (on the ball) times (x_c - x_p)
  auto add = [&](std::size_t p, double fx, double fy, double cx, double cy) {
    const double bx = cx - x_m[p], by = cy - y_m[p];
    sxx -= fx * bx;
    sxy -= fx * by;
    syx -= fy * bx;
    syy -= fy * by;
    ++s.contacts;
  };
  for (const ContactRecord& c : contacts) {
    double fx, fy;
    contact_force(c, fx, fy);
    if (c.i < 0 || static_cast<std::size_t>(c.i) >= n)
      throw std::invalid_argument("pfc_circle_stress: contact ball index out of range");
    const auto i = static_cast<std::size_t>(c.i);
    if (c.j >= 0) {
      const auto j = static_cast<std::size_t>(c.j);
      if (j >= n) throw std::invalid_argument("pfc_circle_stress: contact ball index out of range");
      if (in[i]) add(i, -fx, -fy, c.cx, c.cy);  // ball i gets -F
      if (in[j]) add(j, fx, fy, c.cx, c.cy);    // ball j gets F
    } else if (in[i]) {
      add(i, fx, fy, c.cx, c.cy);  // wall contact: F on the ball
    }
  }
  const double f = solid / sum_area;
  s.xx_Pa = sxx * f;
  s.xy_Pa = sxy * f;
  s.yx_Pa = syx * f;
  s.yy_Pa = syy * f;
  return s;
}

std::vector<StressSample> vertical_stress_profile(std::span<const ContactRecord> contacts,
                                                  Values x_m, Values y_m, Values r_m,
                                                  Values column_x_m, Values sample_y_m,
                                                  double radius_m, double surface_y_m,
                                                  double gamma_kN_m3, double g_level,
                                                  StressMethod method) {
  if (column_x_m.empty()) throw std::invalid_argument("vertical_stress_profile: no columns");
  std::vector<StressSample> out;
  const double n = static_cast<double>(column_x_m.size());
  for (double yk : sample_y_m) {
    StressTensor t;
    for (double xc : column_x_m) {
      const Circle c{xc, yk, radius_m};
      const StressTensor one = method == StressMethod::PfcCircle
                                   ? pfc_circle_stress(contacts, x_m, y_m, r_m, c)
                                   : contact_stress(contacts, c);
      t.xx_Pa += one.xx_Pa / n;
      t.xy_Pa += one.xy_Pa / n;
      t.yx_Pa += one.yx_Pa / n;
      t.yy_Pa += one.yy_Pa / n;
      t.contacts += one.contacts;
    }
    StressSample s;
    s.y_m = yk;
    s.depth_m = surface_y_m - yk;
    s.sigma_v_kPa = 1e-3 * t.yy_Pa;
    s.sigma_h_kPa = 1e-3 * t.xx_Pa;
    s.tau_kPa = 1e-3 * t.shear_sym_Pa();
    s.K0 = t.yy_Pa != 0.0 ? t.xx_Pa / t.yy_Pa : kNaN;
    s.geostatic_kPa = gamma_kN_m3 * g_level * s.depth_m;
    s.contacts = t.contacts;
    out.push_back(s);
  }
  return out;
}

std::vector<double> profile_elevations(double surface_m, double radius_m, int points) {
  const double lo = radius_m, hi = std::max(radius_m, surface_m - radius_m);
  std::vector<double> y;
  if (points <= 1) return {0.5 * (lo + hi)};
  for (int k = 0; k < points; ++k)
    y.push_back(hi - (hi - lo) * static_cast<double>(k) / static_cast<double>(points - 1));
  return y;
}

ProfileSummary summarize_profile(const std::vector<StressSample>& samples, double min_depth_m) {
  double k0 = 0, er = 0, ek = 0;
  long n = 0;
  for (const StressSample& p : samples) {
    if (!(p.depth_m >= min_depth_m - 1e-12) || !(p.geostatic_kPa > 0) ||
        !std::isfinite(p.sigma_v_kPa) || !std::isfinite(p.K0))
      continue;
    k0 += p.K0;
    const double d = p.sigma_v_kPa - p.geostatic_kPa;
    er += (d / p.geostatic_kPa) * (d / p.geostatic_kPa);
    ek += d * d;
    ++n;
  }
  ProfileSummary r;
  r.samples = static_cast<std::size_t>(n);
  if (n) {
    const double dn = static_cast<double>(n);
    r.K0 = k0 / dn;
    r.error_rel = std::sqrt(er / dn);
    r.error_kPa = std::sqrt(ek / dn);
  }
  return r;
}

}  // namespace scarp::analysis
