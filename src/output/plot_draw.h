// Internal to src/output (the figures, plot.h): the drawing.  A Painter draws a laid-out figure
// (plot_layout.h) on any cairo context -- an image surface for PNG, an SVG surface -- and
// records every string it draws, with its place, for the SVG's text layer (plot_svg.h).
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "output/plot.h"
#include "output/plot_layout.h"
#include "output/plot_svg.h"

namespace scarp::plot {

// (A friend of Axes and Figure.)
class Painter {
 public:
  explicit Painter(const Layout& layout) : l_(layout), f_(layout.figure()) {}

  // The whole figure on cr (a white page first).  svg: large disk layers are embedded as
  // images (Figure::svg_raster_disks).
  void draw(cairo_t* cr, bool svg);
  // What the last draw() wrote, in drawing order.
  const std::vector<impl::TextRecord>& texts() const { return texts_; }

 private:
  void draw_panel(cairo_t* cr, const impl::PanelPlan& p, bool svg);
  void draw_item(cairo_t* cr, const impl::PanelPlan& p, const Axes::Item& item, bool svg);
  void draw_disks(cairo_t* cr, const impl::PanelPlan& p, const DiskLayer& d);
  void draw_markers(cairo_t* cr, const impl::PanelPlan& p, const Axes::LineItem& l);
  void draw_legend(cairo_t* cr, const impl::PanelPlan& p);
  void draw_colorbar(cairo_t* cr, const impl::PanelPlan& p);
  void text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign ha,
            VAlign va, double angle_deg, const Color& c, bool bold = false, bool box = false,
            bool describe = true);

  const Layout& l_;
  const Figure& f_;
  std::vector<impl::TextRecord> texts_;
};

}  // namespace scarp::plot
