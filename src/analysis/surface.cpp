#include "analysis/surface.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace scarp::analysis {

SurfaceScan scan_surface(Values x_m, Values y_m, Values r_m, Values sample_x_m,
                         const ScanOptions& opt) {
  if (x_m.size() != y_m.size() || x_m.size() != r_m.size())
    throw std::invalid_argument("scan_surface: x, y, r differ in size");
  if (!(opt.probe_radius_m >= 0.0))
    throw std::invalid_argument("scan_surface: probe radius must be >= 0");
  const std::size_t ns = sample_x_m.size();
  SurfaceScan s;
  s.x_m.assign(sample_x_m.begin(), sample_x_m.end());
  s.y_m.assign(ns, kNaN);
  s.top_disk.assign(ns, -1);
  // samples in ascending x (stable: equal positions keep their order)
  std::vector<std::size_t> order(ns);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return sample_x_m[a] < sample_x_m[b]; });
  std::vector<double> xs(ns);
  for (std::size_t k = 0; k < ns; ++k) xs[k] = sample_x_m[order[k]];
  std::vector<double> best(ns, -kInf);
  std::vector<long> who(ns, -1);
  const double rho = opt.probe_radius_m;
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    const double reach = r_m[i] + rho;
    if (!(reach > 0.0) || !std::isfinite(x_m[i]) || !std::isfinite(y_m[i])) continue;
    const double reach2 = reach * reach;
    auto it = std::lower_bound(xs.begin(), xs.end(), x_m[i] - reach);
    for (; it != xs.end() && *it <= x_m[i] + reach; ++it) {
      const double dx = *it - x_m[i];
      const double h = y_m[i] + std::sqrt(std::max(0.0, reach2 - dx * dx)) - rho;
      const std::size_t k = static_cast<std::size_t>(it - xs.begin());
      if (h > best[k]) {
        best[k] = h;
        who[k] = static_cast<long>(i);
      }
    }
  }
  for (std::size_t k = 0; k < ns; ++k)
    if (who[k] >= 0) {
      s.y_m[order[k]] = best[k];
      s.top_disk[order[k]] = who[k];
    }
  return s;
}

std::vector<double> surface_change(const SurfaceScan& now, const SurfaceScan& initial) {
  if (now.x_m != initial.x_m)
    throw std::invalid_argument("surface_change: scans at different sample positions");
  return difference(now.y_m, initial.y_m);
}

std::vector<std::size_t> surface_disks(const SurfaceScan& scan) {
  std::vector<std::size_t> d;
  for (long w : scan.top_disk)
    if (w >= 0) d.push_back(static_cast<std::size_t>(w));
  std::sort(d.begin(), d.end());
  d.erase(std::unique(d.begin(), d.end()), d.end());
  return d;
}

}  // namespace scarp::analysis
