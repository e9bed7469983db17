// Internal to src/output (the figures, plot.h): cairo as the figures use it.  Every cairo
// object is held by an owning handle (std::unique_ptr with the matching destroy function), so
// it is released on every path out, exceptions included; and the few settings every drawing
// context and every text measurement share live here.
#pragma once

#include <cairo.h>

#include <memory>
#include <string>

#include "output/plot.h"

namespace scarp::plot::impl {

// An owning handle: std::unique_ptr that calls cairo's destroy function for T.
template <class T, void (*Destroy)(T*)>
struct CairoDeleter {
  void operator()(T* p) const noexcept { Destroy(p); }
};
template <class T, void (*Destroy)(T*)>
using CairoHandle = std::unique_ptr<T, CairoDeleter<T, Destroy>>;

using Surface = CairoHandle<cairo_surface_t, cairo_surface_destroy>;
using Context = CairoHandle<cairo_t, cairo_destroy>;
using Pattern = CairoHandle<cairo_pattern_t, cairo_pattern_destroy>;
using FontOptions = CairoHandle<cairo_font_options_t, cairo_font_options_destroy>;

inline constexpr const char* kFont = "DejaVu Sans";

// Throws RunError "plot: cannot render <what>: <cairo's reason>" unless st is success.
void check(cairo_status_t st, const char* what);
// A cairo write function (PNG and SVG streams) appending to the std::string at closure.
cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length);

// The settings of every context that draws or measures: unhinted metrics and outlines (so the
// PNG and the SVG place the text alike), round line joins.
void init_context(cairo_t* cr);
void set_font(cairo_t* cr, double size, bool bold);
void set_color(cairo_t* cr, const Color& c);
void set_dash(cairo_t* cr, Dash d, double w);

// Text measurement for the layout, on a context of its own (a 1 x 1 image).
class TextMeter {
 public:
  TextMeter();
  double width(const std::string& s, double size, bool bold = false);  // the advance, pt
  double height(double size);  // of a line: the font's ascent + descent, pt

 private:
  Surface surface_;
  Context cr_;
};

}  // namespace scarp::plot::impl
