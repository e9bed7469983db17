#include "analysis/consolidation.h"

#include <algorithm>
#include <stdexcept>

namespace scarp::analysis {

double eq2_modulus_kPa(double sigma_kPa, double B_kPa, double m) {
  return B_kPa * std::pow(sigma_kPa, m);
}

double eq2_settlement_m(double g_level, double gamma_kN_m3, double H_m, double B_kPa, double m) {
  const double sigma = overburden_kPa(gamma_kN_m3, g_level, 0.5 * H_m);
  return H_m * std::pow(sigma, 1.0 - m) / B_kPa;
}

double eq2_settlement_relative_m(double g_level, double gamma_kN_m3, double H_m, double B_kPa,
                                 double m, double reference_g) {
  return eq2_settlement_m(g_level, gamma_kN_m3, H_m, B_kPa, m) -
         eq2_settlement_m(reference_g, gamma_kN_m3, H_m, B_kPa, m);
}

double mean_surface_elevation_m(Values x_m, Values surface_y_m, double bed_left_m,
                                double bed_right_m, double central_fraction) {
  if (x_m.size() != surface_y_m.size())
    throw std::invalid_argument("mean_surface_elevation_m: size mismatch");
  if (!(central_fraction > 0.0 && central_fraction <= 1.0))
    throw std::invalid_argument("mean_surface_elevation_m: central fraction not in (0, 1]");
  const double mid = 0.5 * (bed_left_m + bed_right_m);
  const double half = 0.5 * central_fraction * (bed_right_m - bed_left_m);
  double s = 0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < x_m.size(); ++k)
    if (x_m[k] >= mid - half && x_m[k] <= mid + half && std::isfinite(surface_y_m[k])) {
      s += surface_y_m[k];
      ++n;
    }
  return n ? s / static_cast<double>(n) : kNaN;
}

std::vector<double> settlements_m(Values x_m, std::span<const std::vector<double>> surfaces_y_m,
                                  std::size_t reference, double bed_left_m, double bed_right_m,
                                  double central_fraction) {
  if (reference >= surfaces_y_m.size())
    throw std::invalid_argument("settlements_m: reference out of range");
  const double ref = mean_surface_elevation_m(x_m, surfaces_y_m[reference], bed_left_m,
                                              bed_right_m, central_fraction);
  std::vector<double> s;
  for (const auto& y : surfaces_y_m)
    s.push_back(ref - mean_surface_elevation_m(x_m, y, bed_left_m, bed_right_m,
                                               central_fraction));
  return s;
}

namespace {

// shape g_k(m) with s_model = g_k(m) / B
double eq2_shape(double N, double gamma, double H, double m, double ref_g) {
  const double g = eq2_settlement_m(N, gamma, H, 1.0, m);
  return ref_g > 0.0 ? g - eq2_settlement_m(ref_g, gamma, H, 1.0, m) : g;
}

// best 1/B for fixed m and the resulting sum of squares
double sse_for_m(Values N, Values s, double gamma, double H, double m, double ref_g,
                 double& invB) {
  double sgs = 0, sgg = 0;
  for (std::size_t k = 0; k < N.size(); ++k) {
    if (!std::isfinite(s[k])) continue;
    const double g = eq2_shape(N[k], gamma, H, m, ref_g);
    sgs += g * s[k];
    sgg += g * g;
  }
  invB = sgg > 0.0 ? sgs / sgg : kNaN;
  double e = 0;
  for (std::size_t k = 0; k < N.size(); ++k) {
    if (!std::isfinite(s[k])) continue;
    const double r = eq2_shape(N[k], gamma, H, m, ref_g) * invB - s[k];
    e += r * r;
  }
  return e;
}

}  // namespace

Eq2Fit fit_eq2(Values g_levels, Values settlement_m, double gamma_kN_m3, double H_m,
               double reference_g, double m_min, double m_max) {
  if (g_levels.size() != settlement_m.size())
    throw std::invalid_argument("fit_eq2: size mismatch");
  if (!(m_max > m_min)) throw std::invalid_argument("fit_eq2: m_max <= m_min");
  Eq2Fit f;
  std::size_t used = 0;
  for (std::size_t k = 0; k < g_levels.size(); ++k)
    if (std::isfinite(settlement_m[k]) && g_levels[k] != reference_g) ++used;
  if (used < 2) return f;
  constexpr int kScan = 200;
  double best_m = m_min, best_e = kInf, invB = 0;
  for (int q = 0; q <= kScan; ++q) {
    const double m = m_min + (m_max - m_min) * q / kScan;
    const double e = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, m, reference_g, invB);
    if (e < best_e) {
      best_e = e;
      best_m = m;
    }
  }
  const double step = (m_max - m_min) / kScan;
  double a = std::max(m_min, best_m - step), b = std::min(m_max, best_m + step);
  const double gr = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - gr * (b - a), d = a + gr * (b - a);
  double fc = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, c, reference_g, invB);
  double fd = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, d, reference_g, invB);
  for (int it = 0; it < 100 && b - a > 1e-13; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - gr * (b - a);
      fc = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, c, reference_g, invB);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + gr * (b - a);
      fd = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, d, reference_g, invB);
    }
  }
  double m = 0.5 * (a + b);
  double e = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, m, reference_g, invB);
  if (best_e < e) {  // the scan point was better (flat or noisy objective)
    m = best_m;
    e = sse_for_m(g_levels, settlement_m, gamma_kN_m3, H_m, m, reference_g, invB);
  }
  if (!(invB > 0.0)) return f;
  std::size_t n = 0;
  for (std::size_t k = 0; k < g_levels.size(); ++k)
    if (std::isfinite(settlement_m[k])) ++n;
  f.ok = true;
  f.m = m;
  f.B_kPa = 1.0 / invB;
  f.rms_m = std::sqrt(e / static_cast<double>(n));
  return f;
}

PowerLawFit fit_modulus_power_law(Values sigma_kPa, Values M_kPa) {
  if (sigma_kPa.size() != M_kPa.size())
    throw std::invalid_argument("fit_modulus_power_law: size mismatch");
  std::vector<double> lx, ly;
  for (std::size_t k = 0; k < sigma_kPa.size(); ++k)
    if (sigma_kPa[k] > 0.0 && M_kPa[k] > 0.0 && std::isfinite(sigma_kPa[k]) &&
        std::isfinite(M_kPa[k])) {
      lx.push_back(std::log(sigma_kPa[k]));
      ly.push_back(std::log(M_kPa[k]));
    }
  PowerLawFit f;
  if (lx.size() < 2) return f;
  // y = a + m x: reuse the x(y) line fit with the roles swapped
  const LineXofY l = fit_line_x_of_y(ly, lx);
  if (!std::isfinite(l.b)) return f;
  f.ok = true;
  f.m = l.b;
  f.B_kPa = std::exp(l.a_m);
  double e = 0;
  for (std::size_t k = 0; k < sigma_kPa.size(); ++k)
    if (sigma_kPa[k] > 0.0 && M_kPa[k] > 0.0 && std::isfinite(sigma_kPa[k]) &&
        std::isfinite(M_kPa[k])) {
      const double r = eq2_modulus_kPa(sigma_kPa[k], f.B_kPa, f.m) - M_kPa[k];
      e += r * r;
    }
  f.rms_kPa = std::sqrt(e / static_cast<double>(lx.size()));
  return f;
}

CurveError settlement_error(Values numerical_m, Values measured_m) {
  if (numerical_m.size() != measured_m.size())
    throw std::invalid_argument("settlement_error: size mismatch");
  CurveError c;
  double se = 0, sm = 0, mx = 0;
  for (std::size_t k = 0; k < numerical_m.size(); ++k) {
    if (!std::isfinite(numerical_m[k]) || !std::isfinite(measured_m[k])) continue;
    const double d = numerical_m[k] - measured_m[k];
    se += d * d;
    sm += measured_m[k] * measured_m[k];
    mx = std::max(mx, std::fabs(d));
    ++c.points;
  }
  if (!c.points) return c;
  const double n = static_cast<double>(c.points);
  c.rms_m = std::sqrt(se / n);
  c.rms_mm = 1e3 * c.rms_m;
  c.relative = sm > 0.0 ? c.rms_m / std::sqrt(sm / n) : kNaN;
  c.max_abs_m = mx;
  return c;
}

std::vector<SlabModulus> slab_moduli(Values layer_y_ref_m, Values layer_y_m,
                                     double surface_y_ref_m, double surface_y_m,
                                     double gamma_kN_m3, double g_level, double g_ref) {
  if (layer_y_ref_m.size() != layer_y_m.size())
    throw std::invalid_argument("slab_moduli: size mismatch");
  std::vector<double> a = {0.0}, b = {0.0};  // the fixed base
  for (std::size_t k = 0; k < layer_y_ref_m.size(); ++k) {
    if (k > 0 && !(layer_y_ref_m[k] > layer_y_ref_m[k - 1]))
      throw std::invalid_argument("slab_moduli: elevations must ascend");
    a.push_back(layer_y_ref_m[k]);
    b.push_back(layer_y_m[k]);
  }
  if (surface_y_ref_m > a.back() + 1e-12) {
    a.push_back(surface_y_ref_m);
    b.push_back(surface_y_m);
  }
  std::vector<SlabModulus> out;
  for (std::size_t k = 1; k < a.size(); ++k) {
    SlabModulus m;
    m.y_bottom_m = a[k - 1];
    m.y_top_m = a[k];
    m.mid_depth_m = surface_y_ref_m - 0.5 * (a[k - 1] + a[k]);
    m.eps_v = vertical_strain(a[k] - a[k - 1], b[k] - b[k - 1]);
    m.delta_sigma_kPa = gamma_kN_m3 * (g_level - g_ref) * m.mid_depth_m;
    m.M_kPa = m.delta_sigma_kPa / m.eps_v;
    out.push_back(m);
  }
  return out;
}

std::vector<ModulusPoint> tangent_moduli(Values sigma_kPa, Values eps_v) {
  if (sigma_kPa.size() != eps_v.size())
    throw std::invalid_argument("tangent_moduli: size mismatch");
  std::vector<ModulusPoint> out;
  for (std::size_t k = 1; k < sigma_kPa.size(); ++k) {
    ModulusPoint p;
    p.sigma_kPa = 0.5 * (sigma_kPa[k] + sigma_kPa[k - 1]);
    p.M_kPa = (sigma_kPa[k] - sigma_kPa[k - 1]) / (eps_v[k] - eps_v[k - 1]);
    out.push_back(p);
  }
  return out;
}

LevelModuli level_moduli(const LevelState& first, const LevelState& prev, const LevelState& now,
                         double H) {
  const double ds = now.sigma_mid_kPa - prev.sigma_mid_kPa;
  LevelModuli m;
  m.sigma_kPa = 0.5 * (now.sigma_mid_kPa + prev.sigma_mid_kPa);
  m.M_kPa = ds / ((now.settlement_m - prev.settlement_m) / H);
  m.M_eq2_kPa = ds / ((now.measured_m - prev.measured_m) / H);
  m.M_marker_kPa = ds / ((now.settlement_marker_m - prev.settlement_marker_m) / H);
  m.M_secant_kPa = (now.sigma_mid_kPa - first.sigma_mid_kPa) / (now.settlement_m / H);
  return m;
}

}  // namespace scarp::analysis
