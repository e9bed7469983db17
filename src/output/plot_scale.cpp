// Ticks, tick labels and colours of the figures (plot.h), and the helpers the layout shares.
#include "output/plot_scale.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <span>
#include <fmt/format.h>

#include "output/strcat.h"

namespace scarp::plot {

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

}  // namespace

// ----- internal helpers (plot_scale.h) -----

namespace impl {

int to8(double c) { return static_cast<int>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0)); }

double clean(double v, double step) { return std::fabs(v) < step * 1e-9 ? 0.0 : v; }

// Widens a zero or tiny span around its value.
void widen(double& a, double& b) {
  if (b - a > 1e-12 * std::max({std::fabs(a), std::fabs(b), 1e-300})) return;
  const double d = a == 0 ? 1.0 : std::fabs(a) * 0.1;
  a -= d;
  b += d;
}

std::string superscript(int k) {
  static const char* digits[] = {"\u2070", "\u00b9", "\u00b2", "\u00b3", "\u2074",
                                 "\u2075", "\u2076", "\u2077", "\u2078", "\u2079"};
  std::string out = k < 0 ? "\u207b" : "";
  for (char c : std::to_string(std::abs(k))) out += digits[c - '0'];
  return out;
}

std::string plain_number(double v) {
  return unicode_minus(fmt::format("{:.10g}", v));
}

double fwd(Scale s, double v) {
  if (s == Scale::Log) return v > 0 ? std::log10(v) : std::numeric_limits<double>::quiet_NaN();
  return v;
}
bool valid(Scale s, double v) { return std::isfinite(v) && (s == Scale::Linear || v > 0); }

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

}  // namespace impl

using impl::clean;
using impl::plain_number;
using impl::to8;
using impl::widen;

// ===================================================================== colours

Color Color::hex(std::uint32_t v, double alpha) {
  return {static_cast<double>((v >> 16) & 0xFFu) / 255.0,
          static_cast<double>((v >> 8) & 0xFFu) / 255.0, static_cast<double>(v & 0xFFu) / 255.0,
          alpha};
}

std::string Color::css() const {
  return fmt::format("#{:02x}{:02x}{:02x}", to8(r), to8(g), to8(b));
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

std::vector<double> multiples(double a, double b, double step) {
  std::vector<double> t;
  const double k0 = std::ceil(a / step - 1e-9), k1 = std::floor(b / step + 1e-9);
  if (!(k1 - k0 < 1e4)) return t;  // guard against absurd ranges
  for (double k = k0; k <= k1; k += 1) t.push_back(clean(k * step, step));
  return t;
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

std::string tick_label(double v, double step) {
  if (!(step > 0) || !std::isfinite(step)) return plain_number(v);
  v = clean(v, step);
  const int decimals = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  std::string s = fmt::format("{:.{}f}", v, std::min(decimals, 15));
  if (s.find_first_not_of("-0.") == std::string::npos)
    s = decimals > 0 ? "0." + std::string(static_cast<std::size_t>(decimals), '0') : "0";
  return unicode_minus(s);
}

}  // namespace scarp::plot
