#include "analysis/strength_calibration.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

namespace scarp::analysis {

namespace {
bool measured(const StrengthPoint& p) {
  return std::isfinite(p.peak_friction_deg) && std::isfinite(p.dilation_deg);
}
std::string where(const StrengthPoint& p) {
  return fmt::format("friction {:g}, rolling friction {:g}", p.friction, p.rolling_friction);
}
}  // namespace

StrengthPick pick_strength(std::span<const StrengthPoint> points, double target_peak_deg,
                           double target_dilation_deg, double tolerance_deg) {
  StrengthPick pick;
  // (primary distance, secondary distance) of a candidate, compared lexicographically; the
  // strict < keeps the first of equals
  double best1 = std::numeric_limits<double>::infinity(), best2 = best1;
  auto consider = [&](std::size_t k, double d1, double d2) {
    if (d1 < best1 || (d1 == best1 && d2 < best2)) {
      best1 = d1, best2 = d2;
      pick.index = k;
      pick.found = true;
    }
  };
  for (std::size_t k = 0; k < points.size(); ++k) {
    const StrengthPoint& p = points[k];
    if (!measured(p)) continue;
    const double dphi = std::fabs(p.peak_friction_deg - target_peak_deg);
    if (dphi <= tolerance_deg) consider(k, std::fabs(p.dilation_deg - target_dilation_deg), dphi);
  }
  if (pick.found) {
    pick.within_tolerance = true;
    pick.why = fmt::format(
        "{}: peak friction angle within {:g}° of {:g}°, and of those the dilation angle nearest "
        "{:g}°",
        where(points[pick.index]), tolerance_deg, target_peak_deg, target_dilation_deg);
    return pick;
  }
  for (std::size_t k = 0; k < points.size(); ++k) {
    const StrengthPoint& p = points[k];
    if (!measured(p)) continue;
    consider(k, std::fabs(p.peak_friction_deg - target_peak_deg),
             std::fabs(p.dilation_deg - target_dilation_deg));
  }
  if (!pick.found) {
    pick.why = points.empty() ? "no points" : "no point has its peak and dilation angles measured";
    return pick;
  }
  pick.why = fmt::format(
      "{}: no point's peak friction angle is within {:g}° of {:g}°; this one's is the nearest "
      "({:.1f}°)",
      where(points[pick.index]), tolerance_deg, target_peak_deg,
      points[pick.index].peak_friction_deg);
  return pick;
}

Interpolated rolling_friction_for_peak(std::span<const StrengthPoint> points, double friction,
                                       double target_peak_deg) {
  std::vector<StrengthPoint> line;
  for (const StrengthPoint& p : points)
    if (p.friction == friction && std::isfinite(p.peak_friction_deg)) line.push_back(p);
  std::stable_sort(line.begin(), line.end(), [](const StrengthPoint& a, const StrengthPoint& b) {
    return a.rolling_friction < b.rolling_friction;
  });
  Interpolated r;
  r.value = std::numeric_limits<double>::quiet_NaN();
  if (line.empty()) {
    r.missing = fmt::format("no measured point at friction {:g}", friction);
    return r;
  }
  for (std::size_t k = 0; k < line.size(); ++k) {
    const double y0 = line[k].peak_friction_deg - target_peak_deg;
    if (y0 == 0.0) {
      r.value = line[k].rolling_friction;
      return r;
    }
    if (k + 1 == line.size()) break;
    const double y1 = line[k + 1].peak_friction_deg - target_peak_deg;
    if ((y0 < 0.0) != (y1 < 0.0) || y1 == 0.0) {
      const double x0 = line[k].rolling_friction, x1 = line[k + 1].rolling_friction;
      r.value = x0 + (x1 - x0) * (-y0) / (y1 - y0);
      return r;
    }
  }
  const auto [lo, hi] = std::minmax_element(
      line.begin(), line.end(), [](const StrengthPoint& a, const StrengthPoint& b) {
        return a.peak_friction_deg < b.peak_friction_deg;
      });
  r.missing = fmt::format(
      "the measured peak friction angles at friction {:g} ({:.1f}° to {:.1f}° over rolling "
      "friction {:g} to {:g}) do not reach {:g}°; not extrapolated",
      friction, lo->peak_friction_deg, hi->peak_friction_deg, line.front().rolling_friction,
      line.back().rolling_friction, target_peak_deg);
  return r;
}

}  // namespace scarp::analysis
