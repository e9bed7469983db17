#include "output/plot_draw.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <tuple>
#include <utility>
#include <variant>

#include "engine/errors.h"
#include "output/plot_cairo.h"
#include "output/plot_scale.h"

namespace scarp::plot {

using impl::LegendEntry;
using impl::PanelPlan;
using impl::set_color;
using impl::set_dash;
using impl::set_font;
using impl::to8;

namespace {

constexpr double kPi = std::numbers::pi;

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

}  // namespace

void Painter::text(cairo_t* cr, const std::string& s, double x, double y, double size, HAlign ha,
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

void Painter::draw(cairo_t* cr, bool svg) {
  impl::init_context(cr);
  texts_.clear();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double fs = f_.font_;
  if (!f_.title_.empty())
    text(cr, f_.title_, l_.width() / 2, 0.5 * fs, 1.25 * fs, HAlign::Center, VAlign::Top, 0,
         Color::gray(0.05), true);
  for (const auto& p : l_.panels()) draw_panel(cr, p, svg);
}

void Painter::draw_panel(cairo_t* cr, const PanelPlan& p, bool svg) {
  const Axes& a = *p.ax;
  const PanelGeometry& g = p.g;
  const double fs = f_.font_;
  const double tick_len = 0.4 * fs, tick_pad = 0.3 * fs, lab_pad = 0.35 * fs;
  const double L = g.left, T = g.top, R = g.left + g.width, B = g.top + g.height;
  const Color ink = Color::gray(0.15);
  const double th = l_.line_height();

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

void Painter::draw_item(cairo_t* cr, const PanelPlan& p, const Axes::Item& item, bool svg) {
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
      const impl::Surface img(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, w, h));
      cairo_status_t st;
      {
        const impl::Context c2(cairo_create(img.get()));
        impl::init_context(c2.get());
        cairo_scale(c2.get(), scale, scale);
        cairo_translate(c2.get(), -g.left, -g.top);
        draw_disks(c2.get(), p, di->d);
        st = cairo_status(c2.get());
      }
      cairo_surface_flush(img.get());
      if (st != CAIRO_STATUS_SUCCESS)
        throw RunError(std::string("plot: cannot draw a disk layer: ") +
                       cairo_status_to_string(st));
      cairo_save(cr);
      cairo_translate(cr, g.left, g.top);
      cairo_scale(cr, 1 / scale, 1 / scale);
      cairo_set_source_surface(cr, img.get(), 0, 0);
      cairo_paint(cr);
      cairo_restore(cr);
    } else {
      draw_disks(cr, p, di->d);
    }
  }
}

void Painter::draw_markers(cairo_t* cr, const PanelPlan& p, const Axes::LineItem& l) {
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

void Painter::draw_disks(cairo_t* cr, const PanelPlan& p, const DiskLayer& d) {
  const PanelGeometry& g = p.g;
  const std::size_t n = d.x.size();
  // The colormap range (the same one the colour bar shows).
  double lo = 0, hi = 1;
  if (d.colors.empty() && d.category.empty() && !d.value.empty())
    std::tie(lo, hi) = impl::value_range(d);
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

void Painter::draw_colorbar(cairo_t* cr, const PanelPlan& p) {
  const PanelGeometry& g = p.g;
  const double fs = f_.font_;
  const double x = g.left + g.width + 0.8 * fs, w = 1.0 * fs;
  const double T = g.top, B = g.top + g.height;
  const Color ink = Color::gray(0.15);
  {
    const impl::Pattern pat(cairo_pattern_create_linear(0, B, 0, T));
    for (int k = 0; k <= 32; ++k) {
      const double t = k / 32.0;
      const Color c = colormap(p.cb->cmap, t);
      cairo_pattern_add_color_stop_rgb(pat.get(), t, c.r, c.g, c.b);
    }
    cairo_rectangle(cr, x, T, w, g.height);
    cairo_set_source(cr, pat.get());
    cairo_fill(cr);
  }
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

void Painter::draw_legend(cairo_t* cr, const PanelPlan& p) {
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

}  // namespace scarp::plot
