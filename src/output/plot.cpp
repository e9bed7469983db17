// The figures (plot.h): the description (Axes, Figure) and the output.  The work is done in
//   plot_scale   ticks, tick labels, colours and colour maps;
//   plot_layout  limits, margins, legends, colour bars: where everything goes (measures text);
//   plot_draw    the drawing, on any cairo surface (plot_cairo: owning cairo handles);
//   plot_svg     the text layer added to cairo's SVG.
#include "output/plot.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "io/atomic_file.h"
#include "output/plot_cairo.h"
#include "output/plot_draw.h"
#include "output/plot_layout.h"
#include "output/plot_svg.h"

namespace scarp::plot {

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

// ===================================================================== output

std::string render_png(const Figure& fig) {
  const Layout lay(fig);
  const double s = fig.png_scale();
  const int w = std::max(1, static_cast<int>(std::lround(lay.width() * s)));
  const int h = std::max(1, static_cast<int>(std::lround(lay.height() * s)));
  const impl::Surface surf(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
  impl::check(cairo_surface_status(surf.get()), "a PNG (cannot create the image)");
  {
    const impl::Context cr(cairo_create(surf.get()));
    cairo_scale(cr.get(), s, s);
    Painter(lay).draw(cr.get(), false);
    impl::check(cairo_status(cr.get()), "a PNG");
  }
  std::string out;
  impl::check(cairo_surface_write_to_png_stream(surf.get(), impl::append_bytes, &out), "a PNG");
  return out;
}

std::string render_svg(const Figure& fig) {
  const Layout lay(fig);
  Painter painter(lay);
  std::string out;  // declared before the surface, which writes into it until it is destroyed
  {
    const impl::Surface surf(
        cairo_svg_surface_create_for_stream(impl::append_bytes, &out, lay.width(), lay.height()));
    impl::check(cairo_surface_status(surf.get()), "an SVG");
    cairo_svg_surface_restrict_to_version(surf.get(), CAIRO_SVG_VERSION_1_1);
    {
      const impl::Context cr(cairo_create(surf.get()));
      painter.draw(cr.get(), true);
      impl::check(cairo_status(cr.get()), "an SVG");
    }
    cairo_surface_finish(surf.get());
    impl::check(cairo_surface_status(surf.get()), "an SVG");
  }
  return impl::add_text_layer(std::move(out), lay.title(), painter.texts());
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
