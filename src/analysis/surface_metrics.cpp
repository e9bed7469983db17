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
    // Both edges: walking outward from the scarp, the first valid sample back within tol of
    // the level on that side; the edge is the crossing between it and the sample before.
    auto edge = [&](std::size_t from, int dir, double level, double stop_x) {
      std::size_t prev = from;
      for (std::size_t k = from;;) {
        if (dir < 0 ? k == 0 : k + 1 >= n) return kNaN;
        k = dir < 0 ? k - 1 : k + 1;
        if (dir < 0 ? x_m[k] < stop_x : x_m[k] > stop_x) return kNaN;
        if (!std::isfinite(ys[k])) continue;
        if (std::fabs(ys[k] - level) <= tol)
          return crossing(x_m[k], ys[k], x_m[prev], ys[prev], level, tol);
        prev = k;
      }
    };
    std::size_t ks = n;  // the scarp's sample
    for (std::size_t k = 0; k < n; ++k)
      if (x_m[k] == m.scarp_x_m) ks = k;
    if (ks < n && std::isfinite(ys[ks])) {
      if (std::fabs(ys[ks] - plateau) > tol)
        m.zone_start_x_m = edge(ks, -1, plateau, o.plateau_x_min_m);
      if (std::fabs(ys[ks] - m.footwall_level_m) > tol)
        m.zone_end_x_m = edge(ks, +1, m.footwall_level_m, o.far_field_x_max_m);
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

StrainExtremes strain_extremes(const HorizontalStrain& hs, double x_min_m, double x_max_m) {
  StrainExtremes r;
  for (std::size_t i = 0; i < hs.x_m.size(); ++i) {
    const double e = hs.strain[i];
    if (!std::isfinite(e) || hs.x_m[i] < x_min_m || hs.x_m[i] > x_max_m) continue;
    if (!std::isfinite(r.max_extension) || e > r.max_extension)
      r.max_extension = e, r.x_max_extension_m = hs.x_m[i];
    if (!std::isfinite(r.max_shortening) || e < r.max_shortening)
      r.max_shortening = e, r.x_max_shortening_m = hs.x_m[i];
  }
  return r;
}

}  // namespace scarp::analysis
