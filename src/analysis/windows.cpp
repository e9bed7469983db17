#include "analysis/windows.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "analysis/curvature.h"

namespace scarp::analysis {

namespace {

// How far wall 4 moves into the box over the throw (a reverse block moves it in).
double wall4_inward_m(const FaultGeometry& g) {
  const double b = g.dip_deg * std::numbers::pi / 180.0;
  return g.normal ? 0.0 : g.throw_m / std::tan(b);  // slip cos(dip) = throw / tan(dip)
}

double wall_clearance_m(const FaultGeometry& g) {
  return (g.normal ? kNormalWallClearance : kWallClearance) * g.height_m;
}
double hanging_wall_edge_m(const FaultGeometry& g) {
  return -(g.normal ? kNormalHangingWallEdge : kHangingWallEdge) * g.height_m;
}

Window make(double lo, double hi, double H) {
  Window w;
  w.x_min_m = lo;
  w.x_max_m = hi;
  w.fits = hi - lo >= kMinWindow * H * (1.0 - 1e-12);
  return w;
}

}  // namespace

double emergence_distance_m(const FaultGeometry& g) {
  return g.height_m / std::tan(g.dip_deg * std::numbers::pi / 180.0);
}

Windows place_windows(const FaultGeometry& g) {
  const double H = g.height_m;
  Windows w;
  w.far_field = make(emergence_distance_m(g) + kFarFieldMargin * H, g.box_right_m - kEndClearance * H, H);
  w.plateau = make(g.box_left_m + wall4_inward_m(g) + wall_clearance_m(g), hanging_wall_edge_m(g), H);
  return w;
}

BoxNeed box_needed(const FaultGeometry& g) {
  const double H = g.height_m;
  BoxNeed b;
  b.box_right_m = emergence_distance_m(g) + (kFarFieldMargin + kMinWindow + kEndClearance) * H;
  b.box_left_m = hanging_wall_edge_m(g) - kMinWindow * H - wall_clearance_m(g) - wall4_inward_m(g);
  return b;
}

Windows check_windows(const Windows& placed, const FaultGeometry& g, Values x, Values dy,
                      double throw_m, double h, double dmax) {
  Windows w = placed;
  const double floor = kLevelDiameters * dmax;
  const double flat_tol = std::max(kFarFieldLevelFraction * std::fabs(throw_m), floor);
  const std::vector<double> ys = h > 0 ? smooth(x, dy, x, h) : std::vector<double>(dy.begin(), dy.end());
  auto check = [&](Window& win, double expected, double tol, const char* name) {
    if (!win.fits) {
      win.reason = fmt::format("the {} window does not fit in the box ({:.1f} to {:.1f} mm)",
                               name, win.x_min_m * 1e3, win.x_max_m * 1e3);
      return;
    }
    std::vector<double> in;
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k] >= win.x_min_m && x[k] <= win.x_max_m && std::isfinite(ys[k])) in.push_back(ys[k]);
    if (in.empty()) {
      win.reason = fmt::format("no profile samples in the {} window ({:.1f} to {:.1f} mm)", name,
                               win.x_min_m * 1e3, win.x_max_m * 1e3);
      return;
    }
    win.level_m = median(in);
    const std::size_t half = in.size() / 2;
    win.trend_m = in.size() < 2 ? 0.0
                                : median(Values(in).subspan(in.size() - half)) -
                                      median(Values(in).first(half));
    if (!(std::fabs(win.trend_m) <= flat_tol) || !(std::fabs(win.level_m - expected) <= tol)) {
      win.reason = fmt::format(
          "the {} is not flat at its level in x = {:.1f} to {:.1f} mm: median {:.2f} mm "
          "(expected {:.2f} +- {:.2f}), trend across it {:.2f} mm (at most {:.2f})",
          name, win.x_min_m * 1e3, win.x_max_m * 1e3, win.level_m * 1e3, expected * 1e3,
          tol * 1e3, win.trend_m * 1e3, flat_tol * 1e3);
      return;
    }
    win.reached = true;
  };
  check(w.far_field, 0.0, flat_tol, "far field");
  check(w.plateau, g.normal ? -std::fabs(throw_m) : std::fabs(throw_m),
        std::max(kPlateauLevelFraction * std::fabs(throw_m), floor), "plateau");
  return w;
}

SurfaceMetricsOptions with_windows(SurfaceMetricsOptions o, const Windows& w) {
  o.plateau_x_min_m = w.plateau.x_min_m;
  o.plateau_x_max_m = w.plateau.x_max_m;
  o.far_field_x_min_m = w.far_field.x_min_m;
  o.far_field_x_max_m = w.far_field.x_max_m;
  return o;
}

SurfaceMetrics only_measured(const SurfaceMetrics& m, const Windows& w) {
  if (w.far_field.reached && w.plateau.reached) return m;
  SurfaceMetrics out;  // all NaN
  if (w.far_field.reached) out.footwall_level_m = m.footwall_level_m;
  return out;
}

std::string box_advice(const FaultGeometry& g, const Windows& w) {
  const BoxNeed need = box_needed(g);
  std::string s;
  if (!w.far_field.reached) {
    s = "far field not reached: " + w.far_field.reason;
    if (g.box_right_m < need.box_right_m - 1e-12)
      s += fmt::format("; the box is too short for this dip: box_right_m >= {:.3f} m would do",
                       need.box_right_m);
  }
  if (!w.plateau.reached) {
    if (!s.empty()) s += "; ";
    s += "plateau not reached: " + w.plateau.reason;
    if (g.box_left_m > need.box_left_m + 1e-12)
      s += fmt::format("; the hanging wall is too short: box_left_m <= {:.3f} m would do",
                       need.box_left_m);
  }
  return s;
}

}  // namespace scarp::analysis
