#include "analysis/surface_metrics.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace scarp::analysis {
namespace {

// x where |v - level| crosses tol between samples a (inside) and b (outside), linear.
double crossing(double xa, double va, double xb, double vb, double level, double tol) {
  const double da = std::fabs(va - level), db = std::fabs(vb - level);
  if (!(db > da)) return xb;
  const double t = (tol - da) / (db - da);
  return xa + std::clamp(t, 0.0, 1.0) * (xb - xa);
}

}  // namespace

SurfaceMetrics surface_metrics(Values x_m, Values dy_m, const SurfaceMetricsOptions& o) {
  if (x_m.size() != dy_m.size()) throw std::invalid_argument("surface_metrics: size mismatch");
  SurfaceMetrics m;
  const std::size_t n = x_m.size();
  const std::vector<double> ys = smooth(x_m, dy_m, x_m, o.smoothing_half_width_m, o.weighting);
  const std::vector<double> sl = slope(x_m, dy_m, x_m, o.smoothing_half_width_m, o.weighting);
  m.footwall_level_m = median_in_window(x_m, dy_m, o.far_field_x_min_m, o.far_field_x_max_m);
  const double plateau = median_in_window(x_m, dy_m, o.plateau_x_min_m, o.plateau_x_max_m);
  m.plateau_uplift_m = plateau - m.footwall_level_m;

  // scarp: max |slope| between the windows
  double best = -1.0;
  for (std::size_t k = 0; k < n; ++k) {
    if (x_m[k] < o.plateau_x_max_m || x_m[k] > o.far_field_x_min_m) continue;
    if (!std::isfinite(sl[k])) continue;
    if (std::fabs(sl[k]) > best) {
      best = std::fabs(sl[k]);
      m.scarp_x_m = x_m[k];
      m.max_slope = sl[k];
    }
  }
  if (best >= 0.0) {
    m.angular_distortion = best;
    m.max_slope_deg = rad_to_deg(std::atan(best));
    if (best > 0.0 && std::isfinite(m.plateau_uplift_m))
      m.equivalent_width_m = std::fabs(m.plateau_uplift_m) / best;
    // slope zone
    for (std::size_t k = 0; k < n; ++k) {
      if (x_m[k] < o.plateau_x_max_m || x_m[k] > o.far_field_x_min_m) continue;
      if (std::isfinite(sl[k]) && std::fabs(sl[k]) > o.slope_threshold) {
        if (std::isnan(m.slope_zone_start_x_m)) m.slope_zone_start_x_m = x_m[k];
        m.slope_zone_end_x_m = x_m[k];
      }
    }
  }

  if (std::isfinite(m.plateau_uplift_m)) {
    const double tol = std::max(o.edge_fraction * std::fabs(m.plateau_uplift_m),
                                o.edge_tolerance_m);
    // hanging-wall edge: from the last valid sample of the plateau window toward +x
    std::size_t a = n;
    for (std::size_t k = 0; k < n; ++k)
      if (x_m[k] >= o.plateau_x_min_m && x_m[k] <= o.plateau_x_max_m && std::isfinite(ys[k]))
        a = k;
    if (a < n) {
      std::size_t prev = a;
      for (std::size_t k = a + 1; k < n && x_m[k] < o.far_field_x_min_m; ++k) {
        if (!std::isfinite(ys[k])) continue;
        if (std::fabs(ys[k] - plateau) > tol) {
          m.zone_start_x_m = std::fabs(ys[prev] - plateau) > tol
                                 ? x_m[k]
                                 : crossing(x_m[prev], ys[prev], x_m[k], ys[k], plateau, tol);
          break;
        }
        prev = k;
      }
    }
    // footwall edge: from the first valid sample of the far-field window toward -x
    std::size_t b = n;
    for (std::size_t k = n; k-- > 0;)
      if (x_m[k] >= o.far_field_x_min_m && x_m[k] <= o.far_field_x_max_m && std::isfinite(ys[k]))
        b = k;
    if (b < n) {
      const double fw = m.footwall_level_m;
      std::size_t prev = b;
      for (std::size_t k = b; k-- > 0 && x_m[k] > o.plateau_x_max_m;) {
        if (!std::isfinite(ys[k])) continue;
        if (std::fabs(ys[k] - fw) > tol) {
          m.zone_end_x_m = std::fabs(ys[prev] - fw) > tol
                               ? x_m[k]
                               : crossing(x_m[prev], ys[prev], x_m[k], ys[k], fw, tol);
          break;
        }
        prev = k;
      }
    }
    m.zone_width_m = m.zone_end_x_m - m.zone_start_x_m;
  }
  return m;
}

HorizontalStrain horizontal_strain(Values x0_m, Values x1_m, Values sample_x_m,
                                   double half_width_m, std::span<const std::size_t> disks,
                                   Weighting w) {
  if (x0_m.size() != x1_m.size()) throw std::invalid_argument("horizontal_strain: size mismatch");
  std::vector<std::size_t> sel;
  if (disks.empty()) {
    sel.resize(x0_m.size());
    std::iota(sel.begin(), sel.end(), std::size_t{0});
  } else {
    for (std::size_t i : disks) {
      if (i >= x0_m.size()) throw std::invalid_argument("horizontal_strain: disk out of range");
      sel.push_back(i);
    }
  }
  std::stable_sort(sel.begin(), sel.end(),
                   [&](std::size_t a, std::size_t b) { return x0_m[a] < x0_m[b]; });
  std::vector<double> xs(sel.size()), ux(sel.size());
  for (std::size_t k = 0; k < sel.size(); ++k) {
    xs[k] = x0_m[sel[k]];
    ux[k] = x1_m[sel[k]] - x0_m[sel[k]];
  }
  HorizontalStrain h;
  h.x_m.assign(sample_x_m.begin(), sample_x_m.end());
  h.ux_m = smooth(xs, ux, sample_x_m, half_width_m, w);
  h.strain = slope(xs, ux, sample_x_m, half_width_m, w);
  return h;
}

}  // namespace scarp::analysis
