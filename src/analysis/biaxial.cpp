#include "analysis/biaxial.h"

#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace scarp::analysis {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / std::numbers::pi;

// Least-squares slope of y on x; NaN with fewer than two distinct x.
double ls_slope(std::span<const double> x, std::span<const double> y) {
  const auto n = static_cast<double>(x.size());
  if (x.size() < 2) return kNaN;
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += x[k], my += y[k];
  mx /= n, my /= n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxx > 0.0 ? sxy / sxx : kNaN;
}
}  // namespace

double mobilised_friction_deg(double sigma1_Pa, double sigma3_Pa) {
  const double s = sigma1_Pa + sigma3_Pa;
  if (!(s > 0.0)) return kNaN;
  const double ratio = (sigma1_Pa - sigma3_Pa) / s;
  return std::fabs(ratio) <= 1.0 ? std::asin(ratio) * kDeg : kNaN;
}

double dilation_angle_deg(double dvol_daxial) {
  const double s = -dvol_daxial / (2.0 - dvol_daxial);
  return std::isfinite(s) && std::fabs(s) <= 1.0 ? std::asin(s) * kDeg : kNaN;
}

BiaxialStrength biaxial_strength(std::span<const BiaxialPoint> curve, double critical_window,
                                 double slope_window) {
  BiaxialStrength r;
  auto none = [&r](double& v, const char* key, const std::string& why) {
    v = kNaN;
    r.missing.push_back(std::string(key) + ": " + why);
  };
  if (curve.size() < 3) {
    const std::string why = fmt::format("{} points in the curve, 3 at least needed", curve.size());
    for (auto [v, key] : {std::pair{&r.peak_friction_deg, "peak_friction_deg"},
                          {&r.critical_friction_deg, "critical_friction_deg"},
                          {&r.dilation_deg_at_peak, "dilation_deg_at_peak"},
                          {&r.E50_Pa, "E50_Pa"},
                          {&r.poisson, "poisson"}})
      none(*v, key, why);
    r.peak_axial_strain = r.peak_sigma1_Pa = r.peak_sigma3_Pa = r.dvol_daxial_at_peak = kNaN;
    r.critical_sigma1_Pa = r.critical_sigma3_Pa = kNaN;
    return r;
  }
  // the peak: the largest mobilised friction angle
  std::size_t kp = 0;
  double best = -1.0;
  for (std::size_t k = 0; k < curve.size(); ++k) {
    const double phi = mobilised_friction_deg(curve[k].sigma1_Pa, curve[k].sigma3_Pa);
    if (std::isfinite(phi) && phi > best) best = phi, kp = k;
  }
  if (best < 0.0) {
    none(r.peak_friction_deg, "peak_friction_deg", "no point with sigma1 + sigma3 > 0");
    r.peak_axial_strain = r.peak_sigma1_Pa = r.peak_sigma3_Pa = kNaN;
  } else {
    r.peak_friction_deg = best;
    r.peak_axial_strain = curve[kp].axial_strain;
    r.peak_sigma1_Pa = curve[kp].sigma1_Pa;
    r.peak_sigma3_Pa = curve[kp].sigma3_Pa;
  }
  // the critical state: the mean stresses over the last critical_window of axial strain
  const double end = curve.back().axial_strain, start = curve.front().axial_strain;
  if (end - start < critical_window) {
    none(r.critical_friction_deg, "critical_friction_deg",
         fmt::format("the curve ends at an axial strain of {:.4g}, short of the window {:.4g}",
                     end - start, critical_window));
    r.critical_sigma1_Pa = r.critical_sigma3_Pa = kNaN;
  } else {
    double s1 = 0, s3 = 0;
    int n = 0;
    for (const BiaxialPoint& p : curve)
      if (p.axial_strain >= end - critical_window) s1 += p.sigma1_Pa, s3 += p.sigma3_Pa, ++n;
    r.critical_sigma1_Pa = s1 / n;
    r.critical_sigma3_Pa = s3 / n;
    r.critical_friction_deg = mobilised_friction_deg(r.critical_sigma1_Pa, r.critical_sigma3_Pa);
    if (!std::isfinite(r.critical_friction_deg))
      r.missing.push_back("critical_friction_deg: sigma1 + sigma3 <= 0 at the end");
  }
  // the dilation at the peak: the slope of eps_v on eps_1 within slope_window about it
  if (std::isfinite(r.peak_axial_strain)) {
    std::vector<double> x, y;
    for (const BiaxialPoint& p : curve)
      if (std::fabs(p.axial_strain - r.peak_axial_strain) <= 0.5 * slope_window)
        x.push_back(p.axial_strain), y.push_back(volumetric_strain(p));
    r.dvol_daxial_at_peak = x.size() >= 3 ? ls_slope(x, y) : kNaN;
    if (!std::isfinite(r.dvol_daxial_at_peak)) {
      none(r.dilation_deg_at_peak, "dilation_deg_at_peak",
           fmt::format("{} points within {:.4g} of the peak's axial strain, 3 at least needed",
                       x.size(), 0.5 * slope_window));
    } else {
      r.dilation_deg_at_peak = dilation_angle_deg(r.dvol_daxial_at_peak);
      if (!std::isfinite(r.dilation_deg_at_peak))
        r.missing.push_back("dilation_deg_at_peak: d eps_v / d eps_1 gives no angle");
    }
  } else {
    r.dvol_daxial_at_peak = kNaN;
    none(r.dilation_deg_at_peak, "dilation_deg_at_peak", "no peak");
  }
  // E50 and nu: the secant from the start of shearing to half the peak deviator
  const BiaxialPoint& p0 = curve.front();
  const double q0 = p0.sigma1_Pa - p0.sigma3_Pa;
  const double q_half = std::isfinite(r.peak_sigma1_Pa)
                            ? 0.5 * (r.peak_sigma1_Pa - r.peak_sigma3_Pa - q0)
                            : kNaN;
  if (!(q_half > 0.0)) {
    none(r.E50_Pa, "E50_Pa", "the deviator never rises above its start");
    none(r.poisson, "poisson", "the deviator never rises above its start");
  } else {
    std::size_t k = 1;
    while (k <= kp && curve[k].sigma1_Pa - curve[k].sigma3_Pa - q0 < q_half) ++k;
    const BiaxialPoint &a = curve[k - 1], &b = curve[k];
    const double qa = a.sigma1_Pa - a.sigma3_Pa - q0, qb = b.sigma1_Pa - b.sigma3_Pa - q0;
    const double f = qb > qa ? (q_half - qa) / (qb - qa) : 1.0;
    const double e1 = a.axial_strain + f * (b.axial_strain - a.axial_strain) - p0.axial_strain;
    const double e3 = a.lateral_strain + f * (b.lateral_strain - a.lateral_strain) - p0.lateral_strain;
    if (!(e1 > 0.0)) {
      none(r.E50_Pa, "E50_Pa", "half the peak deviator is reached at no axial strain");
      none(r.poisson, "poisson", "half the peak deviator is reached at no axial strain");
    } else {
      r.E50_Pa = q_half / e1;
      r.poisson = -e3 / e1;
    }
  }
  return r;
}

MohrCoulomb mohr_coulomb_fit(std::span<const double> sigma1_Pa, std::span<const double> sigma3_Pa) {
  MohrCoulomb m;
  std::vector<double> s, t;
  for (std::size_t k = 0; k < sigma1_Pa.size() && k < sigma3_Pa.size(); ++k)
    if (std::isfinite(sigma1_Pa[k]) && std::isfinite(sigma3_Pa[k])) {
      s.push_back(0.5 * (sigma1_Pa[k] + sigma3_Pa[k]));
      t.push_back(0.5 * (sigma1_Pa[k] - sigma3_Pa[k]));
    }
  m.tests = static_cast<int>(s.size());
  const double b = ls_slope(s, t);
  if (!std::isfinite(b)) {
    m.friction_deg = m.cohesion_Pa = kNaN;
    m.missing = fmt::format("{} test(s) at distinct stresses: an envelope needs two", m.tests);
    return m;
  }
  if (!(std::fabs(b) < 1.0)) {
    m.friction_deg = m.cohesion_Pa = kNaN;
    m.missing = fmt::format("the circles' slope {:.4g} gives no friction angle", b);
    return m;
  }
  double ms = 0, mt = 0;
  for (std::size_t k = 0; k < s.size(); ++k) ms += s[k], mt += t[k];
  ms /= static_cast<double>(s.size()), mt /= static_cast<double>(s.size());
  const double phi = std::asin(b);
  m.friction_deg = phi * kDeg;
  m.cohesion_Pa = (mt - b * ms) / std::cos(phi);
  return m;
}

}  // namespace scarp::analysis
