#include "output/plot.h"
#include "output/markup.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "engine/errors.h"
#include "io/atomic_file.h"
#include "output/strcat.h"

namespace scarp::plot {

// ===================================================================== colours

Color Color::hex(std::uint32_t v, double alpha) {
  return {static_cast<double>((v >> 16) & 0xFFu) / 255.0,
          static_cast<double>((v >> 8) & 0xFFu) / 255.0, static_cast<double>(v & 0xFFu) / 255.0,
          alpha};
}

namespace {
int to8(double c) { return static_cast<int>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }
}  // namespace

std::string Color::css() const {
  char buf[8];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", to8(r), to8(g), to8(b));
  return buf;
}

Color cycle_color(std::size_t i) {
  // Okabe & Ito (2008), reordered so the first colours are the most distinct; their yellow is
  // replaced by a dark brown (yellow lines are unreadable on white).
  static constexpr std::uint32_t k[] = {0x0072B2, 0xD55E00, 0x009E73, 0xCC79A7,
                                        0xE69F00, 0x56B4E9, 0x222222, 0x8C6D31};
  return Color::hex(k[i % std::size(k)]);
}

Color category_color(std::size_t i) {
  static constexpr std::uint32_t k[] = {0x1f77b4, 0xff7f0e, 0x2ca02c, 0xd62728, 0x9467bd,
                                        0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf,
                                        0xaec7e8, 0xffbb78, 0x98df8a, 0xff9896, 0xc5b0d5,
                                        0xc49c94, 0xf7b6d2, 0xc7c7c7, 0xdbdb8d, 0x9edae5};
  return Color::hex(k[i % std::size(k)]);
}

Color colormap(Colormap map, double t) {
  static constexpr std::uint32_t viridis[] = {0x440154, 0x482475, 0x414487, 0x355f8d,
                                              0x2a788e, 0x21918c, 0x22a884, 0x44bf70,
                                              0x7ad151, 0xbddf26, 0xfde725};
  static constexpr std::uint32_t magma[] = {0x000004, 0x140e36, 0x3b0f70, 0x641a80,
                                            0x8c2981, 0xb73779, 0xde4968, 0xf7705c,
                                            0xfe9f6d, 0xfecf92, 0xfcfdbf};
  static constexpr std::uint32_t diverging[] = {0x2166ac, 0x4393c3, 0x92c5de, 0xd1e5f0, 0xf7f7f7,
                                                0xfddbc7, 0xf4a582, 0xd6604d, 0xb2182b};
  static constexpr std::uint32_t gray[] = {0x000000, 0xffffff};
  if (std::isnan(t)) return Color::gray(0.5);
  t = std::clamp(t, 0.0, 1.0);
  std::span<const std::uint32_t> stops;
  switch (map) {
    case Colormap::Viridis:
      stops = viridis;
      break;
    case Colormap::Magma:
      stops = magma;
      break;
    case Colormap::Diverging:
      stops = diverging;
      break;
    case Colormap::Gray:
      stops = gray;
      break;
  }
  const double f = t * static_cast<double>(stops.size() - 1);
  const std::size_t k = std::min(static_cast<std::size_t>(f), stops.size() - 2);
  const double u = f - static_cast<double>(k);
  const Color a = Color::hex(stops[k]), b = Color::hex(stops[k + 1]);
  return {a.r + (b.r - a.r) * u, a.g + (b.g - a.g) * u, a.b + (b.b - a.b) * u, 1.0};
}

// ===================================================================== ticks

double nice_step(double span, int target) {
  span = std::fabs(span);
  if (!std::isfinite(span) || span <= 0) return 1.0;
  const double raw = span / std::max(1, target);
  const double e = std::pow(10.0, std::floor(std::log10(raw)));
  double best = e, best_err = std::numeric_limits<double>::infinity();
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    const double err = std::fabs(std::log(raw / (m * e)));
    if (err < best_err) {
      best_err = err;
      best = m * e;
    }
  }
  return best;
}

namespace {

double clean(double v, double step) { return std::fabs(v) < step * 1e-9 ? 0.0 : v; }

std::vector<double> multiples(double a, double b, double step) {
  std::vector<double> t;
  const double k0 = std::ceil(a / step - 1e-9), k1 = std::floor(b / step + 1e-9);
  if (!(k1 - k0 < 1e4)) return t;  // guard against absurd ranges
  for (double k = k0; k <= k1; k += 1) t.push_back(clean(k * step, step));
  return t;
}

// Widens a zero or tiny span around its value.
void widen(double& a, double& b) {
  if (b - a > 1e-12 * std::max({std::fabs(a), std::fabs(b), 1e-300})) return;
  const double d = a == 0 ? 1.0 : std::fabs(a) * 0.1;
  a -= d;
  b += d;
}

}  // namespace

AxisTicks nice_limits(double dmin, double dmax, int target) {
  if (dmin > dmax) std::swap(dmin, dmax);
  if (!std::isfinite(dmin) || !std::isfinite(dmax)) {
    dmin = 0;
    dmax = 1;
  }
  widen(dmin, dmax);
  AxisTicks t;
  t.step = nice_step(dmax - dmin, target);
  t.lo = clean(std::floor(dmin / t.step + 1e-9) * t.step, t.step);
  t.hi = clean(std::ceil(dmax / t.step - 1e-9) * t.step, t.step);
  if (t.hi <= t.lo) t.hi = t.lo + t.step;
  t.ticks = multiples(t.lo, t.hi, t.step);
  return t;
}

AxisTicks linear_ticks(double lo, double hi, int target) {
  AxisTicks t;
  t.lo = lo;
  t.hi = hi;
  const double a = std::min(lo, hi), b = std::max(lo, hi);
  t.step = nice_step(b - a, target);
  t.ticks = multiples(a, b, t.step);
  return t;
}

AxisTicks log_ticks(double lo, double hi) {
  AxisTicks t;
  t.lo = lo;
  t.hi = hi;
  t.step = 0;
  const double a = std::min(lo, hi), b = std::max(lo, hi);
  if (!(a > 0) || !std::isfinite(b)) return t;
  const double la = std::log10(a), lb = std::log10(b);
  const int k0 = static_cast<int>(std::floor(la + 1e-9)),
            k1 = static_cast<int>(std::ceil(lb - 1e-9));
  const auto inside = [&](double v) { return v >= a * (1 - 1e-9) && v <= b * (1 + 1e-9); };
  if (lb - la < 2.0 - 1e-9) {
    // Short range: 1-2-5 labels, other integers as minor ticks.
    for (int k = k0 - 1; k <= k1; ++k) {
      const double e = std::pow(10.0, k);
      for (int m = 1; m <= 9; ++m) {
        const double v = m * e;
        if (!inside(v)) continue;
        (m == 1 || m == 2 || m == 5 ? t.ticks : t.minor).push_back(v);
      }
    }
    if (t.ticks.size() < 2) {  // less than a 1-2-5 interval: fall back to linear ticks
      t.ticks = linear_ticks(a, b, 4).ticks;
      t.minor.clear();
    }
    return t;
  }
  const int every = std::max(1, static_cast<int>(std::ceil((lb - la) / 7.0)));
  for (int k = k0; k <= k1; ++k) {
    const double e = std::pow(10.0, k);
    if (inside(e) && (k % every == 0)) t.ticks.push_back(e);
    if (every == 1)
      for (int m = 2; m <= 9; ++m)
        if (inside(m * e)) t.minor.push_back(m * e);
  }
  return t;
}

AxisTicks log_limits(double dmin, double dmax) {
  if (dmin > dmax) std::swap(dmin, dmax);
  if (!(dmin > 0) || !std::isfinite(dmax)) {
    dmin = 1;
    dmax = 10;
  }
  if (dmax <= dmin * (1 + 1e-12)) {
    dmin /= 2;
    dmax *= 2;
  }
  const double la = std::log10(dmin), lb = std::log10(dmax);
  double lo, hi;
  if (lb - la >= 3.0) {
    lo = std::pow(10.0, std::floor(la + 1e-9));
    hi = std::pow(10.0, std::ceil(lb - 1e-9));
  } else {
    // Less than three decades: snap outward to the 1-2-5 series only.
    const auto below = [](double v) {
      const double e = std::pow(10.0, std::floor(std::log10(v) + 1e-9));
      for (double m : {5.0, 2.0, 1.0})
        if (m * e <= v * (1 + 1e-9)) return m * e;
      return e;
    };
    const auto above = [](double v) {
      const double e = std::pow(10.0, std::floor(std::log10(v) + 1e-9));
      for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * e >= v * (1 - 1e-9)) return m * e;
      return 10 * e;
    };
    lo = below(dmin);
    hi = above(dmax);
  }
  return log_ticks(lo, hi);
}

namespace {

std::string unicode_minus(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '-')
      out += "\u2212";
    else
      out += c;
  }
  return out;
}

std::string superscript(int k) {
  static const char* digits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                 "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string out = k < 0 ? "\u207b" : "";
  for (char c : std::to_string(std::abs(k))) out += digits[c - '0'];
  return out;
}

std::string plain_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return unicode_minus(buf);
}

}  // namespace

std::string tick_label(double v, double step) {
  if (!(step > 0) || !std::isfinite(step)) return plain_number(v);
  v = clean(v, step);
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", std::min(decimals, 15), v);
  std::string s = buf;
  if (s.find_first_not_of("-0.") == std::string::npos)
    s = decimals > 0 ? "0." + std::string(static_cast<std::size_t>(decimals), '0') : "0";
  return unicode_minus(s);
}

// ===================================================================== Axes / Figure

Color Axes::take_color(const std::optional<Color>& c) {
  if (c) return *c;
  return cycle_color(cycle_++);
}

Axes& Axes::title(std::string s) {
  title_ = std::move(s);
  return *this;
}
Axes& Axes::xlabel(std::string s) {
  xlabel_ = std::move(s);
  return *this;
}
Axes& Axes::ylabel(std::string s) {
  ylabel_ = std::move(s);
  return *this;
}

namespace {
bool bad_limits(double lo, double hi) {
  if (std::isnan(lo) != std::isnan(hi)) return std::isinf(lo) || std::isinf(hi);  // one automatic
  return !std::isfinite(lo) || !std::isfinite(hi) || lo == hi;
}
}  // namespace

Axes& Axes::xlim(double lo, double hi) {
  if (bad_limits(lo, hi))
    throw std::invalid_argument("plot: x limits must be finite and distinct (or one of them NaN)");
  xlim_ = {lo, hi};
  return *this;
}
Axes& Axes::ylim(double lo, double hi) {
  if (bad_limits(lo, hi))
    throw std::invalid_argument("plot: y limits must be finite and distinct (or one of them NaN)");
  ylim_ = {lo, hi};
  return *this;
}
Axes& Axes::xscale(Scale s) {
  xscale_ = s;
  return *this;
}
Axes& Axes::yscale(Scale s) {
  yscale_ = s;
  return *this;
}
Axes& Axes::equal_aspect(bool on) {
  equal_ = on;
  return *this;
}
Axes& Axes::tight(bool on) {
  tight_ = on;
  return *this;
}
Axes& Axes::grid(bool on) {
  grid_ = on;
  return *this;
}
Axes& Axes::legend(Loc loc, int columns) {
  legend_loc_ = loc;
  legend_columns_ = std::max(1, columns);
  return *this;
}

Axes& Axes::line(std::span<const double> x, std::span<const double> y, Style s) {
  if (x.size() != y.size())
    throw std::invalid_argument("plot: line '" + s.label + "' has " + std::to_string(x.size()) +
                                " x but " + std::to_string(y.size()) + " y values");
  LineItem it{{x.begin(), x.end()}, {y.begin(), y.end()}, s, take_color(s.color), true};
  items_.emplace_back(std::move(it));
  return *this;
}

Axes& Axes::scatter(std::span<const double> x, std::span<const double> y, Style s) {
  if (x.size() != y.size())
    throw std::invalid_argument("plot: scatter '" + s.label + "' has " + std::to_string(x.size()) +
                                " x but " + std::to_string(y.size()) + " y values");
  if (s.marker == Marker::None) s.marker = Marker::Circle;
  LineItem it{{x.begin(), x.end()}, {y.begin(), y.end()}, s, take_color(s.color), false};
  items_.emplace_back(std::move(it));
  return *this;
}

Axes& Axes::fill(std::span<const double> x, std::span<const double> y, FillStyle s) {
  if (x.size() != y.size())
    throw std::invalid_argument("plot: polygon '" + s.label + "' has " + std::to_string(x.size()) +
                                " x but " + std::to_string(y.size()) + " y values");
  FillItem it{{x.begin(), x.end()}, {y.begin(), y.end()}, s, take_color(s.color)};
  items_.emplace_back(std::move(it));
  return *this;
}

Axes& Axes::fill_between(std::span<const double> x, std::span<const double> y0,
                         std::span<const double> y1, FillStyle s) {
  if (x.size() != y0.size() || x.size() != y1.size())
    throw std::invalid_argument("plot: fill_between '" + s.label +
                                "': x, y0 and y1 differ in size");
  const Color c = take_color(s.color);
  bool first = true;
  std::size_t i = 0;
  while (i < x.size()) {
    const auto ok = [&](std::size_t k) {
      return std::isfinite(x[k]) && std::isfinite(y0[k]) && std::isfinite(y1[k]);
    };
    while (i < x.size() && !ok(i)) ++i;
    std::size_t j = i;
    while (j < x.size() && ok(j)) ++j;
    if (j > i + 1) {
      FillItem it;
      for (std::size_t k = i; k < j; ++k) {
        it.x.push_back(x[k]);
        it.y.push_back(y1[k]);
      }
      for (std::size_t k = j; k-- > i;) {
        it.x.push_back(x[k]);
        it.y.push_back(y0[k]);
      }
      it.s = s;
      if (!first) it.s.label.clear();
      it.c = c;
      items_.emplace_back(std::move(it));
      first = false;
    }
    i = j;
  }
  return *this;
}

Axes& Axes::vline(double x, Style s) {
  const Color c = s.color ? *s.color : Color::gray(0.3);
  items_.emplace_back(RefItem{true, x, s, c});
  return *this;
}

Axes& Axes::hline(double y, Style s) {
  const Color c = s.color ? *s.color : Color::gray(0.3);
  items_.emplace_back(RefItem{false, y, s, c});
  return *this;
}

Axes& Axes::text(double x, double y, std::string s, TextStyle st) {
  items_.emplace_back(TextItem{x, y, std::move(s), st});
  return *this;
}

Axes& Axes::disks(DiskLayer d) {
  const std::size_t n = d.x.size();
  const auto bad = [&](std::size_t m) { return m != 0 && m != n; };
  if (d.y.size() != n || d.r.size() != n || bad(d.colors.size()) || bad(d.category.size()) ||
      bad(d.value.size()))
    throw std::invalid_argument("plot: disk layer arrays differ in size (x has " +
                                std::to_string(n) + ")");
  items_.emplace_back(DiskItem{std::move(d)});
  return *this;
}

Figure::Figure(double width_pt, double height_pt, int rows, int cols)
    : width_(width_pt), height_(height_pt), rows_(rows), cols_(cols) {
  if (rows < 1 || cols < 1 || !(width_pt > 20))
    throw std::invalid_argument("plot: a figure needs at least one panel and a width > 20 pt");
  axes_.resize(static_cast<std::size_t>(rows * cols));
}

Axes& Figure::axes(int row, int col) {
  if (row < 0 || row >= rows_ || col < 0 || col >= cols_)
    throw std::out_of_range("plot: no panel (" + std::to_string(row) + ", " + std::to_string(col) +
                            ")");
  return axes_[static_cast<std::size_t>(row * cols_ + col)];
}
const Axes& Figure::axes(int row, int col) const {
  return const_cast<Figure*>(this)->axes(row, col);
}
Figure& Figure::title(std::string s) {
  title_ = std::move(s);
  return *this;
}
Figure& Figure::share_x(bool on) {
  share_x_ = on;
  return *this;
}
Figure& Figure::share_y(bool on) {
  share_y_ = on;
  return *this;
}
Figure& Figure::font_size(double pt) {
  font_ = std::clamp(pt, 4.0, 40.0);
  return *this;
}
Figure& Figure::png_scale(double s) {
  png_scale_ = std::clamp(s, 0.1, 20.0);
  return *this;
}
Figure& Figure::svg_raster_disks(std::size_t n) {
  svg_raster_disks_ = n;
  return *this;
}
Figure& Figure::svg_raster_scale(double s) {
  svg_raster_scale_ = std::clamp(s, 0.5, 10.0);
  return *this;
}

// ===================================================================== geometry

namespace {
double fwd(Scale s, double v) {
  if (s == Scale::Log) return v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
  return v;
}
bool valid(Scale s, double v) { return std::isfinite(v) && (s == Scale::Linear || v > 0); }
}  // namespace

double PanelGeometry::to_x(double x) const {
  const double a = fwd(xscale, x0), b = fwd(xscale, x1);
  return left + (fwd(xscale, x) - a) / (b - a) * width;
}
double PanelGeometry::to_y(double y) const {
  const double a = fwd(yscale, y0), b = fwd(yscale, y1);
  return top + height - (fwd(yscale, y) - a) / (b - a) * height;
}

// ===================================================================== renderer

namespace {

constexpr double kPi = std::numbers::pi;
constexpr const char* kFont = "DejaVu Sans";

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void merge(const Range& o) {
    lo = std::min(lo, o.lo);
    hi = std::max(hi, o.hi);
  }
  bool empty() const { return !(lo <= hi); }
};

struct Labels {
  std::vector<std::string> text;
  std::string exponent;  // "×10⁶" when the labels share a power of ten
};

Labels linear_labels(const AxisTicks& t) {
  Labels l;
  double m = 0;
  for (double v : t.ticks) m = std::max(m, std::fabs(v));
  int e = 0;
  if (m >= 1e5 || (m > 0 && m < 1e-3)) e = static_cast<int>(std::floor(std::log10(m)));
  const double f = std::pow(10.0, e);
  for (double v : t.ticks) l.text.push_back(tick_label(v / f, t.step / f));
  if (e != 0) l.exponent = detail::cat("\u00d710", superscript(e));
  return l;
}

Labels log_labels(const AxisTicks& t) {
  // Plain numbers when all fit (0.001 ... 50000), else powers of ten for every tick.
  bool powers = false;
  for (double v : t.ticks) powers = powers || v < 1e-3 || v >= 1e5;
  Labels l;
  for (double v : t.ticks) {
    if (!powers) {
      l.text.push_back(plain_number(v));
      continue;
    }
    const int k = static_cast<int>(std::floor(std::log10(v) + 1e-9));
    const double m = v / std::pow(10.0, k);
    if (std::fabs(m - 1) < 1e-9)
      l.text.push_back(detail::cat("10", superscript(k)));
    else
      l.text.push_back(
          detail::cat(plain_number(std::round(m * 1e6) / 1e6), "\u00d710", superscript(k)));
  }
  return l;
}

struct LegendEntry {
  enum Kind { Line, Patch, Disk } kind = Line;
  std::string label;
  Style s;
  Color c;
  bool line = true;
  FillStyle f;
};

struct TextRecord {
  double x, y, size, angle_deg, width;
  bool bold;
  bool describe;  // listed in the SVG's <desc> (titles, labels, legend; not tick labels)
  std::string text;
};

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

void init_context(cairo_t* cr) {
  cairo_font_options_t* fo = cairo_font_options_create();
  cairo_font_options_set_hint_metrics(fo, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo, CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo);
  cairo_font_options_destroy(fo);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void set_dash(cairo_t* cr, Dash d, double w) {
  const double u = std::max(w, 0.8);
  switch (d) {
    case Dash::Solid:
      cairo_set_dash(cr, nullptr, 0, 0);
      break;
    case Dash::Dashed: {
      const double p[] = {3.7 * u, 1.6 * u};
      cairo_set_dash(cr, p, 2, 0);
      break;
    }
    case Dash::Dotted: {
      const double p[] = {1.0 * u, 1.65 * u};
      cairo_set_dash(cr, p, 2, 0);
      break;
    }
    case Dash::DashDot: {
      const double p[] = {6.4 * u, 1.6 * u, 1.0 * u, 1.6 * u};
      cairo_set_dash(cr, p, 4, 0);
      break;
    }
  }
}

struct Rect {
  double x0, y0, x1, y1;  // x0 < x1, y0 < y1 (figure points, y down)
  bool contains(double x, double y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

// Liang-Barsky: clips segment a-b to r; false if nothing is left.
bool clip_segment(double& ax, double& ay, double& bx, double& by, const Rect& r) {
  double t0 = 0, t1 = 1;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - r.x0, r.x1 - ax, ay - r.y0, r.y1 - ay};
  for (int k = 0; k < 4; ++k) {
    if (p[k] == 0) {
      if (q[k] < 0) return false;
      continue;
    }
    const double t = q[k] / p[k];
    if (p[k] < 0) {
      if (t > t1) return false;
      t0 = std::max(t0, t);
    } else {
      if (t < t0) return false;
      t1 = std::min(t1, t);
    }
  }
  const double nax = ax + t0 * dx, nay = ay + t0 * dy;
  bx = ax + t1 * dx;
  by = ay + t1 * dy;
  ax = nax;
  ay = nay;
  return true;
}

// Sutherland-Hodgman clip of a polygon to r.
std::vector<std::array<double, 2>> clip_polygon(std::vector<std::array<double, 2>> poly,
                                                const Rect& r) {
  for (int edge = 0; edge < 4 && !poly.empty(); ++edge) {
    const auto inside = [&](const std::array<double, 2>& p) {
      switch (edge) {
        case 0:
          return p[0] >= r.x0;
        case 1:
          return p[0] <= r.x1;
        case 2:
          return p[1] >= r.y0;
        default:
          return p[1] <= r.y1;
      }
    };
    const auto cut = [&](const std::array<double, 2>& a, const std::array<double, 2>& b) {
      double t;
      switch (edge) {
        case 0:
          t = (r.x0 - a[0]) / (b[0] - a[0]);
          break;
        case 1:
          t = (r.x1 - a[0]) / (b[0] - a[0]);
          break;
        case 2:
          t = (r.y0 - a[1]) / (b[1] - a[1]);
          break;
        default:
          t = (r.y1 - a[1]) / (b[1] - a[1]);
          break;
      }
      return std::array<double, 2>{a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])};
    };
    std::vector<std::array<double, 2>> out;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const auto& cur = poly[i];
      const auto& prev = poly[(i + poly.size() - 1) % poly.size()];
      const bool ci = inside(cur), pi = inside(prev);
      if (ci) {
        if (!pi) out.push_back(cut(prev, cur));
        out.push_back(cur);
      } else if (pi) {
        out.push_back(cut(prev, cur));
      }
    }
    poly = std::move(out);
  }
  return poly;
}

bool closed_marker(Marker m) {
  return m != Marker::Cross && m != Marker::Plus && m != Marker::None;
}

void marker_path(cairo_t* cr, Marker m, double x, double y, double s) {
  const double h = s / 2;
  switch (m) {
    case Marker::None:
      break;
    case Marker::Circle:
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, h, 0, 2 * kPi);
      cairo_close_path(cr);
      break;
    case Marker::Square:
      cairo_rectangle(cr, x - 0.85 * h, y - 0.85 * h, 1.7 * h, 1.7 * h);
      break;
    case Marker::Diamond:
      cairo_move_to(cr, x, y - 1.15 * h);
      cairo_line_to(cr, x + 0.85 * h, y);
      cairo_line_to(cr, x, y + 1.15 * h);
      cairo_line_to(cr, x - 0.85 * h, y);
      cairo_close_path(cr);
      break;
    case Marker::TriangleUp:
    case Marker::TriangleDown: {
      const double d = m == Marker::TriangleUp ? 1 : -1;
      cairo_move_to(cr, x, y - d * 1.2 * h);
      cairo_line_to(cr, x + 1.04 * h, y + d * 0.6 * h);
      cairo_line_to(cr, x - 1.04 * h, y + d * 0.6 * h);
      cairo_close_path(cr);
      break;
    }
    case Marker::Cross:
      cairo_move_to(cr, x - h, y - h);
      cairo_line_to(cr, x + h, y + h);
      cairo_move_to(cr, x - h, y + h);
      cairo_line_to(cr, x + h, y - h);
      break;
    case Marker::Plus:
      cairo_move_to(cr, x - h, y);
      cairo_line_to(cr, x + h, y);
      cairo_move_to(cr, x, y - h);
      cairo_line_to(cr, x, y + h);
      break;
  }
}

// Draws the markers whose centres are in the path already built: fill or stroke as the shape needs.
void finish_markers(cairo_t* cr, const Style& s, const Color& c) {
  cairo_set_dash(cr, nullptr, 0, 0);
  if (closed_marker(s.marker)) {
    set_color(cr, s.hollow ? Color::gray(1.0) : c);
    if (s.hollow) {
      cairo_fill_preserve(cr);
      set_color(cr, c);
      cairo_set_line_width(cr, std::max(0.8, 0.6 * s.width));
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  } else {
    set_color(cr, c);
    cairo_set_line_width(cr, std::max(0.8, 0.7 * s.width));
    cairo_stroke(cr);
  }
}

std::uint32_t color_key(const Color& c) {
  return (static_cast<std::uint32_t>(to8(c.r)) << 24) |
         (static_cast<std::uint32_t>(to8(c.g)) << 16) |
         (static_cast<std::uint32_t>(to8(c.b)) << 8) | static_cast<std::uint32_t>(to8(c.a));
}

Color color_of_key(std::uint32_t k) {
  return {static_cast<double>((k >> 24) & 0xFFu) / 255.0,
          static_cast<double>((k >> 16) & 0xFFu) / 255.0,
          static_cast<double>((k >> 8) & 0xFFu) / 255.0, static_cast<double>(k & 0xFFu) / 255.0};
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

// Everything a panel needs to be drawn, worked out once by the layout.
struct PanelPlan {
  const Axes* ax = nullptr;
  AxisTicks xt, yt;
  Labels xl, yl;
  double ytick_w = 0, last_xtick_w = 0;
  // colour bar
  const DiskLayer* cb = nullptr;
  double cb_lo = 0, cb_hi = 1;
  AxisTicks cbt;
  Labels cbl;
  double cb_tick_w = 0;
  double cb_w = 0;  // width the colour bar takes right of the box
  // legend
  std::vector<LegendEntry> legend;
  std::vector<double> legend_col_w;
  double legend_w = 0, legend_h = 0;
  // margins and final geometry
  double left = 0, right = 0, top = 0, bottom = 0;
  PanelGeometry g;
  double cell_x = 0, cell_y = 0, cell_w = 0, cell_h = 0;
};

class Renderer {
 public:
  explicit Renderer(const Figure& f) : f_(f) {
    measure_surface_ = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
    m_ = cairo_create(measure_surface_);
    init_context(m_);
    plan();
  }
  ~Renderer() {
    cairo_destroy(m_);
    cairo_surface_destroy(measure_surface_);
  }
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  double width() const { return width_; }
  double height() const { return height_; }
  FigureGeometry geometry() const {
    FigureGeometry g;
    g.width = width_;
    g.height = height_;
    for (const auto& p : plans_) g.panels.push_back(p.g);
    return g;
  }
  void draw(cairo_t* cr, bool svg);
  const std::vector<TextRecord>& texts() const { return texts_; }
  // The figure's title, else the first panel title, else "figure".
  std::string title() const {
    if (!f_.title_.empty()) return f_.title_;
    for (const auto& a : f_.axes_)
      if (!a.title_.empty()) return a.title_;
    return "figure";
  }

 private:
  double text_w(const std::string& s, double size, bool bold = false) {
    set_font(m_, size, bold);
    cairo_text_extents_t te;
    cairo_text_extents(m_, s.c_str(), &te);
    return te.x_advance;
  }
  void font_metrics(double size, double& ascent, double& descent) {
    set_font(m_, size, false);
    cairo_font_extents_t fe;
    cairo_font_extents(m_, &fe);
    ascent = fe.ascent;
    descent = fe.descent;
  }
  double text_h(double size) {
    double a, d;
    font_metrics(size, a, d);
    return a + d;
  }

  void plan();
  void plan_axes(PanelPlan& p, const Range& xr, const Range& yr, double box_w, double box_h);
  void plan_colorbar(PanelPlan& p, double box_h);
  void plan_legend(PanelPlan& p);
  Range data_range(const Axes& a, bool x) const;

  void draw_panel(cairo_t* cr, const PanelPlan& p, bool svg);
  void draw_item(cairo_t* cr, const PanelPlan& p, const Axes::Item& item, bool svg);
  void draw_disks(cairo_t* cr, const PanelPlan& p, const DiskLayer& d);
  void draw_markers(cairo_t* cr, const PanelPlan& p, const Axes::LineItem& l);
  void draw_legend(cairo_t* cr, const PanelPlan& p);
  void draw_colorbar(cairo_t* cr, const PanelPlan& p);
  void text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign ha,
            VAlign va, double angle_deg, const Color& c, bool bold = false, bool box = false,
            bool describe = true);

  const Figure& f_;
  cairo_surface_t* measure_surface_ = nullptr;
  cairo_t* m_ = nullptr;
  std::vector<PanelPlan> plans_;
  double width_ = 0, height_ = 0, suptitle_h_ = 0;
  std::vector<TextRecord> texts_;
};

Range Renderer::data_range(const Axes& a, bool want_x) const {
  Range r;
  const Scale sx = a.xscale_, sy = a.yscale_;
  const auto add_pts = [&](const std::vector<double>& xs, const std::vector<double>& ys) {
    for (std::size_t i = 0; i < xs.size(); ++i)
      if (valid(sx, xs[i]) && valid(sy, ys[i])) r.add(want_x ? xs[i] : ys[i]);
  };
  for (const auto& item : a.items_) {
    if (const auto* l = std::get_if<Axes::LineItem>(&item))
      add_pts(l->x, l->y);
    else if (const auto* fi = std::get_if<Axes::FillItem>(&item))
      add_pts(fi->x, fi->y);
    else if (const auto* ref = std::get_if<Axes::RefItem>(&item)) {
      if (ref->vertical == want_x && valid(want_x ? sx : sy, ref->v)) r.add(ref->v);
    } else if (const auto* di = std::get_if<Axes::DiskItem>(&item)) {
      const auto& d = di->d;
      const auto& c = want_x ? d.x : d.y;
      const Scale s = want_x ? sx : sy;
      for (std::size_t i = 0; i < c.size(); ++i) {
        if (!std::isfinite(c[i]) || !std::isfinite(d.r[i])) continue;
        if (valid(s, c[i] - d.r[i])) r.add(c[i] - d.r[i]);
        if (valid(s, c[i] + d.r[i])) r.add(c[i] + d.r[i]);
      }
    }
  }
  return r;
}

namespace {

AxisTicks resolve_axis(const std::optional<std::pair<double, double>>& fixed, const Range& data,
                       Scale sc, bool tight, int target) {
  if (fixed && (std::isnan(fixed->first) || std::isnan(fixed->second))) {
    // One end fixed, the other automatic.
    const double f = std::isnan(fixed->first) ? fixed->second : fixed->first;
    Range r = data;
    if (valid(sc, f)) r.add(f);
    const AxisTicks a = sc == Scale::Log ? log_limits(r.lo, r.hi) : nice_limits(r.lo, r.hi, target);
    const double lo = std::isnan(fixed->first) ? a.lo : fixed->first;
    const double hi = std::isnan(fixed->second) ? a.hi : fixed->second;
    if (!(hi > lo)) return a;
    if (sc == Scale::Log) return log_ticks(lo, hi);
    return linear_ticks(lo, hi, target);
  }
  if (fixed) {
    const auto [lo, hi] = *fixed;
    if (sc == Scale::Log) {
      if (!(lo > 0 && hi > 0)) throw std::invalid_argument("plot: log axis limits must be > 0");
      return log_ticks(lo, hi);
    }
    return linear_ticks(lo, hi, target);
  }
  if (data.empty()) return sc == Scale::Log ? log_ticks(1, 10) : linear_ticks(0, 1, target);
  if (tight) {
    double lo = data.lo, hi = data.hi;
    if (sc == Scale::Log) {
      if (hi <= lo * (1 + 1e-12)) {
        lo /= 2;
        hi *= 2;
      }
      return log_ticks(lo, hi);
    }
    widen(lo, hi);
    return linear_ticks(lo, hi, target);
  }
  return sc == Scale::Log ? log_limits(data.lo, data.hi) : nice_limits(data.lo, data.hi, target);
}

}  // namespace

void Renderer::plan_axes(PanelPlan& p, const Range& xr, const Range& yr, double box_w,
                         double box_h) {
  const Axes& a = *p.ax;
  const double fs = f_.font_;
  int tx = std::clamp(static_cast<int>(box_w / (fs * 6.5)), 2, 10);
  const int ty = std::clamp(static_cast<int>(box_h / (fs * 4.0)), 2, 10);
  for (;;) {
    p.xt = resolve_axis(a.xlim_, xr, a.xscale_, a.tight_, tx);
    p.xl = a.xscale_ == Scale::Log ? log_labels(p.xt) : linear_labels(p.xt);
    double wmax = 0;
    for (const auto& s : p.xl.text) wmax = std::max(wmax, text_w(s, fs));
    if (tx <= 2 || static_cast<double>(p.xl.text.size()) * (wmax + 1.2 * fs) <= box_w) break;
    --tx;
  }
  p.yt = resolve_axis(a.ylim_, yr, a.yscale_, a.tight_, ty);
  p.yl = a.yscale_ == Scale::Log ? log_labels(p.yt) : linear_labels(p.yt);
  p.ytick_w = 0;
  for (const auto& s : p.yl.text) p.ytick_w = std::max(p.ytick_w, text_w(s, fs));
  p.last_xtick_w = p.xl.text.empty() ? 0 : text_w(p.xl.text.back(), fs);
}

void Renderer::plan_colorbar(PanelPlan& p, double box_h) {
  p.cb = nullptr;
  for (const auto& item : p.ax->items_) {
    const auto* di = std::get_if<Axes::DiskItem>(&item);
    if (!di) continue;
    const auto& d = di->d;
    if (!d.colors.empty() || !d.category.empty() || d.value.empty()) continue;
    Range r;
    for (double v : d.value)
      if (std::isfinite(v)) r.add(v);
    double lo = r.empty() ? 0 : r.lo, hi = r.empty() ? 1 : r.hi;
    if (d.symmetric) {
      const double m = std::max(std::fabs(lo), std::fabs(hi));
      lo = -m;
      hi = m;
    }
    if (d.vmin) lo = *d.vmin;
    if (d.vmax) hi = *d.vmax;
    if (!(hi > lo)) widen(lo, hi);
    if (!(hi > lo)) {
      lo = 0;
      hi = 1;
    }
    if (!d.colorbar) continue;  // the range is still needed for drawing, see draw_disks
    p.cb = &d;
    p.cb_lo = lo;
    p.cb_hi = hi;
    const double fs = f_.font_;
    p.cbt = linear_ticks(lo, hi, std::clamp(static_cast<int>(box_h / (fs * 3.5)), 2, 8));
    p.cbl = linear_labels(p.cbt);
    p.cb_tick_w = 0;
    for (const auto& s : p.cbl.text) p.cb_tick_w = std::max(p.cb_tick_w, text_w(s, 0.9 * fs));
    return;
  }
}

void Renderer::plan_legend(PanelPlan& p) {
  p.legend.clear();
  const Axes& a = *p.ax;
  if (a.legend_loc_ == Loc::None) return;
  const auto add = [&](LegendEntry::Kind kind, const std::string& label, const Style& st,
                       const Color& c, bool line, const FillStyle& fstyle) {
    LegendEntry e;
    e.kind = kind;
    e.label = label;
    e.s = st;
    e.c = c;
    e.line = line;
    e.f = fstyle;
    p.legend.push_back(std::move(e));
  };
  const Style no_style;
  const FillStyle no_fill;
  for (const auto& item : a.items_) {
    if (const auto* l = std::get_if<Axes::LineItem>(&item)) {
      if (!l->s.label.empty()) add(LegendEntry::Line, l->s.label, l->s, l->c, l->line, no_fill);
    } else if (const auto* r = std::get_if<Axes::RefItem>(&item)) {
      if (!r->s.label.empty()) {
        Style st = r->s;
        st.marker = Marker::None;
        add(LegendEntry::Line, st.label, st, r->c, true, no_fill);
      }
    } else if (const auto* fi = std::get_if<Axes::FillItem>(&item)) {
      if (!fi->s.label.empty()) add(LegendEntry::Patch, fi->s.label, no_style, fi->c, false, fi->s);
    } else if (const auto* di = std::get_if<Axes::DiskItem>(&item)) {
      for (const auto& [cat, label] : di->d.legend) {
        Color c = di->d.other;
        if (cat >= 0) {
          const auto k = static_cast<std::size_t>(cat);
          c = di->d.palette.empty() ? category_color(k) : di->d.palette[k % di->d.palette.size()];
        }
        add(LegendEntry::Disk, label, no_style, c, false, no_fill);
      }
    }
  }
  if (p.legend.empty()) return;
  const double fs = 0.9 * f_.font_;
  const std::size_t cols = std::min(static_cast<std::size_t>(a.legend_columns_), p.legend.size());
  const std::size_t rows = (p.legend.size() + cols - 1) / cols;
  p.legend_col_w.assign(cols, 0);
  for (std::size_t k = 0; k < p.legend.size(); ++k)
    p.legend_col_w[k / rows] = std::max(p.legend_col_w[k / rows], text_w(p.legend[k].label, fs));
  double w = 0;
  for (double cw : p.legend_col_w) w += 2.2 * fs + 0.5 * fs + cw;
  p.legend_w = w + static_cast<double>(cols - 1) * 1.0 * fs + 2 * 0.5 * fs;
  p.legend_h = static_cast<double>(rows) * 1.3 * fs + 2 * 0.45 * fs;
}

void Renderer::plan() {
  const double fs = f_.font_;
  const int rows = f_.rows_, cols = f_.cols_;
  width_ = f_.width_;
  suptitle_h_ = f_.title_.empty() ? 0 : 1.25 * fs * 1.3 + 0.5 * fs;
  const double cell_w = width_ / cols;
  const double cell_h_est =
      f_.height_ > 0 ? (f_.height_ - suptitle_h_) / rows : 0.7 * cell_w + 5 * fs;

  plans_.assign(f_.axes_.size(), {});
  std::vector<Range> xr(plans_.size()), yr(plans_.size());
  for (std::size_t k = 0; k < plans_.size(); ++k) {
    plans_[k].ax = &f_.axes_[k];
    xr[k] = data_range(f_.axes_[k], true);
    yr[k] = data_range(f_.axes_[k], false);
  }
  if (f_.share_x_)
    for (int c = 0; c < cols; ++c) {
      Range u;
      for (int r = 0; r < rows; ++r) u.merge(xr[static_cast<std::size_t>(r * cols + c)]);
      for (int r = 0; r < rows; ++r) xr[static_cast<std::size_t>(r * cols + c)] = u;
    }
  if (f_.share_y_)
    for (int r = 0; r < rows; ++r) {
      Range u;
      for (int c = 0; c < cols; ++c) u.merge(yr[static_cast<std::size_t>(r * cols + c)]);
      for (int c = 0; c < cols; ++c) yr[static_cast<std::size_t>(r * cols + c)] = u;
    }

  const double th = text_h(fs);
  const double tick_len = 0.4 * fs, tick_pad = 0.3 * fs, lab_pad = 0.35 * fs, pad = 0.6 * fs;
  for (std::size_t k = 0; k < plans_.size(); ++k) {
    PanelPlan& p = plans_[k];
    const Axes& a = *p.ax;
    const double box_w = cell_w - 7.5 * fs;
    double box_h = cell_h_est - 5.5 * fs;
    if (a.equal_ && !xr[k].empty() && !yr[k].empty()) {
      const double sx = fwd(a.xscale_, xr[k].hi) - fwd(a.xscale_, xr[k].lo);
      const double sy = fwd(a.yscale_, yr[k].hi) - fwd(a.yscale_, yr[k].lo);
      if (sx > 0 && sy > 0) box_h = std::min(f_.height_ > 0 ? box_h : 1e9, box_w * sy / sx);
    }
    plan_axes(p, xr[k], yr[k], std::max(box_w, 3 * fs), std::max(box_h, 3 * fs));
    plan_colorbar(p, std::max(box_h, 3 * fs));
    plan_legend(p);

    p.left = pad + (a.ylabel_.empty() ? 0 : th + lab_pad) + p.ytick_w + tick_pad + tick_len;
    p.bottom = pad + th + tick_pad + tick_len +
               ((a.xlabel_.empty() && p.xl.exponent.empty()) ? 0 : th + lab_pad);
    p.top = a.title_.empty() ? 0.5 * th + 0.2 * fs : pad + 1.1 * th + 0.4 * fs;
    if (!p.yl.exponent.empty()) p.top = std::max(p.top, pad + th + 0.3 * fs);
    p.cb_w = 0;
    if (p.cb) {
      p.cb_w = 0.8 * fs + 1.0 * fs + tick_len + tick_pad + p.cb_tick_w +
               (p.cb->colorbar_label.empty() ? 0 : lab_pad + th);
      if (!p.cbl.exponent.empty()) p.top = std::max(p.top, pad + th + 0.3 * fs);
    }
    p.right = pad + std::max({0.5 * p.last_xtick_w, 0.3 * fs, p.cb_w});
    if (!p.legend.empty() && a.legend_loc_ == Loc::OutsideRight) p.right += 0.8 * fs + p.legend_w;
  }

  // Align the boxes of a grid: common left/right margins per column, top/bottom per row.
  for (int c = 0; c < cols; ++c) {
    double l = 0, r = 0;
    for (int row = 0; row < rows; ++row) {
      const PanelPlan& p = plans_[static_cast<std::size_t>(row * cols + c)];
      l = std::max(l, p.left);
      r = std::max(r, p.right);
    }
    for (int row = 0; row < rows; ++row) {
      PanelPlan& p = plans_[static_cast<std::size_t>(row * cols + c)];
      p.left = l;
      p.right = r;
    }
  }
  for (int row = 0; row < rows; ++row) {
    double t = 0, b = 0;
    for (int c = 0; c < cols; ++c) {
      const PanelPlan& p = plans_[static_cast<std::size_t>(row * cols + c)];
      t = std::max(t, p.top);
      b = std::max(b, p.bottom);
    }
    for (int c = 0; c < cols; ++c) {
      PanelPlan& p = plans_[static_cast<std::size_t>(row * cols + c)];
      p.top = t;
      p.bottom = b;
    }
  }

  // Row heights.
  std::vector<double> row_h(static_cast<std::size_t>(rows), 0);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const std::size_t k = static_cast<std::size_t>(r * cols + c);
      const PanelPlan& p = plans_[k];
      double need;
      if (f_.height_ > 0) {
        need = (f_.height_ - suptitle_h_) / rows;
      } else {
        const double bw = std::max(cell_w - p.left - p.right, 10.0);
        double bh = 0.7 * bw;
        if (p.ax->equal_) {
          const double sx = std::fabs(fwd(p.ax->xscale_, p.xt.hi) - fwd(p.ax->xscale_, p.xt.lo));
          const double sy = std::fabs(fwd(p.ax->yscale_, p.yt.hi) - fwd(p.ax->yscale_, p.yt.lo));
          if (sx > 0 && sy > 0) bh = bw * sy / sx;
        }
        if (!p.legend.empty() && p.ax->legend_loc_ == Loc::OutsideRight)
          bh = std::max(bh, p.legend_h);
        need = p.top + p.bottom + std::max(bh, 2 * fs);
      }
      row_h[static_cast<std::size_t>(r)] = std::max(row_h[static_cast<std::size_t>(r)], need);
    }
  }
  height_ = suptitle_h_;
  for (double h : row_h) height_ += h;
  if (f_.height_ > 0) {
    height_ = f_.height_;
  } else {  // a whole number of points; the spare fraction goes to the last row
    const double whole = std::ceil(height_ - 1e-9);
    row_h.back() += whole - height_;
    height_ = whole;
  }

  double y = suptitle_h_;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      PanelPlan& p = plans_[static_cast<std::size_t>(r * cols + c)];
      p.cell_x = c * cell_w;
      p.cell_y = y;
      p.cell_w = cell_w;
      p.cell_h = row_h[static_cast<std::size_t>(r)];
      PanelGeometry& g = p.g;
      g.left = p.cell_x + p.left;
      g.top = p.cell_y + p.top;
      g.width = std::max(p.cell_w - p.left - p.right, 10.0);
      g.height = std::max(p.cell_h - p.top - p.bottom, 10.0);
      g.x0 = p.xt.lo;
      g.x1 = p.xt.hi;
      g.y0 = p.yt.lo;
      g.y1 = p.yt.hi;
      g.xscale = p.ax->xscale_;
      g.yscale = p.ax->yscale_;
      if (p.ax->equal_) {
        const double sx = std::fabs(fwd(g.xscale, g.x1) - fwd(g.xscale, g.x0));
        const double sy = std::fabs(fwd(g.yscale, g.y1) - fwd(g.yscale, g.y0));
        if (sx > 0 && sy > 0) {
          const double s = std::min(g.width / sx, g.height / sy);
          const double w = s * sx, h = s * sy;
          g.left += (g.width - w) / 2;
          g.top += (g.height - h) / 2;
          g.width = w;
          g.height = h;
        }
      }
    }
    y += row_h[static_cast<std::size_t>(r)];
  }
}

void Renderer::text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign ha,
                    VAlign va, double angle_deg, const Color& c, bool bold, bool box,
                    bool describe) {
  if (s.empty()) return;
  set_font(cr, size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr, s.c_str(), &te);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = te.x_advance;
  const double dx = ha == HAlign::Left ? 0 : ha == HAlign::Center ? -w / 2 : -w;
  double dy = 0;
  switch (va) {
    case VAlign::Baseline:
      dy = 0;
      break;
    case VAlign::Top:
      dy = fe.ascent;
      break;
    case VAlign::Bottom:
      dy = -fe.descent;
      break;
    case VAlign::Middle:
      dy = (fe.ascent - fe.descent) / 2;
      break;
  }
  const double phi = -angle_deg * kPi / 180.0;
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, phi);
  if (box) {
    const double m = 0.2 * size;
    cairo_rectangle(cr, dx - m, dy - fe.ascent - m / 2, w + 2 * m, fe.ascent + fe.descent + m);
    cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
    cairo_fill(cr);
  }
  cairo_move_to(cr, dx, dy);
  set_color(cr, c);
  cairo_show_text(cr, s.c_str());
  cairo_new_path(cr);
  cairo_restore(cr);
  const double sx = x + dx * std::cos(phi) - dy * std::sin(phi);
  const double sy = y + dx * std::sin(phi) + dy * std::cos(phi);
  texts_.push_back({sx, sy, size, -angle_deg, w, bold, describe, s});
}

void Renderer::draw(cairo_t* cr, bool svg) {
  init_context(cr);
  texts_.clear();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double fs = f_.font_;
  if (!f_.title_.empty())
    text(cr, f_.title_, width_ / 2, 0.5 * fs, 1.25 * fs, HAlign::Center, VAlign::Top, 0,
         Color::gray(0.05), true);
  for (const auto& p : plans_) draw_panel(cr, p, svg);
}

void Renderer::draw_panel(cairo_t* cr, const PanelPlan& p, bool svg) {
  const Axes& a = *p.ax;
  const PanelGeometry& g = p.g;
  const double fs = f_.font_;
  const double tick_len = 0.4 * fs, tick_pad = 0.3 * fs, lab_pad = 0.35 * fs;
  const double L = g.left, T = g.top, R = g.left + g.width, B = g.top + g.height;
  const Color ink = Color::gray(0.15);
  const double th = text_h(fs);

  // grid
  if (a.grid_) {
    cairo_set_line_width(cr, 0.5);
    cairo_set_dash(cr, nullptr, 0, 0);
    set_color(cr, Color::gray(0.88));
    for (double v : p.xt.ticks) {
      const double x = g.to_x(v);
      if (x > L + 0.5 && x < R - 0.5) {
        cairo_move_to(cr, x, T);
        cairo_line_to(cr, x, B);
      }
    }
    for (double v : p.yt.ticks) {
      const double y = g.to_y(v);
      if (y > T + 0.5 && y < B - 0.5) {
        cairo_move_to(cr, L, y);
        cairo_line_to(cr, R, y);
      }
    }
    cairo_stroke(cr);
  }

  // data, clipped to the box; markers whose centre is inside are drawn whole
  for (const auto& item : a.items_) {
    if (std::holds_alternative<Axes::TextItem>(item)) continue;
    cairo_save(cr);
    cairo_rectangle(cr, L, T, g.width, g.height);
    cairo_clip(cr);
    draw_item(cr, p, item, svg);
    cairo_restore(cr);
    if (const auto* l = std::get_if<Axes::LineItem>(&item)) draw_markers(cr, p, *l);
  }

  // frame and ticks
  cairo_set_dash(cr, nullptr, 0, 0);
  set_color(cr, ink);
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, L, T, g.width, g.height);
  cairo_stroke(cr);
  for (double v : p.xt.ticks) {
    const double x = g.to_x(v);
    cairo_move_to(cr, x, B);
    cairo_line_to(cr, x, B + tick_len);
  }
  for (double v : p.yt.ticks) {
    const double y = g.to_y(v);
    cairo_move_to(cr, L, y);
    cairo_line_to(cr, L - tick_len, y);
  }
  cairo_stroke(cr);
  cairo_set_line_width(cr, 0.6);
  for (double v : p.xt.minor) {
    const double x = g.to_x(v);
    cairo_move_to(cr, x, B);
    cairo_line_to(cr, x, B + 0.6 * tick_len);
  }
  for (double v : p.yt.minor) {
    const double y = g.to_y(v);
    cairo_move_to(cr, L, y);
    cairo_line_to(cr, L - 0.6 * tick_len, y);
  }
  cairo_stroke(cr);

  for (std::size_t k = 0; k < p.xt.ticks.size(); ++k)
    text(cr, p.xl.text[k], g.to_x(p.xt.ticks[k]), B + tick_len + tick_pad, fs, HAlign::Center,
         VAlign::Top, 0, ink, false, false, false);
  for (std::size_t k = 0; k < p.yt.ticks.size(); ++k)
    text(cr, p.yl.text[k], L - tick_len - tick_pad, g.to_y(p.yt.ticks[k]), fs, HAlign::Right,
         VAlign::Middle, 0, ink, false, false, false);
  const double xlab_y = B + tick_len + tick_pad + th + lab_pad;
  if (!p.xl.exponent.empty())
    text(cr, p.xl.exponent, R, xlab_y, 0.9 * fs, HAlign::Right, VAlign::Top, 0, ink, false, false,
         false);
  if (!p.yl.exponent.empty())
    text(cr, p.yl.exponent, L, T - 0.3 * fs, 0.9 * fs, HAlign::Left, VAlign::Bottom, 0, ink, false,
         false, false);
  text(cr, a.xlabel_, (L + R) / 2, xlab_y, fs, HAlign::Center, VAlign::Top, 0, ink);
  text(cr, a.ylabel_, L - tick_len - tick_pad - p.ytick_w - lab_pad, (T + B) / 2, fs,
       HAlign::Center, VAlign::Bottom, 90, ink);
  text(cr, a.title_, (L + R) / 2, T - 0.4 * fs, 1.1 * fs, HAlign::Center, VAlign::Bottom, 0,
       Color::gray(0.05));

  // annotations (not clipped)
  for (const auto& item : a.items_)
    if (const auto* t = std::get_if<Axes::TextItem>(&item)) {
      const double x = t->s.axes_coords ? L + t->x * g.width : g.to_x(t->x);
      const double y = t->s.axes_coords ? B - t->y * g.height : g.to_y(t->y);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      text(cr, t->text, x, y, t->s.size > 0 ? t->s.size : fs, t->s.halign, t->s.valign,
           t->s.rotation_deg, t->s.color, t->s.bold, t->s.box);
    }

  if (p.cb) draw_colorbar(cr, p);
  if (!p.legend.empty()) draw_legend(cr, p);
}

void Renderer::draw_item(cairo_t* cr, const PanelPlan& p, const Axes::Item& item, bool svg) {
  const PanelGeometry& g = p.g;
  const Rect box{g.left, g.top, g.left + g.width, g.top + g.height};
  if (const auto* l = std::get_if<Axes::LineItem>(&item)) {
    const double m = 2 * l->s.width + l->s.marker_size;
    const Rect r{box.x0 - m, box.y0 - m, box.x1 + m, box.y1 + m};
    const std::size_t n = l->x.size();
    std::vector<double> px(n), py(n);
    for (std::size_t i = 0; i < n; ++i) {
      px[i] = g.to_x(l->x[i]);
      py[i] = g.to_y(l->y[i]);
    }
    if (l->line && l->s.width > 0) {
      cairo_new_path(cr);
      bool pen = false;
      for (std::size_t i = 1; i < n; ++i) {
        double ax = px[i - 1], ay = py[i - 1], bx = px[i], by = py[i];
        if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(bx) || !std::isfinite(by) ||
            !clip_segment(ax, ay, bx, by, r)) {
          pen = false;
          continue;
        }
        if (!pen || ax != px[i - 1] || ay != py[i - 1]) cairo_move_to(cr, ax, ay);
        cairo_line_to(cr, bx, by);
        pen = bx == px[i] && by == py[i];
      }
      set_color(cr, l->c);
      cairo_set_line_width(cr, l->s.width);
      cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
      set_dash(cr, l->s.dash, l->s.width);
      cairo_stroke(cr);
    }
  } else if (const auto* fi = std::get_if<Axes::FillItem>(&item)) {
    std::vector<std::array<double, 2>> poly;
    for (std::size_t i = 0; i < fi->x.size(); ++i) {
      const double x = g.to_x(fi->x[i]), y = g.to_y(fi->y[i]);
      if (std::isfinite(x) && std::isfinite(y)) poly.push_back({x, y});
    }
    const double m = 2 * fi->s.edge_width + 2;
    poly = clip_polygon(std::move(poly), {box.x0 - m, box.y0 - m, box.x1 + m, box.y1 + m});
    if (poly.size() < 3) return;
    cairo_new_path(cr);
    cairo_move_to(cr, poly[0][0], poly[0][1]);
    for (std::size_t i = 1; i < poly.size(); ++i) cairo_line_to(cr, poly[i][0], poly[i][1]);
    cairo_close_path(cr);
    set_color(cr, fi->c.with_alpha(fi->c.a * std::clamp(fi->s.alpha, 0.0, 1.0)));
    if (fi->s.edge && fi->s.edge_width > 0) {
      cairo_fill_preserve(cr);
      set_color(cr, *fi->s.edge);
      cairo_set_dash(cr, nullptr, 0, 0);
      cairo_set_line_width(cr, fi->s.edge_width);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  } else if (const auto* ref = std::get_if<Axes::RefItem>(&item)) {
    const double v = ref->vertical ? g.to_x(ref->v) : g.to_y(ref->v);
    if (!std::isfinite(v)) return;
    cairo_new_path(cr);
    if (ref->vertical) {
      cairo_move_to(cr, v, box.y0);
      cairo_line_to(cr, v, box.y1);
    } else {
      cairo_move_to(cr, box.x0, v);
      cairo_line_to(cr, box.x1, v);
    }
    set_color(cr, ref->c);
    cairo_set_line_width(cr, ref->s.width);
    set_dash(cr, ref->s.dash, ref->s.width);
    cairo_stroke(cr);
  } else if (const auto* di = std::get_if<Axes::DiskItem>(&item)) {
    std::size_t visible = 0;
    const auto& d = di->d;
    for (std::size_t i = 0; i < d.x.size(); ++i)
      visible +=
          (d.x[i] + d.r[i] >= std::min(g.x0, g.x1) && d.x[i] - d.r[i] <= std::max(g.x0, g.x1) &&
           d.y[i] + d.r[i] >= std::min(g.y0, g.y1) && d.y[i] - d.r[i] <= std::max(g.y0, g.y1))
              ? 1
              : 0;
    if (svg && visible > f_.svg_raster_disks_) {
      // Embed the layer as an image: draw it on an image surface the size of the box.
      double scale = f_.svg_raster_scale_;
      scale = std::min({scale, 6000.0 / g.width, 6000.0 / g.height});
      const int w = std::max(1, static_cast<int>(std::ceil(g.width * scale)));
      const int h = std::max(1, static_cast<int>(std::ceil(g.height * scale)));
      cairo_surface_t* img = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
      cairo_t* c2 = cairo_create(img);
      init_context(c2);
      cairo_scale(c2, scale, scale);
      cairo_translate(c2, -g.left, -g.top);
      draw_disks(c2, p, di->d);
      const cairo_status_t st = cairo_status(c2);
      cairo_destroy(c2);
      cairo_surface_flush(img);
      if (st == CAIRO_STATUS_SUCCESS) {
        cairo_save(cr);
        cairo_translate(cr, g.left, g.top);
        cairo_scale(cr, 1 / scale, 1 / scale);
        cairo_set_source_surface(cr, img, 0, 0);
        cairo_paint(cr);
        cairo_restore(cr);
      }
      cairo_surface_destroy(img);
      if (st != CAIRO_STATUS_SUCCESS)
        throw RunError(std::string("plot: cannot draw a disk layer: ") +
                       cairo_status_to_string(st));
    } else {
      draw_disks(cr, p, di->d);
    }
  }
}

void Renderer::draw_markers(cairo_t* cr, const PanelPlan& p, const Axes::LineItem& l) {
  if (l.s.marker == Marker::None) return;
  const PanelGeometry& g = p.g;
  const Rect r{g.left - 0.5, g.top - 0.5, g.left + g.width + 0.5, g.top + g.height + 0.5};
  cairo_new_path(cr);
  for (std::size_t i = 0; i < l.x.size(); ++i) {
    const double x = g.to_x(l.x[i]), y = g.to_y(l.y[i]);
    if (std::isfinite(x) && std::isfinite(y) && r.contains(x, y))
      marker_path(cr, l.s.marker, x, y, l.s.marker_size);
  }
  finish_markers(cr, l.s, l.c);
}

void Renderer::draw_disks(cairo_t* cr, const PanelPlan& p, const DiskLayer& d) {
  const PanelGeometry& g = p.g;
  const std::size_t n = d.x.size();
  // The colormap range (the same one the colour bar shows).
  double lo = 0, hi = 1;
  if (d.colors.empty() && d.category.empty() && !d.value.empty()) {
    Range r;
    for (double v : d.value)
      if (std::isfinite(v)) r.add(v);
    lo = r.empty() ? 0 : r.lo;
    hi = r.empty() ? 1 : r.hi;
    if (d.symmetric) {
      const double m = std::max(std::fabs(lo), std::fabs(hi));
      lo = -m;
      hi = m;
    }
    if (d.vmin) lo = *d.vmin;
    if (d.vmax) hi = *d.vmax;
    if (!(hi > lo)) widen(lo, hi);
    if (!(hi > lo)) {
      lo = 0;
      hi = 1;
    }
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> order;  // (colour key, disk)
  order.reserve(n);
  const double L = g.left, T = g.top, R = g.left + g.width, B = g.top + g.height;
  for (std::size_t i = 0; i < n; ++i) {
    Color c = d.color;
    if (!d.colors.empty()) {
      c = d.colors[i];
    } else if (!d.category.empty()) {
      const int k = d.category[i];
      if (k < 0)
        c = d.other;
      else
        c = d.palette.empty() ? category_color(static_cast<std::size_t>(k))
                              : d.palette[static_cast<std::size_t>(k) % d.palette.size()];
    } else if (!d.value.empty()) {
      // 256 levels: indistinguishable from continuous, and it keeps the batches few.
      const double t = (d.value[i] - lo) / (hi - lo);
      c = colormap(d.cmap, std::isnan(t) ? t : std::round(std::clamp(t, 0.0, 1.0) * 255.0) / 255.0);
    }
    order.emplace_back(color_key(c), static_cast<std::uint32_t>(i));
  }
  std::sort(order.begin(), order.end());
  cairo_set_dash(cr, nullptr, 0, 0);
  std::size_t k = 0;
  while (k < order.size()) {
    const std::uint32_t key = order[k].first;
    cairo_new_path(cr);
    bool any = false;
    for (; k < order.size() && order[k].first == key; ++k) {
      const std::size_t i = order[k].second;
      const double cx = g.to_x(d.x[i]), cy = g.to_y(d.y[i]);
      const double rx = std::fabs(g.to_x(d.x[i] + d.r[i]) - cx);
      const double ry = std::fabs(g.to_y(d.y[i] + d.r[i]) - cy);
      if (!std::isfinite(cx) || !std::isfinite(cy) || !std::isfinite(rx) || !std::isfinite(ry) ||
          rx <= 0 || ry <= 0)
        continue;
      if (cx + rx < L || cx - rx > R || cy + ry < T || cy - ry > B) continue;
      cairo_new_sub_path(cr);
      if (std::fabs(rx - ry) <= 1e-3 * rx) {
        cairo_arc(cr, cx, cy, rx, 0, 2 * kPi);
      } else {
        cairo_save(cr);
        cairo_translate(cr, cx, cy);
        cairo_scale(cr, rx, ry);
        cairo_arc(cr, 0, 0, 1, 0, 2 * kPi);
        cairo_restore(cr);
      }
      cairo_close_path(cr);
      any = true;
    }
    if (!any) continue;
    set_color(cr, color_of_key(key));
    if (d.edge && d.edge_width > 0) {
      cairo_fill_preserve(cr);
      set_color(cr, *d.edge);
      cairo_set_line_width(cr, d.edge_width);
      cairo_stroke(cr);
    } else {
      cairo_fill(cr);
    }
  }
}

void Renderer::draw_colorbar(cairo_t* cr, const PanelPlan& p) {
  const PanelGeometry& g = p.g;
  const double fs = f_.font_;
  const double x = g.left + g.width + 0.8 * fs, w = 1.0 * fs;
  const double T = g.top, B = g.top + g.height;
  const Color ink = Color::gray(0.15);
  cairo_pattern_t* pat = cairo_pattern_create_linear(0, B, 0, T);
  for (int k = 0; k <= 32; ++k) {
    const double t = k / 32.0;
    const Color c = colormap(p.cb->cmap, t);
    cairo_pattern_add_color_stop_rgb(pat, t, c.r, c.g, c.b);
  }
  cairo_rectangle(cr, x, T, w, g.height);
  cairo_set_source(cr, pat);
  cairo_fill(cr);
  cairo_pattern_destroy(pat);
  set_color(cr, ink);
  cairo_set_line_width(cr, 0.6);
  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_rectangle(cr, x, T, w, g.height);
  cairo_stroke(cr);
  const double tick_len = 0.4 * fs, tick_pad = 0.3 * fs, lab_pad = 0.35 * fs;
  cairo_set_line_width(cr, 0.8);
  for (std::size_t k = 0; k < p.cbt.ticks.size(); ++k) {
    const double y = B - (p.cbt.ticks[k] - p.cb_lo) / (p.cb_hi - p.cb_lo) * g.height;
    cairo_move_to(cr, x + w, y);
    cairo_line_to(cr, x + w + tick_len, y);
    cairo_stroke(cr);
    text(cr, p.cbl.text[k], x + w + tick_len + tick_pad, y, 0.9 * fs, HAlign::Left, VAlign::Middle,
         0, ink, false, false, false);
  }
  if (!p.cbl.exponent.empty())
    text(cr, p.cbl.exponent, x, T - 0.3 * fs, 0.9 * fs, HAlign::Left, VAlign::Bottom, 0, ink, false,
         false, false);
  text(cr, p.cb->colorbar_label, x + w + tick_len + tick_pad + p.cb_tick_w + lab_pad, (T + B) / 2,
       fs, HAlign::Center, VAlign::Top, 90, ink);
}

void Renderer::draw_legend(cairo_t* cr, const PanelPlan& p) {
  const PanelGeometry& g = p.g;
  const double fs = 0.9 * f_.font_;
  const double m = 0.5 * f_.font_;
  const double L = g.left, T = g.top, R = g.left + g.width, B = g.top + g.height;
  const double w = p.legend_w, h = p.legend_h;
  Loc loc = p.ax->legend_loc_;
  double x = 0, y = 0;
  const auto place = [&](Loc l, double& px, double& py) {
    switch (l) {
      case Loc::UpperLeft:
        px = L + m;
        py = T + m;
        break;
      case Loc::LowerLeft:
        px = L + m;
        py = B - m - h;
        break;
      case Loc::LowerRight:
        px = R - m - w;
        py = B - m - h;
        break;
      case Loc::UpperCenter:
        px = (L + R - w) / 2;
        py = T + m;
        break;
      case Loc::LowerCenter:
        px = (L + R - w) / 2;
        py = B - m - h;
        break;
      case Loc::OutsideRight:
        px = R + p.cb_w + 0.8 * f_.font_;
        py = T;
        break;
      default:
        px = R - m - w;
        py = T + m;
        break;
    }
  };
  if (loc == Loc::Best) {
    // The corner (or edge centre) that covers the fewest data points.
    std::vector<std::array<double, 2>> pts;
    for (const auto& item : p.ax->items_) {
      if (const auto* l = std::get_if<Axes::LineItem>(&item)) {
        const std::size_t n = l->x.size();
        const std::size_t stride = std::max<std::size_t>(1, n / 2000);
        for (std::size_t i = 0; i < n; i += stride) {
          const double ax = g.to_x(l->x[i]), ay = g.to_y(l->y[i]);
          if (!std::isfinite(ax) || !std::isfinite(ay)) continue;
          pts.push_back({ax, ay});
          if (l->line && i + stride < n) {
            const double bx = g.to_x(l->x[i + stride]), by = g.to_y(l->y[i + stride]);
            if (std::isfinite(bx) && std::isfinite(by))
              for (int s = 1; s < 8; ++s)
                pts.push_back({ax + (bx - ax) * s / 8.0, ay + (by - ay) * s / 8.0});
          }
        }
      } else if (const auto* fi = std::get_if<Axes::FillItem>(&item)) {
        for (std::size_t i = 0; i < fi->x.size(); ++i)
          pts.push_back({g.to_x(fi->x[i]), g.to_y(fi->y[i])});
      } else if (const auto* di = std::get_if<Axes::DiskItem>(&item)) {
        const std::size_t n = di->d.x.size();
        const std::size_t stride = std::max<std::size_t>(1, n / 4000);
        for (std::size_t i = 0; i < n; i += stride)
          pts.push_back({g.to_x(di->d.x[i]), g.to_y(di->d.y[i])});
      }
    }
    std::size_t best = std::numeric_limits<std::size_t>::max();
    for (Loc c : {Loc::UpperRight, Loc::UpperLeft, Loc::LowerLeft, Loc::LowerRight,
                  Loc::UpperCenter, Loc::LowerCenter}) {
      double cx, cy;
      place(c, cx, cy);
      std::size_t cnt = 0;
      for (const auto& q : pts)
        if (q[0] >= cx && q[0] <= cx + w && q[1] >= cy && q[1] <= cy + h) ++cnt;
      if (cnt < best) {
        best = cnt;
        x = cx;
        y = cy;
      }
    }
  } else {
    place(loc, x, y);
  }

  cairo_set_dash(cr, nullptr, 0, 0);
  cairo_rectangle(cr, x, y, w, h);
  cairo_set_source_rgba(cr, 1, 1, 1, 0.88);
  cairo_fill_preserve(cr);
  set_color(cr, Color::gray(0.75));
  cairo_set_line_width(cr, 0.6);
  cairo_stroke(cr);

  const std::size_t cols = p.legend_col_w.size();
  const std::size_t rows = (p.legend.size() + cols - 1) / cols;
  double cx = x + 0.5 * fs;
  for (std::size_t c = 0; c < cols; ++c) {
    for (std::size_t r = 0; r < rows; ++r) {
      const std::size_t k = c * rows + r;
      if (k >= p.legend.size()) break;
      const LegendEntry& e = p.legend[k];
      const double cy = y + 0.45 * fs + (static_cast<double>(r) + 0.5) * 1.3 * fs;
      const double sx0 = cx, sx1 = cx + 2.2 * fs;
      cairo_new_path(cr);
      switch (e.kind) {
        case LegendEntry::Line:
          if (e.line && e.s.width > 0) {
            cairo_move_to(cr, sx0, cy);
            cairo_line_to(cr, sx1, cy);
            set_color(cr, e.c);
            cairo_set_line_width(cr, e.s.width);
            set_dash(cr, e.s.dash, e.s.width);
            cairo_stroke(cr);
          }
          if (e.s.marker != Marker::None) {
            marker_path(cr, e.s.marker, (sx0 + sx1) / 2, cy, e.s.marker_size);
            finish_markers(cr, e.s, e.c);
          }
          break;
        case LegendEntry::Patch:
          cairo_rectangle(cr, sx0, cy - 0.4 * fs, sx1 - sx0, 0.8 * fs);
          set_color(cr, e.c.with_alpha(e.c.a * std::clamp(e.f.alpha, 0.0, 1.0)));
          if (e.f.edge && e.f.edge_width > 0) {
            cairo_fill_preserve(cr);
            set_color(cr, *e.f.edge);
            cairo_set_dash(cr, nullptr, 0, 0);
            cairo_set_line_width(cr, e.f.edge_width);
            cairo_stroke(cr);
          } else {
            cairo_fill(cr);
          }
          break;
        case LegendEntry::Disk:
          cairo_arc(cr, (sx0 + sx1) / 2, cy, 0.4 * fs, 0, 2 * kPi);
          set_color(cr, e.c);
          cairo_fill(cr);
          break;
      }
      text(cr, e.label, sx1 + 0.5 * fs, cy, fs, HAlign::Left, VAlign::Middle, 0, Color::gray(0.1));
    }
    cx += 2.2 * fs + 0.5 * fs + p.legend_col_w[c] + 1.0 * fs;
  }
}

// ===================================================================== output

FigureGeometry layout(const Figure& fig) { return Renderer(fig).geometry(); }

namespace {

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void check(cairo_status_t st, const char* what) {
  if (st != CAIRO_STATUS_SUCCESS)
    throw RunError(std::string("plot: cannot render ") + what + ": " + cairo_status_to_string(st));
}

}  // namespace

std::string render_png(const Figure& fig) {
  Renderer r(fig);
  const double s = fig.png_scale();
  const int w = std::max(1, static_cast<int>(std::lround(r.width() * s)));
  const int h = std::max(1, static_cast<int>(std::lround(r.height() * s)));
  cairo_surface_t* surf = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h);
  check(cairo_surface_status(surf), "a PNG (cannot create the image)");
  cairo_t* cr = cairo_create(surf);
  cairo_scale(cr, s, s);
  std::string out;
  try {
    r.draw(cr, false);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(surf);
    throw;
  }
  const cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_status_t wst = CAIRO_STATUS_SUCCESS;
  if (st == CAIRO_STATUS_SUCCESS) wst = cairo_surface_write_to_png_stream(surf, append_bytes, &out);
  cairo_surface_destroy(surf);
  check(st, "a PNG");
  check(wst, "a PNG");
  return out;
}

std::string render_svg(const Figure& fig) {
  Renderer r(fig);
  std::string out;
  cairo_surface_t* surf =
      cairo_svg_surface_create_for_stream(append_bytes, &out, r.width(), r.height());
  check(cairo_surface_status(surf), "an SVG");
  cairo_svg_surface_restrict_to_version(surf, CAIRO_SVG_VERSION_1_1);
  cairo_t* cr = cairo_create(surf);
  try {
    r.draw(cr, true);
  } catch (...) {
    cairo_destroy(cr);
    cairo_surface_destroy(surf);
    throw;
  }
  const cairo_status_t st = cairo_status(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surf);
  const cairo_status_t sst = cairo_surface_status(surf);
  cairo_surface_destroy(surf);
  check(st, "an SVG");
  check(sst, "an SVG");

  // The text itself: <title>, <desc>, and an invisible, selectable text layer.
  const std::string title = r.title();
  std::string desc;
  for (const auto& t : r.texts())
    if (t.describe) desc.append(desc.empty() ? "" : "; ").append(t.text);
  const std::size_t svg = out.find("<svg");
  const std::size_t open_end = svg == std::string::npos ? svg : out.find('>', svg);
  const std::size_t close = out.rfind("</svg>");
  if (open_end == std::string::npos || close == std::string::npos || close < open_end)
    throw RunError("plot: cairo wrote an SVG without an <svg> element");
  std::string layer =
      "<g fill=\"#000000\" fill-opacity=\"0\" font-family=\"DejaVu Sans, sans-serif\">\n";
  for (const auto& t : r.texts()) {
    layer.append("<text x=\"").append(fmt(t.x)).append("\" y=\"").append(fmt(t.y));
    layer.append("\" font-size=\"").append(fmt(t.size)).append("\"");
    if (t.bold) layer.append(" font-weight=\"bold\"");
    if (t.width > 0)
      layer.append(" textLength=\"")
          .append(fmt(t.width))
          .append("\" lengthAdjust=\"spacingAndGlyphs\"");
    if (t.angle_deg != 0)
      layer.append(" transform=\"rotate(")
          .append(fmt(t.angle_deg))
          .append(" ")
          .append(fmt(t.x))
          .append(" ")
          .append(fmt(t.y))
          .append(")\"");
    layer.append(">").append(markup_escape(t.text)).append("</text>\n");
  }
  layer += "</g>\n";
  out.insert(close, layer);
  std::string meta = "\n<title>";
  meta.append(markup_escape(title))
      .append("</title>\n<desc>")
      .append(markup_escape(desc))
      .append("</desc>");
  out.insert(open_end + 1, meta);
  return out;
}

void save_png(const Figure& fig, const std::string& path) {
  write_file_atomic(path, render_png(fig));
}
void save_svg(const Figure& fig, const std::string& path) {
  write_file_atomic(path, render_svg(fig));
}

void save(const Figure& fig, const std::string& path) {
  std::string ext;
  if (path.size() >= 4) {
    ext = path.substr(path.size() - 4);
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (ext == ".png") {
    save_png(fig, path);
  } else if (ext == ".svg") {
    save_svg(fig, path);
  } else {
    save_png(fig, path + ".png");
    save_svg(fig, path + ".svg");
  }
}

}  // namespace scarp::plot
