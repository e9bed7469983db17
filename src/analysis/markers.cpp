#include "analysis/markers.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace scarp::analysis {
namespace {

struct Bins {
  double x_min, bin;
  std::size_t n;
  Bins(double x_min_m, double x_max_m, double bin_m) : x_min(x_min_m), bin(bin_m), n(0) {
    if (!(bin_m > 0.0)) throw std::invalid_argument("marker bins: bin width must be > 0");
    if (!(x_max_m > x_min_m)) throw std::invalid_argument("marker bins: x_max <= x_min");
    const double c = std::ceil((x_max_m - x_min_m) / bin_m - 1e-9);
    if (c > 1e7) throw std::invalid_argument("marker bins: too many bins");
    n = static_cast<std::size_t>(std::max(1.0, c));
  }
  // bin of x, or n if outside
  std::size_t of(double x) const {
    if (!std::isfinite(x)) return n;
    const double q = std::floor((x - x_min) / bin);
    if (q < 0.0 || q >= static_cast<double>(n)) return n;
    return static_cast<std::size_t>(q);
  }
  double centre(std::size_t k) const { return x_min + (static_cast<double>(k) + 0.5) * bin; }
};

double reduce(std::vector<double>& v, BinStatistic stat) {
  if (v.empty()) return kNaN;
  return stat == BinStatistic::Median ? median(v) : mean(v);
}

void check3(Values x, Values y, std::span<const int> tag, const char* who) {
  if (x.size() != y.size() || x.size() != tag.size())
    throw std::invalid_argument(std::string(who) + ": x, y, tag differ in size");
}

LayerShape finish(int t, const Bins& b, std::vector<std::vector<double>>& vals, double sum_y,
                  std::size_t count, BinStatistic stat) {
  LayerShape s;
  s.tag = t;
  s.x_m.resize(b.n);
  s.y_m.resize(b.n);
  s.count.resize(b.n);
  for (std::size_t k = 0; k < b.n; ++k) {
    s.x_m[k] = b.centre(k);
    s.count[k] = vals[k].size();
    s.y_m[k] = reduce(vals[k], stat);
  }
  s.mean_y_m = count ? sum_y / static_cast<double>(count) : kNaN;
  return s;
}

}  // namespace

std::vector<int> marker_tags(std::span<const int> tag) {
  std::vector<int> t;
  for (int v : tag)
    if (v > 0) t.push_back(v);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  return t;
}

LayerShape layer_shape(Values x_m, Values y_m, std::span<const int> tag, int layer,
                       double x_min_m, double x_max_m, double bin_m, BinStatistic stat) {
  check3(x_m, y_m, tag, "layer_shape");
  const Bins b(x_min_m, x_max_m, bin_m);
  std::vector<std::vector<double>> vals(b.n);
  double sum_y = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    if (tag[i] != layer || !std::isfinite(y_m[i])) continue;
    sum_y += y_m[i];
    ++count;
    const std::size_t k = b.of(x_m[i]);
    if (k < b.n) vals[k].push_back(y_m[i]);
  }
  return finish(layer, b, vals, sum_y, count, stat);
}

std::vector<LayerShape> layer_shapes(Values x_m, Values y_m, std::span<const int> tag,
                                     double x_min_m, double x_max_m, double bin_m,
                                     BinStatistic stat) {
  check3(x_m, y_m, tag, "layer_shapes");
  const Bins b(x_min_m, x_max_m, bin_m);
  const std::vector<int> tags = marker_tags(tag);
  std::map<int, std::size_t> slot;
  for (std::size_t q = 0; q < tags.size(); ++q) slot[tags[q]] = q;
  std::vector<std::vector<std::vector<double>>> vals(tags.size(),
                                                     std::vector<std::vector<double>>(b.n));
  std::vector<double> sum_y(tags.size(), 0.0);
  std::vector<std::size_t> count(tags.size(), 0);
  for (std::size_t i = 0; i < x_m.size(); ++i) {
    if (tag[i] <= 0 || !std::isfinite(y_m[i])) continue;
    const std::size_t q = slot[tag[i]];
    sum_y[q] += y_m[i];
    ++count[q];
    const std::size_t k = b.of(x_m[i]);
    if (k < b.n) vals[q][k].push_back(y_m[i]);
  }
  std::vector<LayerShape> out;
  for (std::size_t q = 0; q < tags.size(); ++q)
    out.push_back(finish(tags[q], b, vals[q], sum_y[q], count[q], stat));
  return out;
}

Profile layer_displacement(const LayerShape& now, const LayerShape& initial) {
  if (now.x_m != initial.x_m)
    throw std::invalid_argument("layer_displacement: the two shapes use different bins");
  Profile p;
  p.x_m = now.x_m;
  p.y_m = difference(now.y_m, initial.y_m);
  return p;
}

LayerPoints layer_points(Values x0_m, Values y0_m, Values x1_m, Values y1_m,
                         std::span<const int> tag, int layer, bool detrend) {
  check3(x0_m, y0_m, tag, "layer_points");
  if (x1_m.size() != x0_m.size() || y1_m.size() != x0_m.size())
    throw std::invalid_argument("layer_points: the two states differ in size");
  std::vector<std::size_t> sel;
  double sum = 0;
  for (std::size_t i = 0; i < x0_m.size(); ++i) {
    if (tag[i] != layer) continue;
    if (!std::isfinite(x0_m[i]) || !std::isfinite(y0_m[i]) || !std::isfinite(x1_m[i]) ||
        !std::isfinite(y1_m[i]))
      continue;
    sel.push_back(i);
    sum += y0_m[i];
  }
  LayerPoints p;
  p.tag = layer;
  if (sel.empty()) return p;
  p.mean_y0_m = sum / static_cast<double>(sel.size());
  std::stable_sort(sel.begin(), sel.end(),
                   [&](std::size_t a, std::size_t b) { return x1_m[a] < x1_m[b]; });
  for (std::size_t i : sel) {
    p.x_m.push_back(x1_m[i]);
    p.y_m.push_back(detrend ? p.mean_y0_m + (y1_m[i] - y0_m[i]) : y1_m[i]);
  }
  return p;
}

LayerDiskDisplacement layer_disk_displacement(Values x0_m, Values y0_m, Values x1_m,
                                              Values y1_m, std::span<const int> tag,
                                              int layer, double x_min_m, double x_max_m,
                                              double bin_m, BinStatistic stat) {
  check3(x0_m, y0_m, tag, "layer_disk_displacement");
  if (x1_m.size() != x0_m.size() || y1_m.size() != x0_m.size())
    throw std::invalid_argument("layer_disk_displacement: the two states differ in size");
  const Bins b(x_min_m, x_max_m, bin_m);
  std::vector<std::vector<double>> ux(b.n), uy(b.n);
  for (std::size_t i = 0; i < x0_m.size(); ++i) {
    if (tag[i] != layer) continue;
    const std::size_t k = b.of(x0_m[i]);
    if (k >= b.n) continue;
    const double dx = x1_m[i] - x0_m[i], dy = y1_m[i] - y0_m[i];
    if (!std::isfinite(dx) || !std::isfinite(dy)) continue;
    ux[k].push_back(dx);
    uy[k].push_back(dy);
  }
  LayerDiskDisplacement d;
  d.tag = layer;
  d.x_m.resize(b.n);
  d.ux_m.resize(b.n);
  d.uy_m.resize(b.n);
  d.count.resize(b.n);
  for (std::size_t k = 0; k < b.n; ++k) {
    d.x_m[k] = b.centre(k);
    d.count[k] = ux[k].size();
    d.ux_m[k] = reduce(ux[k], stat);
    d.uy_m[k] = reduce(uy[k], stat);
  }
  return d;
}

double top_marker_mean_y(Values x_m, Values y_m, std::span<const int> tag, double x_min_m,
                         double x_max_m) {
  int top = 0;
  for (int t : tag) top = std::max(top, t);
  if (top <= 0) return kNaN;
  double s = 0;
  long n = 0;
  for (std::size_t i = 0; i < tag.size(); ++i)
    if (tag[i] == top && x_m[i] >= x_min_m && x_m[i] <= x_max_m) {
      s += y_m[i];
      ++n;
    }
  return n ? s / static_cast<double>(n) : kNaN;
}

}  // namespace scarp::analysis
