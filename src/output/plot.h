// Figures on cairo: one description, drawn identically to PNG (cairo image surface) and SVG
// (cairo SVG surface).
//
//   plot::Figure fig;                                   // 480 pt wide, height automatic
//   auto& ax = fig.axes();
//   ax.title("Surface settlement").xlabel("g-level (g)").ylabel("settlement (mm)");
//   ax.line(g, s_dem, {.label = "DEM", .marker = plot::Marker::Circle});
//   ax.line(g, s_cf, {.label = "centrifuge", .dash = plot::Dash::Dashed});
//   plot::save(fig, "out/fig15");                       // out/fig15.png and out/fig15.svg
//
//   plot::Figure bed(640, 0, 3, 1);                     // three stacked panels (paper Fig. 9)
//   bed.share_x();
//   for (int k = 0; k < 3; ++k)
//     bed.axes(k).equal_aspect().tight().grid(false).disks({.x = x, .y = y, .r = r,
//                                                          .category = layer});
//
// Coordinates are data units; sizes (line widths, fonts, marker sizes, the figure) are points
// (1/72 inch).  PNG output has png_scale pixels per point (default 2).  Auto limits snap
// outward to the 1-2-5 tick grid unless the axes are tight(); fixed limits are used as given
// (lo > hi draws the axis reversed).  Non-finite values break lines; on a log axis values <= 0
// are skipped the same way.  Series without a colour take the next colour of the axes' cycle.
//
// Text is drawn with the DejaVu Sans font (any fontconfig sans-serif as a fallback); plain
// UTF-8, so Greek letters, primes and degree signs work ("σ′v (kPa)").  In SVG the glyphs are
// outlines (identical to the PNG), and the file also carries the text itself: a <title>, a
// <desc> listing titles, axis labels, legend entries and annotations, and an invisible text
// layer (every string, tick labels included) so the figure is searchable and selectable.
//
// Disk pictures batch the disks by colour: 80 000 disks render in about 0.25 s to PNG.  In
// SVG a disk layer with more than Figure::svg_raster_disks() visible disks is embedded as an
// image (about 0.5 s, 2 MB; as vectors the same layer is a 12 MB file).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace scarp::plot {

// ----- colours -----

struct Color {
  double r = 0, g = 0, b = 0, a = 1;  // each 0..1
  static Color hex(std::uint32_t rrggbb, double alpha = 1.0);
  static Color gray(double level, double alpha = 1.0) { return {level, level, level, alpha}; }
  Color with_alpha(double alpha) const { return {r, g, b, alpha}; }
  std::string css() const;  // "#rrggbb"
  bool operator==(const Color&) const = default;
};

// The line colour cycle: 8 colours readable on white and for colour-blind readers
// (Okabe & Ito), repeating.
Color cycle_color(std::size_t i);
// A categorical palette of 20 distinct colours (for marker layers, disk groups), repeating.
Color category_color(std::size_t i);

enum class Colormap {
  Viridis,    // perceptually uniform, dark blue -> yellow (magnitudes: shear strain, stress)
  Magma,      // perceptually uniform, black -> pale yellow
  Diverging,  // blue -> white -> red (signed values: rotation, dy)
  Gray,       // black -> white
};
// The colour at t in [0, 1] (clamped); NaN gives mid gray.
Color colormap(Colormap map, double t);

// ----- styles -----

enum class Dash { Solid, Dashed, Dotted, DashDot };
enum class Marker { None, Circle, Square, Diamond, TriangleUp, TriangleDown, Cross, Plus };
enum class Scale { Linear, Log };
enum class Loc {
  Best,
  UpperRight,
  UpperLeft,
  LowerLeft,
  LowerRight,
  UpperCenter,
  LowerCenter,
  OutsideRight,
  None
};
enum class HAlign { Left, Center, Right };
enum class VAlign { Top, Middle, Baseline, Bottom };

// Lines, markers and reference lines.
struct Style {
  std::string label{};           // legend entry; empty: not in the legend
  std::optional<Color> color{};  // default: next cycle colour (reference lines: dark gray)
  double width = 1.5;            // line width, pt
  Dash dash = Dash::Solid;
  Marker marker = Marker::None;  // scatter() uses Circle when None
  double marker_size = 5.0;      // pt
  bool hollow = false;           // markers filled white with a coloured edge
};

struct FillStyle {
  std::string label{};
  std::optional<Color> color{};  // default: next cycle colour
  double alpha = 0.35;           // fill opacity (times color.a)
  std::optional<Color> edge{};   // outline; none by default
  double edge_width = 1.0;       // pt
};

struct TextStyle {
  double size = 0;  // pt; 0: the figure's font size
  Color color = Color::gray(0.1);
  HAlign halign = HAlign::Left;
  VAlign valign = VAlign::Baseline;
  double rotation_deg = 0;   // counter-clockwise
  bool axes_coords = false;  // x, y as fractions of the axes box (0,0 bottom left)
  bool bold = false;
  bool box = false;  // a white box behind the text
};

// A disk picture layer.  Colour per disk, first of: colors (explicit), category (palette
// index; negative: `other`), value (through cmap, with a colour bar: the axes show the bar of
// their first value-coloured layer), else `color`.  All arrays that are given have x.size()
// entries.  Disks need linear axes to stay round (with equal_aspect()).
struct DiskLayer {
  std::vector<double> x{}, y{}, r{};  // centres and radii, data units
  std::vector<Color> colors{};
  std::vector<int> category{};  // e.g. marker layer; -1 for "none"
  std::vector<double> value{};  // e.g. rotation, shear strain
  Color color = Color::hex(0x9aa4b1);
  std::vector<Color> palette{};     // categorical palette; empty: category_color()
  Color other = Color::gray(0.82);  // negative categories
  Colormap cmap = Colormap::Viridis;
  std::optional<double> vmin{}, vmax{};  // colormap range; default the data range
  bool symmetric = false;                // default range +-max|value| (diverging maps)
  bool colorbar = true;
  std::string colorbar_label{};                       // e.g. "rotation (°)"
  std::vector<std::pair<int, std::string>> legend{};  // (category, label) legend entries
  std::optional<Color> edge{};                        // disk outlines; none by default
  double edge_width = 0.25;                           // pt
};

// ----- ticks (public for tests and for callers that need the same grid) -----

// The 1, 2 or 5 x 10^k step that divides span into about target intervals.
double nice_step(double span, int target = 6);
struct AxisTicks {
  double lo = 0, hi = 1, step = 1;  // limits; step 0 for log ticks
  std::vector<double> ticks{};      // major ticks, ascending, inside [lo, hi]
  std::vector<double> minor{};      // log axes: unlabelled minor ticks
};
// Loose limits: multiples of a nice step that cover [dmin, dmax] (a zero span is widened).
AxisTicks nice_limits(double dmin, double dmax, int target = 6);
// Ticks at multiples of a nice step inside fixed limits [lo, hi] (either order).
AxisTicks linear_ticks(double lo, double hi, int target = 6);
// Log axis (lo, hi > 0): decades, or 1-2-5 ticks when the range spans less than two decades;
// minor ticks at 2..9 x 10^k.  log_limits widens [dmin, dmax] outward to decades, or to the
// 1-2-5 series when the data span less than three decades.
AxisTicks log_ticks(double lo, double hi);
AxisTicks log_limits(double dmin, double dmax);
// A tick label for value v on a grid of the given step ("0.25", "−40", "1000"); Unicode minus.
std::string tick_label(double v, double step);

// ----- axes and figures -----

class Axes {
 public:
  Axes& title(std::string s);
  Axes& xlabel(std::string s);  // with the unit: "x (mm)"
  Axes& ylabel(std::string s);
  // Fixed limits; lo > hi reverses the axis.  NaN for one of them keeps that end automatic
  // (ylim(0, NAN): from zero up to the snapped data maximum).
  Axes& xlim(double lo, double hi);
  Axes& ylim(double lo, double hi);
  Axes& xscale(Scale s);
  Axes& yscale(Scale s);
  Axes& equal_aspect(bool on = true);      // one data unit is as long on x as on y
  Axes& tight(bool on = true);             // auto limits at the data range, not snapped to ticks
  Axes& grid(bool on = true);              // light grid at the major ticks (default on)
  Axes& legend(Loc loc, int columns = 1);  // default Best; shown when any entry has a label

  // Line through the points (markers per Style).  x and y must have the same size.
  Axes& line(std::span<const double> x, std::span<const double> y, Style s = {});
  // Markers only.
  Axes& scatter(std::span<const double> x, std::span<const double> y, Style s = {});
  // A filled polygon (closed automatically).
  Axes& fill(std::span<const double> x, std::span<const double> y, FillStyle s = {});
  // The band between y0(x) and y1(x) (e.g. a distortion zone); gaps where any value is NaN.
  Axes& fill_between(std::span<const double> x, std::span<const double> y0,
                     std::span<const double> y1, FillStyle s = {});
  // Reference lines across the whole axes box.
  Axes& vline(double x, Style s = {});
  Axes& hline(double y, Style s = {});
  Axes& text(double x, double y, std::string s, TextStyle st = {});
  Axes& disks(DiskLayer layer);

  // The colour the next series without an explicit colour will get.
  Color peek_color() const { return cycle_color(cycle_); }

 private:
  friend class Layout;  // plot_layout.h
  friend class Painter;  // plot_draw.h
  struct LineItem {
    std::vector<double> x{}, y{};
    Style s;
    Color c{};
    bool line = true;
  };
  struct FillItem {
    std::vector<double> x{}, y{};
    FillStyle s;
    Color c{};
  };
  struct RefItem {
    bool vertical = true;
    double v = 0;
    Style s;
    Color c{};
  };
  struct TextItem {
    double x = 0, y = 0;
    std::string text{};
    TextStyle s;
  };
  struct DiskItem {
    DiskLayer d;
  };
  using Item = std::variant<LineItem, FillItem, RefItem, TextItem, DiskItem>;
  Color take_color(const std::optional<Color>& c);

  std::string title_{}, xlabel_{}, ylabel_{};
  std::optional<std::pair<double, double>> xlim_{}, ylim_{};
  Scale xscale_ = Scale::Linear, yscale_ = Scale::Linear;
  bool equal_ = false, tight_ = false, grid_ = true;
  Loc legend_loc_ = Loc::Best;
  int legend_columns_ = 1;
  std::vector<Item> items_{};
  std::size_t cycle_ = 0;
};

class Figure {
 public:
  // rows x cols panels.  height_pt <= 0: automatic (panels with equal aspect get the height
  // their data needs, others about 0.7 of their width).
  explicit Figure(double width_pt = 480, double height_pt = 0, int rows = 1, int cols = 1);

  Axes& axes(int row = 0, int col = 0);  // throws std::out_of_range
  const Axes& axes(int row = 0, int col = 0) const;
  int rows() const { return rows_; }
  int cols() const { return cols_; }

  Figure& title(std::string s);                // over all panels
  Figure& share_x(bool on = true);             // panels in a column share auto x limits
  Figure& share_y(bool on = true);             // panels in a row share auto y limits
  Figure& font_size(double pt);                // base font size (default 10)
  Figure& png_scale(double px_per_pt);         // default 2
  Figure& svg_raster_disks(std::size_t n);     // default 20000; SIZE_MAX: always vector
  Figure& svg_raster_scale(double px_per_pt);  // resolution of such images, default 3

  double width_pt() const { return width_; }
  double png_scale() const { return png_scale_; }

 private:
  friend class Layout;  // plot_layout.h
  friend class Painter;  // plot_draw.h
  double width_, height_;
  int rows_, cols_;
  std::vector<Axes> axes_{};  // row-major
  std::string title_{};
  bool share_x_ = false, share_y_ = false;
  double font_ = 10;
  double png_scale_ = 2;
  std::size_t svg_raster_disks_ = 20000;
  double svg_raster_scale_ = 3;
};

// Where a layout put each panel: the plot box in points from the figure's top-left corner
// and the final axis limits.  to_x/to_y map data to figure points (multiply by png_scale for
// PNG pixels).
struct PanelGeometry {
  double left = 0, top = 0, width = 0, height = 0;
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // x0 at the left edge, y0 at the bottom edge
  Scale xscale = Scale::Linear, yscale = Scale::Linear;
  double to_x(double x) const;
  double to_y(double y) const;
};
struct FigureGeometry {
  double width = 0, height = 0;         // pt
  std::vector<PanelGeometry> panels{};  // row-major
};
FigureGeometry layout(const Figure& fig);

// ----- output (all throw scarp::RunError on failure) -----

std::string render_png(const Figure& fig);                  // the PNG file's bytes
std::string render_svg(const Figure& fig);                  // the SVG document
void save_png(const Figure& fig, const std::string& path);  // atomic
void save_svg(const Figure& fig, const std::string& path);  // atomic
// By extension: "x.png" or "x.svg" (any case) writes that; any other path is a stem and gets
// both stem.png and stem.svg.
void save(const Figure& fig, const std::string& path);

}  // namespace scarp::plot
