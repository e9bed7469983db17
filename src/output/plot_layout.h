// Internal to src/output (the figures, plot.h): the layout.  From a Figure it works out, once,
// everything the drawing needs -- each panel's axis limits, ticks and labels, colour bar,
// legend, margins and plot box, and the figure's size -- measuring text with cairo
// (plot_cairo.h) but drawing nothing.  layout() (plot.h) is its public face.
#pragma once

#include <algorithm>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "output/plot.h"
#include "output/plot_cairo.h"
#include "output/plot_scale.h"

namespace scarp::plot {

namespace impl {

// The range of some values (empty: lo > hi).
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

// The colour-map range of a value-coloured disk layer (the one its colour bar shows): vmin and
// vmax where given, else the finite values' range (symmetric: +-max|value|), widened when empty.
std::pair<double, double> value_range(const DiskLayer& d);

struct LegendEntry {
  enum Kind { Line, Patch, Disk } kind = Line;
  std::string label;
  Style s;
  Color c;
  bool line = true;
  FillStyle f;
};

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

}  // namespace impl

// (A friend of Axes and Figure.)
class Layout {
 public:
  explicit Layout(const Figure& f);
  Layout(const Layout&) = delete;
  Layout& operator=(const Layout&) = delete;

  const Figure& figure() const { return f_; }
  double width() const { return width_; }
  double height() const { return height_; }
  // The height of a line of text at the figure's font size.
  double line_height() const { return line_h_; }
  const std::vector<impl::PanelPlan>& panels() const { return plans_; }
  FigureGeometry geometry() const;
  // The figure's title, else the first panel title, else "figure".
  std::string title() const;

 private:
  void plan();
  void plan_axes(impl::PanelPlan& p, const impl::Range& xr, const impl::Range& yr, double box_w,
                 double box_h);
  void plan_colorbar(impl::PanelPlan& p, double box_h);
  void plan_legend(impl::PanelPlan& p);
  impl::Range data_range(const Axes& a, bool x) const;

  const Figure& f_;
  impl::TextMeter meter_;
  std::vector<impl::PanelPlan> plans_;
  double width_ = 0, height_ = 0, suptitle_h_ = 0, line_h_ = 0;
};

}  // namespace scarp::plot
