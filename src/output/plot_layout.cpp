#include "output/plot_layout.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <variant>

namespace scarp::plot {

using impl::fwd;
using impl::LegendEntry;
using impl::linear_labels;
using impl::log_labels;
using impl::PanelPlan;
using impl::Range;
using impl::valid;
using impl::widen;

double PanelGeometry::to_x(double x) const {
  const double a = fwd(xscale, x0), b = fwd(xscale, x1);
  return left + (fwd(xscale, x) - a) / (b - a) * width;
}
double PanelGeometry::to_y(double y) const {
  const double a = fwd(yscale, y0), b = fwd(yscale, y1);
  return top + height - (fwd(yscale, y) - a) / (b - a) * height;
}

FigureGeometry layout(const Figure& fig) { return Layout(fig).geometry(); }

std::pair<double, double> impl::value_range(const DiskLayer& d) {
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
  return {lo, hi};
}

Layout::Layout(const Figure& f) : f_(f) { plan(); }

FigureGeometry Layout::geometry() const {
  FigureGeometry g;
  g.width = width_;
  g.height = height_;
  for (const auto& p : plans_) g.panels.push_back(p.g);
  return g;
}

std::string Layout::title() const {
  if (!f_.title_.empty()) return f_.title_;
  for (const auto& a : f_.axes_)
    if (!a.title_.empty()) return a.title_;
  return "figure";
}

Range Layout::data_range(const Axes& a, bool want_x) const {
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

void Layout::plan_axes(PanelPlan& p, const Range& xr, const Range& yr, double box_w,
                       double box_h) {
  const Axes& a = *p.ax;
  const double fs = f_.font_;
  int tx = std::clamp(static_cast<int>(box_w / (fs * 6.5)), 2, 10);
  const int ty = std::clamp(static_cast<int>(box_h / (fs * 4.0)), 2, 10);
  for (;;) {
    p.xt = resolve_axis(a.xlim_, xr, a.xscale_, a.tight_, tx);
    p.xl = a.xscale_ == Scale::Log ? log_labels(p.xt) : linear_labels(p.xt);
    double wmax = 0;
    for (const auto& s : p.xl.text) wmax = std::max(wmax, meter_.width(s, fs));
    if (tx <= 2 || static_cast<double>(p.xl.text.size()) * (wmax + 1.2 * fs) <= box_w) break;
    --tx;
  }
  p.yt = resolve_axis(a.ylim_, yr, a.yscale_, a.tight_, ty);
  p.yl = a.yscale_ == Scale::Log ? log_labels(p.yt) : linear_labels(p.yt);
  p.ytick_w = 0;
  for (const auto& s : p.yl.text) p.ytick_w = std::max(p.ytick_w, meter_.width(s, fs));
  p.last_xtick_w = p.xl.text.empty() ? 0 : meter_.width(p.xl.text.back(), fs);
}

void Layout::plan_colorbar(PanelPlan& p, double box_h) {
  p.cb = nullptr;
  for (const auto& item : p.ax->items_) {
    const auto* di = std::get_if<Axes::DiskItem>(&item);
    if (!di) continue;
    const auto& d = di->d;
    if (!d.colors.empty() || !d.category.empty() || d.value.empty() || !d.colorbar) continue;
    const auto [lo, hi] = impl::value_range(d);
    p.cb = &d;
    p.cb_lo = lo;
    p.cb_hi = hi;
    const double fs = f_.font_;
    p.cbt = linear_ticks(lo, hi, std::clamp(static_cast<int>(box_h / (fs * 3.5)), 2, 8));
    p.cbl = linear_labels(p.cbt);
    p.cb_tick_w = 0;
    for (const auto& s : p.cbl.text)
      p.cb_tick_w = std::max(p.cb_tick_w, meter_.width(s, 0.9 * fs));
    return;
  }
}

void Layout::plan_legend(PanelPlan& p) {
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
    p.legend_col_w[k / rows] =
        std::max(p.legend_col_w[k / rows], meter_.width(p.legend[k].label, fs));
  double w = 0;
  for (double cw : p.legend_col_w) w += 2.2 * fs + 0.5 * fs + cw;
  p.legend_w = w + static_cast<double>(cols - 1) * 1.0 * fs + 2 * 0.5 * fs;
  p.legend_h = static_cast<double>(rows) * 1.3 * fs + 2 * 0.45 * fs;
}

void Layout::plan() {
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

  const double th = meter_.height(fs);
  line_h_ = th;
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

}  // namespace scarp::plot
