#include "output/plot_cairo.h"

#include <algorithm>
#include <string>

#include "engine/errors.h"

namespace scarp::plot::impl {

void check(cairo_status_t st, const char* what) {
  if (st != CAIRO_STATUS_SUCCESS)
    throw RunError(std::string("plot: cannot render ") + what + ": " + cairo_status_to_string(st));
}

cairo_status_t append_bytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

void init_context(cairo_t* cr) {
  const FontOptions fo(cairo_font_options_create());
  cairo_font_options_set_hint_metrics(fo.get(), CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_hint_style(fo.get(), CAIRO_HINT_STYLE_NONE);
  cairo_set_font_options(cr, fo.get());
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
}

void set_font(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}

void set_color(cairo_t* cr, const Color& c) { cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a); }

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

TextMeter::TextMeter()
    : surface_(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1)),
      cr_(cairo_create(surface_.get())) {
  init_context(cr_.get());
}

double TextMeter::width(const std::string& s, double size, bool bold) {
  set_font(cr_.get(), size, bold);
  cairo_text_extents_t te;
  cairo_text_extents(cr_.get(), s.c_str(), &te);
  return te.x_advance;
}

double TextMeter::height(double size) {
  set_font(cr_.get(), size, false);
  cairo_font_extents_t fe;
  cairo_font_extents(cr_.get(), &fe);
  return fe.ascent + fe.descent;
}

}  // namespace scarp::plot::impl
