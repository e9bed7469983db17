#include "analysis/strain.h"

#include <algorithm>
#include <stdexcept>

namespace scarp::analysis {

std::vector<DiskStrain> disk_strain(Values x0_m, Values y0_m, Values x1_m, Values y1_m,
                                    double cutoff_m) {
  const std::size_t n = x0_m.size();
  if (y0_m.size() != n || x1_m.size() != n || y1_m.size() != n)
    throw std::invalid_argument("disk_strain: the arrays differ in size");
  if (!(cutoff_m > 0.0)) throw std::invalid_argument("disk_strain: cutoff must be > 0");
  std::vector<DiskStrain> out(n);
  if (n == 0) return out;
  double xmin = kInf, xmax = -kInf, ymin = kInf, ymax = -kInf;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x0_m[i]) || !std::isfinite(y0_m[i])) continue;
    xmin = std::min(xmin, x0_m[i]);
    xmax = std::max(xmax, x0_m[i]);
    ymin = std::min(ymin, y0_m[i]);
    ymax = std::max(ymax, y0_m[i]);
  }
  if (!(xmax >= xmin)) return out;
  // cell grid (cell >= cutoff, so the 3 x 3 block around a cell holds every neighbour)
  double cell = cutoff_m;
  const double limit = 4.0 * static_cast<double>(n) + 1024.0;
  double ncx = std::floor((xmax - xmin) / cell) + 1.0, ncy = std::floor((ymax - ymin) / cell) + 1.0;
  if (ncx * ncy > limit) {
    cell *= std::sqrt(ncx * ncy / limit) * 1.01;
    ncx = std::floor((xmax - xmin) / cell) + 1.0;
    ncy = std::floor((ymax - ymin) / cell) + 1.0;
  }
  const auto nx = static_cast<std::size_t>(ncx), ny = static_cast<std::size_t>(ncy);
  auto cell_of = [&](std::size_t i, std::size_t& cx, std::size_t& cy) {
    cx = std::min(nx - 1, static_cast<std::size_t>((x0_m[i] - xmin) / cell));
    cy = std::min(ny - 1, static_cast<std::size_t>((y0_m[i] - ymin) / cell));
  };
  std::vector<std::size_t> start(nx * ny + 1, 0), items;
  std::vector<char> valid(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    valid[i] = std::isfinite(x0_m[i]) && std::isfinite(y0_m[i]) && std::isfinite(x1_m[i]) &&
               std::isfinite(y1_m[i]);
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    std::size_t cx, cy;
    cell_of(i, cx, cy);
    ++start[cy * nx + cx + 1];
  }
  for (std::size_t c = 0; c < nx * ny; ++c) start[c + 1] += start[c];
  items.resize(start[nx * ny]);
  {
    std::vector<std::size_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i) {
      if (!valid[i]) continue;
      std::size_t cx, cy;
      cell_of(i, cx, cy);
      items[fill[cy * nx + cx]++] = i;
    }
  }
  const double rc2 = cutoff_m * cutoff_m;
  std::vector<std::size_t> nb;
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    std::size_t cx, cy;
    cell_of(i, cx, cy);
    nb.clear();
    for (std::size_t gy = cy > 0 ? cy - 1 : 0; gy <= std::min(ny - 1, cy + 1); ++gy)
      for (std::size_t gx = cx > 0 ? cx - 1 : 0; gx <= std::min(nx - 1, cx + 1); ++gx)
        for (std::size_t e = start[gy * nx + gx]; e < start[gy * nx + gx + 1]; ++e) {
          const std::size_t j = items[e];
          if (j == i) continue;
          const double dx = x0_m[j] - x0_m[i], dy = y0_m[j] - y0_m[i];
          if (dx * dx + dy * dy <= rc2) nb.push_back(j);
        }
    std::sort(nb.begin(), nb.end());  // index order: sums independent of the cell layout
    DiskStrain& s = out[i];
    s.neighbours = nb.size();
    if (nb.size() < 2) continue;
    double V00 = 0, V01 = 0, V11 = 0, W00 = 0, W01 = 0, W10 = 0, W11 = 0;
    for (std::size_t j : nb) {
      const double ax = x0_m[j] - x0_m[i], ay = y0_m[j] - y0_m[i];
      const double bx = x1_m[j] - x1_m[i], by = y1_m[j] - y1_m[i];
      V00 += ax * ax;
      V01 += ax * ay;
      V11 += ay * ay;
      W00 += bx * ax;
      W01 += bx * ay;
      W10 += by * ax;
      W11 += by * ay;
    }
    const double det = V00 * V11 - V01 * V01, tr = V00 + V11;
    if (!(det > 1e-10 * tr * tr)) continue;
    const double I00 = V11 / det, I01 = -V01 / det, I11 = V00 / det;  // V^-1 (symmetric)
    s.Fxx = W00 * I00 + W01 * I01;
    s.Fxy = W00 * I01 + W01 * I11;
    s.Fyx = W10 * I00 + W11 * I01;
    s.Fyy = W10 * I01 + W11 * I11;
    // E = (F^T F - I) / 2
    s.Exx = 0.5 * (s.Fxx * s.Fxx + s.Fyx * s.Fyx - 1.0);
    s.Eyy = 0.5 * (s.Fxy * s.Fxy + s.Fyy * s.Fyy - 1.0);
    s.Exy = 0.5 * (s.Fxx * s.Fxy + s.Fyx * s.Fyy);
    const double h = 0.5 * (s.Exx - s.Eyy);
    s.shear = std::sqrt(s.Exy * s.Exy + h * h);
    s.areal = s.Exx + s.Eyy;
    double d2 = 0;
    for (std::size_t j : nb) {
      const double ax = x0_m[j] - x0_m[i], ay = y0_m[j] - y0_m[i];
      const double rx = (x1_m[j] - x1_m[i]) - (s.Fxx * ax + s.Fxy * ay);
      const double ry = (y1_m[j] - y1_m[i]) - (s.Fyx * ax + s.Fyy * ay);
      d2 += rx * rx + ry * ry;
    }
    s.d2min_m2 = d2 / static_cast<double>(nb.size());
    s.ok = true;
  }
  return out;
}

}  // namespace scarp::analysis
