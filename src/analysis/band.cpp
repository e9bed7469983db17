#include "analysis/band.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>


namespace scarp::analysis {

namespace {

double median_of(std::vector<double> v) {
  std::erase_if(v, [](double e) { return !std::isfinite(e); });
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The half-height crossing walking from bin k0 in direction dir (+1 / -1): x of the crossing,
// NaN when the profile never falls below the level.
double crossing(const std::vector<double>& xb, const std::vector<double>& p, std::size_t k0,
                int dir, double level) {
  std::size_t k = k0;  // the last point with a value (an empty window has none: skipped)
  for (std::ptrdiff_t next = static_cast<std::ptrdiff_t>(k0) + dir;; next += dir) {
    if (next < 0 || next >= static_cast<std::ptrdiff_t>(p.size())) return kNaN;
    const auto j = static_cast<std::size_t>(next);
    if (!std::isfinite(p[j])) continue;
    if (p[j] < level) {
      const double t = (p[k] - level) / (p[k] - p[j]);
      return xb[k] + t * (xb[j] - xb[k]);
    }
    k = j;
  }
}

// One slab: the profile across x of the strain of the disks within slab_m / 2 of yc, each
// disk's x taken along the centreline's slope b = dx/dy (x - b (y - yc)), so that an inclined
// band is not smeared across the slab's thickness.
BandSlice measure_slab(Values x_m, Values y_m, Values shear, const BandOptions& o, double yc,
                       double b) {
  BandSlice s;
  s.elevation_m = yc;
  struct Disk {
    double x, shear;  // x along the centreline's slope
  };
  std::vector<Disk> in;
  double lo = kInf, hi = -kInf;
  for (std::size_t i = 0; i < x_m.size(); ++i)
    if (std::fabs(y_m[i] - yc) <= 0.5 * o.slab_m && std::isfinite(shear[i]) &&
        x_m[i] >= o.x_min_m && x_m[i] <= o.x_max_m) {
      in.push_back({x_m[i] - b * (y_m[i] - yc), shear[i]});
      lo = std::min(lo, in.back().x);
      hi = std::max(hi, in.back().x);
    }
  s.disks = in.size();
  if (in.size() < o.min_disks) {
    s.not_measured = "fewer than " + std::to_string(o.min_disks) + " disks in the slab";
    return s;
  }
  // the profile: at points bin_m apart, the mean strain of the disks within smooth_m (a moving
  // average over a few disk diameters: grain-scale noise out, the band kept)
  std::sort(in.begin(), in.end(), [](const Disk& a, const Disk& c) { return a.x < c.x; });
  const auto nb = static_cast<std::size_t>(std::floor((hi - lo) / o.bin_m)) + 1;
  std::vector<double> xb(nb), p(nb, kNaN);
  std::size_t first = 0, last = 0;  // the window [first, last) of sorted disks
  double sum = 0;
  for (std::size_t k = 0; k < nb; ++k) {
    xb[k] = lo + static_cast<double>(k) * o.bin_m;
    while (last < in.size() && in[last].x <= xb[k] + o.smooth_m) sum += in[last++].shear;
    while (first < last && in[first].x < xb[k] - o.smooth_m) sum -= in[first++].shear;
    if (last > first) p[k] = sum / static_cast<double>(last - first);
  }
  std::size_t peak = 0;
  for (std::size_t k = 0; k < p.size(); ++k)
    if (std::isfinite(p[k]) && (!std::isfinite(p[peak]) || p[k] > p[peak])) peak = k;
  s.peak_strain = p[peak];
  s.background_strain = median_of(p);
  s.centre_x_m = xb[peak];
  if (!(s.peak_strain > o.min_peak_ratio * s.background_strain) || !(s.peak_strain > 0)) {
    s.not_measured = "no band: the strain peak is less than " + std::to_string(o.min_peak_ratio) +
                     " times the slab's background";
    s.centre_x_m = kNaN;
    return s;
  }
  const double level = s.background_strain + 0.5 * (s.peak_strain - s.background_strain);
  const double left = crossing(xb, p, peak, -1, level), right = crossing(xb, p, peak, +1, level);
  if (!std::isfinite(left) || !std::isfinite(right)) {
    s.not_measured = "the band's half-height edge lies outside the profiled range";
  } else {
    s.width_m = right - left;
    s.centre_x_m = 0.5 * (left + right);  // finer than the peak's bin
  }
  return s;
}

// The slope dx/dy of the line through the centres of slab k and its neighbours below and above
// (the two nearest at the ends); NaN with fewer than two centres.
double centreline_slope(const std::vector<BandSlice>& v, std::size_t k) {
  const std::size_t n = v.size();
  std::size_t a = k == 0 ? 0 : k - 1, b = k + 1 < n ? k + 1 : k;
  if (k == 0) b = std::min(n - 1, std::size_t{2});
  if (k + 1 == n) a = k >= 2 ? k - 2 : 0;
  std::vector<double> xs, ys;
  for (std::size_t q = a; q <= b; ++q)
    if (std::isfinite(v[q].centre_x_m)) {
      xs.push_back(v[q].centre_x_m);
      ys.push_back(v[q].elevation_m);
    }
  return xs.size() < 2 ? kNaN : fit_line_x_of_y(xs, ys).b;
}

}  // namespace

BandFromStrain band_from_strain(Values x_m, Values y_m, Values shear, const BandOptions& o) {
  if (x_m.size() != y_m.size() || x_m.size() != shear.size())
    throw std::invalid_argument("band_from_strain: x, y and shear differ in size");
  if (!(o.slab_m > 0) || !(o.bin_m > 0) || !(o.smooth_m > 0))
    throw std::invalid_argument("band_from_strain: slab, bin and smoothing must be > 0");
  BandFromStrain out;
  std::vector<double> elev = o.elevations_m;
  std::sort(elev.begin(), elev.end());
  // pass 1: the centres in horizontal slabs; pass 2: each slab again along its centreline
  std::vector<BandSlice> first;
  for (const double yc : elev) first.push_back(measure_slab(x_m, y_m, shear, o, yc, 0.0));
  for (std::size_t k = 0; k < elev.size(); ++k) {
    const double b = centreline_slope(first, k);
    out.slices.push_back(std::isfinite(b) ? measure_slab(x_m, y_m, shear, o, elev[k], b) : first[k]);
  }
  // the centreline's dip at each slab from its neighbours' centres, then the thickness
  for (std::size_t k = 0; k < out.slices.size(); ++k) {
    BandSlice& s = out.slices[k];
    if (!std::isfinite(s.centre_x_m)) continue;
    const double b = centreline_slope(out.slices, k);
    if (!std::isfinite(b)) {
      if (s.not_measured.empty()) s.not_measured = "no neighbouring slab to give the centreline's dip";
      continue;
    }
    s.dip_deg = rising_angle_deg(b);
    if (!(s.dip_deg > 0.0 && s.dip_deg < 90.0)) {
      if (s.not_measured.empty())
        s.not_measured = "the centreline leans " + std::to_string(s.dip_deg) + " deg, outside (0, 90)";
      s.dip_deg = kNaN;
      continue;
    }
    if (std::isfinite(s.width_m)) s.thickness_m = s.width_m * std::sin(s.dip_deg * std::acos(-1.0) / 180.0);
  }
  double st = 0, sw = 0;
  std::size_t nw = 0;
  for (const BandSlice& s : out.slices) {
    if (std::isfinite(s.thickness_m)) st += s.thickness_m, ++out.measured;
    if (std::isfinite(s.width_m)) sw += s.width_m, ++nw;
  }
  if (out.measured) out.mean_thickness_m = st / static_cast<double>(out.measured);
  if (nw) out.mean_width_m = sw / static_cast<double>(nw);
  return out;
}

}  // namespace scarp::analysis
