#include "experiment/bed_measure.h"

#include <algorithm>
#include <cmath>

#include "analysis/bulk.h"
#include "analysis/consolidation.h"
#include "analysis/surface.h"
#include "engine/world.h"

namespace scarp {

BedWindow central_window(double left_m, double right_m, double fraction) {
  const double w = right_m - left_m, m = 0.5 * (1.0 - fraction) * w;
  return {left_m + m, right_m - m};
}

double mean_surface_m(const World& w, const BedWindow& win, double spacing_m) {
  std::vector<double> xs;
  for (double x = win.x_min_m; x <= win.x_max_m + 1e-12; x += spacing_m) xs.push_back(x);
  const analysis::SurfaceScan s = analysis::scan_surface(w.x(), w.y(), w.radius(), xs);
  double sum = 0;
  long n = 0;
  for (double y : s.y_m)
    if (std::isfinite(y)) sum += y, ++n;
  return n ? sum / static_cast<double>(n) : 0.0;
}

BedMeasure measure_bed(const World& w, const BedWindow& win) {
  BedMeasure m;
  m.disks = static_cast<long>(w.size());
  m.surface_m = mean_surface_m(w, win);
  double rmax = 0, rho = 0;
  for (std::size_t i = 0; i < w.size(); ++i) {
    rmax = std::max(rmax, w.radius()[i]);
    rho += w.density()[i];
  }
  rho = w.size() ? rho / static_cast<double>(w.size()) : 0.0;
  const analysis::Rect region{win.x_min_m, win.x_max_m, 0.0, m.surface_m - 4.0 * rmax};
  if (region.y_max_m > 0.0)
    m.solid_fraction = analysis::solid_fraction(w.x(), w.y(), w.radius(), region);
  m.unit_weight_kN_m3 = analysis::unit_weight_kN_m3(rho, m.solid_fraction, 9.81);
  m.coordination = w.diagnostics().coordination;
  return m;
}

}  // namespace scarp
