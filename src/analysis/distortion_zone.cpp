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

namespace {

// How far each level's hinge lies outside the x-interval of its neighbours' (see the header).
std::vector<double> continuity_residuals(const std::vector<ZoneLevel>& v, bool upper) {
  const std::size_t n = v.size();
  std::vector<double> r(n, 0.0);
  if (n < 3) return r;
  auto x = [&](std::size_t i) { return upper ? v[i].upper_x_m : v[i].lower_x_m; };
  auto y = [&](std::size_t i) { return v[i].elevation_m; };
  auto outside = [](double xi, double a, double b) {
    return xi - std::clamp(xi, std::min(a, b), std::max(a, b));
  };
  // the straight continuation of levels a, b to the elevation of level e
  auto continued = [&](std::size_t a, std::size_t b, std::size_t e) {
    const double dy = y(b) - y(a);
    return std::fabs(dy) > 1e-12 ? x(b) + (x(b) - x(a)) * (y(e) - y(b)) / dy : x(b);
  };
  for (std::size_t i = 1; i + 1 < n; ++i) r[i] = outside(x(i), x(i - 1), x(i + 1));
  r[0] = outside(x(0), x(1), continued(2, 1, 0));
  r[n - 1] = outside(x(n - 1), x(n - 2), continued(n - 3, n - 2, n - 1));
  return r;
}

double median_abs(std::vector<double> v) {
  for (double& e : v) e = std::fabs(e);
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n == 0 ? kNaN : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

// The continuity residuals of both bounds with their tolerances.
struct Judged {
  std::vector<double> r[2];
  double tol[2] = {0, 0};
  double excess = 0;  // sum over both bounds of max(0, |r| - tol)
};

Judged judge(const std::vector<ZoneLevel>& v, const ContinuityOptions& o) {
  Judged j;
  for (int b = 0; b < 2; ++b) {
    j.r[b] = continuity_residuals(v, b == 0);
    j.tol[b] = std::max(o.min_jump_m, 3.0 * 1.4826 * median_abs(j.r[b]));
    for (const double e : j.r[b]) j.excess += std::max(0.0, std::fabs(e) - j.tol[b]);
  }
  return j;
}

void enforce_continuity(DistortionZone& z, const ContinuityOptions& o) {
  if (!o.enabled) return;
  while (z.levels.size() > 3) {
    const Judged now = judge(z.levels, o);
    if (now.excess == 0) return;
    // of the levels with an outlier, the one whose removal leaves the bounds most continuous
    // (a level next to a true outlier looks out of line too; removing it does not help)
    std::size_t best = z.levels.size();
    double best_left = kInf;
    for (std::size_t i = 0; i < z.levels.size(); ++i) {
      const bool out = std::fabs(now.r[0][i]) > now.tol[0] || std::fabs(now.r[1][i]) > now.tol[1];
      if (!out) continue;
      std::vector<ZoneLevel> rest = z.levels;
      rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(i));
      const double left = judge(rest, o).excess;
      if (left < best_left) best_left = left, best = i;
    }
    const int b = std::fabs(now.r[0][best]) / now.tol[0] >= std::fabs(now.r[1][best]) / now.tol[1] ? 0 : 1;
    z.set_aside.push_back({z.levels[best].tag, z.levels[best].elevation_m, b == 0, now.r[b][best], now.tol[b]});
    z.levels.erase(z.levels.begin() + static_cast<std::ptrdiff_t>(best));
  }
}

}  // namespace

DistortionZone distortion_zone(std::span<const LayerHinges> layers,
                               std::size_t top_layers_for_dip, double dip_max_elevation_m,
                               const ContinuityOptions& continuity) {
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
  enforce_continuity(z, continuity);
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
