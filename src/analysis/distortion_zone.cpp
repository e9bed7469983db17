#include "analysis/distortion_zone.h"

#include <algorithm>
#include <stdexcept>

namespace scarp::analysis {

std::vector<LayerHinges> layer_hinges(std::span<const LayerShape> now,
                                      std::span<const LayerShape> initial,
                                      const HingeOptions& opt, double max_gap_m) {
  std::vector<LayerHinges> out;
  for (const LayerShape& s : now) {
    LayerHinges h;
    h.tag = s.tag;
    h.elevation_m = s.mean_y_m;
    for (const LayerShape& i : initial)
      if (i.tag == s.tag) h.elevation_m = i.mean_y_m;
    std::vector<double> y = s.y_m;
    fill_gaps(s.x_m, y, max_gap_m, false);
    h.hinges = find_hinges(s.x_m, y, opt);
    out.push_back(h);
  }
  return out;
}

std::vector<LayerHinges> layer_hinges_from_disks(Values x0_m, Values y0_m, Values x1_m,
                                                 Values y1_m, std::span<const int> tag,
                                                 Values xe_m, const HingeOptions& opt) {
  std::vector<LayerHinges> out;
  for (int t : marker_tags(tag)) {
    const LayerPoints p = layer_points(x0_m, y0_m, x1_m, y1_m, tag, t, true);
    LayerHinges h;
    h.tag = t;
    h.elevation_m = p.mean_y0_m;
    if (!p.x_m.empty()) h.hinges = find_hinges(p.x_m, p.y_m, xe_m, opt);
    out.push_back(h);
  }
  return out;
}

DistortionZone distortion_zone(std::span<const LayerHinges> layers,
                               std::size_t top_layers_for_dip, double dip_max_elevation_m) {
  DistortionZone z;
  for (const LayerHinges& l : layers) {
    if (!l.hinges.found()) continue;
    ZoneLevel v;
    v.tag = l.tag;
    v.elevation_m = l.elevation_m;
    v.upper_x_m = l.hinges.hanging_wall.x_m;
    v.upper_y_m = l.hinges.hanging_wall.y_m;
    v.lower_x_m = l.hinges.footwall.x_m;
    v.lower_y_m = l.hinges.footwall.y_m;
    v.width_m = v.lower_x_m - v.upper_x_m;
    v.centre_x_m = 0.5 * (v.upper_x_m + v.lower_x_m);
    v.centre_y_m = 0.5 * (v.upper_y_m + v.lower_y_m);
    z.levels.push_back(v);
  }
  std::stable_sort(z.levels.begin(), z.levels.end(), [](const ZoneLevel& a, const ZoneLevel& b) {
    return a.elevation_m < b.elevation_m;
  });
  if (!z.levels.empty()) {
    double s = 0, mx = -kInf;
    for (const ZoneLevel& v : z.levels) {
      s += v.width_m;
      mx = std::max(mx, v.width_m);
    }
    z.mean_width_m = s / static_cast<double>(z.levels.size());
    z.max_width_m = mx;
  }
  double sb = 0;
  std::size_t nb = 0;
  for (ZoneLevel& v : z.levels) {
    v.band_width_m = zone_width_at(z, v.centre_y_m);
    if (std::isfinite(v.band_width_m)) {
      sb += v.band_width_m;
      ++nb;
    }
  }
  if (nb) z.mean_band_width_m = sb / static_cast<double>(nb);
  std::size_t below = 0;  // the levels eligible for the dip: the lowest `below` ones
  while (below < z.levels.size() && z.levels[below].elevation_m <= dip_max_elevation_m) ++below;
  const std::size_t k = std::min(top_layers_for_dip, below);
  if (k >= 2) {
    std::vector<double> xs, ys;
    for (std::size_t q = below - k; q < below; ++q) {
      xs.push_back(z.levels[q].centre_x_m);
      ys.push_back(z.levels[q].centre_y_m);
    }
    z.near_surface_line = fit_line_x_of_y(xs, ys);
    const double dip = rising_angle_deg(z.near_surface_line.b);
    // a band dips toward the hanging wall, as the fault does: a line leaning the other way
    // (centres that jump between strands from layer to layer) is no dip of the rupture
    if (dip > 0.0 && dip < 90.0)
      z.near_surface_dip_deg = dip;
    else
      z.dip_not_found = std::isfinite(dip) ? "the zone centres of the top layers lean " +
                                                 std::to_string(dip) + " deg, outside (0, 90)"
                                           : "the zone centres of the top layers fit no line";
  } else {
    z.dip_not_found = "fewer than two marker layers with both hinges below the surface layer";
  }
  return z;
}

double bound_x_at(const DistortionZone& z, bool upper, double y_m) {
  std::vector<std::pair<double, double>> p;  // (y, x)
  for (const ZoneLevel& v : z.levels)
    p.emplace_back(upper ? v.upper_y_m : v.lower_y_m, upper ? v.upper_x_m : v.lower_x_m);
  std::stable_sort(p.begin(), p.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<double> ys, xs;
  for (const auto& [yy, xx] : p) {
    ys.push_back(yy);
    xs.push_back(xx);
  }
  return interpolate(ys, xs, y_m);
}

double zone_width_at(const DistortionZone& z, double y_m) {
  return bound_x_at(z, false, y_m) - bound_x_at(z, true, y_m);
}

namespace {

void check_sequence(Values throws_m, Values x_m,
                    std::span<const std::vector<double>> profiles, const char* who) {
  if (throws_m.size() != profiles.size())
    throw std::invalid_argument(std::string(who) + ": throws and profiles differ in count");
  for (const auto& p : profiles)
    if (p.size() != x_m.size())
      throw std::invalid_argument(std::string(who) + ": a profile differs in size from x");
  for (std::size_t k = 1; k < throws_m.size(); ++k)
    if (!(throws_m[k] > throws_m[k - 1]))
      throw std::invalid_argument(std::string(who) + ": throws must increase");
}

}  // namespace

OutcropResult rupture_outcrop_throw(Values throws_m, Values x_m,
                                    std::span<const std::vector<double>> profiles_dy_m,
                                    const OutcropOptions& opt) {
  check_sequence(throws_m, x_m, profiles_dy_m, "rupture_outcrop_throw");
  OutcropResult r;
  const std::size_t n = profiles_dy_m.size();
  r.increment_width_m.assign(n, kNaN);
  for (std::size_t k = 0; k < n; ++k) {
    std::vector<double> inc = profiles_dy_m[k];
    if (k > 0) inc = difference(profiles_dy_m[k], profiles_dy_m[k - 1]);
    const SurfaceMetrics m = surface_metrics(x_m, inc, opt.metrics);
    if (std::isfinite(m.plateau_uplift_m) && m.plateau_uplift_m != 0.0)
      r.increment_width_m[k] = m.equivalent_width_m;
  }
  for (std::size_t k = 0; k < n; ++k) {
    const double w = r.increment_width_m[k];
    if (!(w <= opt.max_width_m)) continue;
    bool ok = true;
    if (opt.persist)
      for (std::size_t q = k + 1; q < n; ++q)
        if (std::isfinite(r.increment_width_m[q]) && !(r.increment_width_m[q] <= opt.max_width_m))
          ok = false;
    if (!ok) continue;
    r.reached = true;
    r.throw_m = throws_m[k];
    r.index = k;
    break;
  }
  return r;
}

double first_throw_slope_exceeds(Values throws_m, Values x_m,
                                 std::span<const std::vector<double>> profiles_dy_m,
                                 double slope_deg, const SurfaceMetricsOptions& opt) {
  check_sequence(throws_m, x_m, profiles_dy_m, "first_throw_slope_exceeds");
  const double t = std::tan(deg_to_rad(slope_deg));
  for (std::size_t k = 0; k < profiles_dy_m.size(); ++k) {
    const SurfaceMetrics m = surface_metrics(x_m, profiles_dy_m[k], opt);
    if (m.angular_distortion > t) return throws_m[k];
  }
  return kNaN;
}

}  // namespace scarp::analysis
