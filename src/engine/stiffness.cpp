#include "engine/stiffness.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/world.h"

namespace scarp {

double depth_kn(const DepthStiffness& law, double depth, double g_level) {
  if (!law.stress_dependent) return law.kn0;
  const double d = std::max(depth, law.depth_floor);
  return law.kn0 * std::pow(g_level * d / law.reference_depth, law.exponent);
}

double kappa_holding_scale(const DepthStiffness& law, double depth, double g_ref, double g) {
  if (g == g_ref) return 1.0;  // (the quotient below is 1 too, up to rounding)
  return (depth_kn(law, depth, g_ref) / g_ref) / (depth_kn(law, depth, g) / g);
}

std::vector<double> surface_above_balls(const World& w, double column_width) {
  const std::size_t n = w.size();
  std::vector<double> out(n, 0.0);
  if (n == 0) return out;
  const auto& x = w.x();
  const auto& y = w.y();
  const auto& r = w.radius();
  double xmin = x[0], xmax = x[0], rmax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    rmax = std::max(rmax, r[i]);
  }
  const double bw = column_width > 0 ? column_width : 2.0 * rmax;
  const auto nb = static_cast<std::size_t>((xmax - xmin) / bw) + 1;
  const double lo = -std::numeric_limits<double>::infinity();
  std::vector<double> top(nb, lo);
  auto bin_of = [&](double xi) {
    return std::min(nb - 1, static_cast<std::size_t>((xi - xmin) / bw));
  };
  for (std::size_t i = 0; i < n; ++i) {
    double& t = top[bin_of(x[i])];
    t = std::max(t, y[i] + r[i]);
  }
  // empty columns (none hold a ball, so no ball reads them directly) take the nearest
  // neighbour's top for the interpolation
  for (std::size_t b = 1; b < nb; ++b)
    if (top[b] == lo) top[b] = top[b - 1];
  for (std::size_t b = nb - 1; b-- > 0;)
    if (top[b] == lo) top[b] = top[b + 1];
  for (std::size_t i = 0; i < n; ++i) {
    const double u = (x[i] - xmin) / bw - 0.5;  // position in column-centre coordinates
    if (u <= 0.0 || nb == 1) {
      out[i] = top[0];
    } else {
      const auto b = std::min(nb - 2, static_cast<std::size_t>(u));
      const double f = std::min(1.0, u - static_cast<double>(b));
      out[i] = top[b] + f * (top[b + 1] - top[b]);
    }
    // a ball is never above the surface it defines
    out[i] = std::max(out[i], y[i] + r[i]);
  }
  return out;
}

void apply_depth_stiffness(World& w, const DepthStiffness& law) {
  const std::size_t n = w.size();
  const double g = w.settings().g_level;
  if (!law.stress_dependent) {
    for (std::size_t i = 0; i < n; ++i) w.set_ball_stiffness(i, law.kn0, law.kn0 / law.kn_over_ks);
    return;
  }
  const std::vector<double> surf = surface_above_balls(w, law.column_width);
  const auto& y = w.y();
  for (std::size_t i = 0; i < n; ++i) {
    const double kn = depth_kn(law, surf[i] - y[i], g);
    w.set_ball_stiffness(i, kn, kn / law.kn_over_ks);
  }
}

}  // namespace scarp
