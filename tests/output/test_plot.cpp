// Figures: tick generation, PNG/SVG output (decoded back and checked), disk pictures, panels.
#include <cairo.h>
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "output/plot.h"

namespace fs = std::filesystem;
using namespace scarp;
using namespace scarp::plot;

namespace {

fs::path temp_dir(const std::string& name) {
  fs::path d =
      fs::temp_directory_path() / ("scarp_test_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Mantissa of a 1-2-5 step.
double mantissa(double step) { return step / std::pow(10.0, std::floor(std::log10(step) + 1e-12)); }

bool is_125(double step) {
  const double m = mantissa(step);
  return std::fabs(m - 1) < 1e-9 || std::fabs(m - 2) < 1e-9 || std::fabs(m - 5) < 1e-9;
}

std::uint32_t be32(const std::string& s, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(s[at + 3]));
}

// A decoded PNG (cairo ARGB32, premultiplied; the figures are opaque).
struct Image {
  cairo_surface_t* s = nullptr;
  explicit Image(const std::string& png) {
    struct Reader {
      const std::string* data;
      std::size_t pos = 0;
    } rd{&png};
    s = cairo_image_surface_create_from_png_stream(
        [](void* closure, unsigned char* out, unsigned int len) {
          auto* r = static_cast<Reader*>(closure);
          if (r->pos + len > r->data->size()) return CAIRO_STATUS_READ_ERROR;
          std::copy_n(r->data->data() + r->pos, len, out);
          r->pos += len;
          return CAIRO_STATUS_SUCCESS;
        },
        &rd);
  }
  ~Image() { cairo_surface_destroy(s); }
  bool ok() const { return cairo_surface_status(s) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(s); }
  int height() const { return cairo_image_surface_get_height(s); }
  // (r, g, b) 0..255 at pixel (x, y)
  std::array<int, 3> rgb(double x, double y) const {
    cairo_surface_flush(s);
    const int xi = static_cast<int>(x), yi = static_cast<int>(y);
    const unsigned char* d = cairo_image_surface_get_data(s);
    const int stride = cairo_image_surface_get_stride(s);
    std::uint32_t px;
    std::memcpy(&px, d + yi * stride + xi * 4, 4);
    return {static_cast<int>((px >> 16) & 0xFF), static_cast<int>((px >> 8) & 0xFF),
            static_cast<int>(px & 0xFF)};
  }
};

void expect_color(const std::array<int, 3>& got, const Color& want, int tol = 3) {
  EXPECT_NEAR(got[0], static_cast<double>(std::lround(want.r * 255)), tol);
  EXPECT_NEAR(got[1], static_cast<double>(std::lround(want.g * 255)), tol);
  EXPECT_NEAR(got[2], static_cast<double>(std::lround(want.b * 255)), tol);
}

// Frees cairo's and fontconfig's static caches at exit, so that LeakSanitizer (SCARP_SANITIZE
// builds) reports only real leaks, not the font data they keep for the process' life.
// fontconfig is loaded with cairo; FcFini is looked up so the tests need not link it.
class CairoCacheReset : public ::testing::Environment {
 public:
  void TearDown() override {
    cairo_debug_reset_static_data();
    if (void* fini = ::dlsym(RTLD_DEFAULT, "FcFini")) reinterpret_cast<void (*)()>(fini)();
  }
};
const auto* const kCairoReset = ::testing::AddGlobalTestEnvironment(new CairoCacheReset);

}  // namespace

// ----------------------------------------------------------------------------- ticks

TEST(Ticks, NiceStepIsOneTwoFive) {
  for (double span : {1e-9, 0.003, 0.7, 1.0, 3.3, 17.0, 80.0, 199.0, 1000.0, 4.2e6, 7.7e15})
    for (int target : {2, 3, 5, 6, 8, 10}) {
      const double s = nice_step(span, target);
      EXPECT_TRUE(is_125(s)) << span << " " << target << " -> " << s;
      const double n = span / s;
      EXPECT_GE(n, target / 2.6) << span << " " << target;
      EXPECT_LE(n, target * 2.6) << span << " " << target;
    }
}

TEST(Ticks, NiceLimitsCoverTheDataOnTheGrid) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> mag(-8, 8), u(-1, 1);
  for (int k = 0; k < 2000; ++k) {
    const double scale = std::pow(10.0, mag(rng));
    double a = u(rng) * scale, b = u(rng) * scale;
    if (k % 10 == 0) b = a;  // zero span
    const AxisTicks t = nice_limits(a, b, 6);
    const double lo = std::min(a, b), hi = std::max(a, b);
    ASSERT_TRUE(is_125(t.step)) << t.step;
    EXPECT_LE(t.lo, lo) << a << " " << b;
    EXPECT_GE(t.hi, hi) << a << " " << b;
    EXPECT_LT(t.lo, t.hi);
    ASSERT_GE(t.ticks.size(), 2u);
    EXPECT_LE(t.ticks.size(), 16u);
    EXPECT_NEAR(t.ticks.front(), t.lo, t.step * 1e-6);
    EXPECT_NEAR(t.ticks.back(), t.hi, t.step * 1e-6);
    for (std::size_t i = 1; i < t.ticks.size(); ++i)
      EXPECT_NEAR(t.ticks[i] - t.ticks[i - 1], t.step, t.step * 1e-6);
    // The limits are not wastefully loose: less than a step beyond the data on each side
    // (a zero span is widened first, so skip those).
    if (hi > lo) {
      EXPECT_LT(lo - t.lo, t.step * (1 + 1e-9));
      EXPECT_LT(t.hi - hi, t.step * (1 + 1e-9));
    }
  }
}

TEST(Ticks, TypicalRanges) {
  AxisTicks t = nice_limits(0, 80, 6);  // g-levels
  EXPECT_EQ(t.lo, 0);
  EXPECT_EQ(t.hi, 80);
  EXPECT_TRUE(t.step == 10 || t.step == 20);
  t = nice_limits(0.02, 0.718, 6);  // settlements, mm
  EXPECT_EQ(t.lo, 0);
  EXPECT_NEAR(t.hi, 0.8, 1e-12);
  EXPECT_NEAR(t.step, 0.1, 1e-12);
  t = nice_limits(-300, 500, 6);
  EXPECT_EQ(t.step, 100);
  EXPECT_EQ(t.lo, -300);
  EXPECT_EQ(t.hi, 500);
  t = nice_limits(-290, 510, 4);
  EXPECT_EQ(t.step, 200);
  EXPECT_EQ(t.lo, -400);
  EXPECT_EQ(t.hi, 600);
  // exact zero, no -0 or 1e-17 noise
  t = nice_limits(-0.3, 0.3, 6);
  bool has_zero = false;
  for (double v : t.ticks) has_zero = has_zero || (v == 0 && !std::signbit(v));
  EXPECT_TRUE(has_zero);
}

TEST(Ticks, LinearTicksInsideFixedLimits) {
  const AxisTicks t = linear_ticks(-150, 850, 6);
  EXPECT_EQ(t.lo, -150);
  EXPECT_EQ(t.hi, 850);
  EXPECT_TRUE(is_125(t.step));
  for (double v : t.ticks) {
    EXPECT_GE(v, -150);
    EXPECT_LE(v, 850);
    EXPECT_NEAR(std::remainder(v, t.step), 0, 1e-9);
  }
  const AxisTicks r = linear_ticks(10, 0, 5);  // reversed
  EXPECT_EQ(r.lo, 10);
  EXPECT_EQ(r.hi, 0);
  EXPECT_EQ(r.ticks.front(), 0);
  EXPECT_EQ(r.ticks.back(), 10);
}

TEST(Ticks, LogTicks) {
  AxisTicks t = log_limits(3.2, 4200);
  EXPECT_DOUBLE_EQ(t.lo, 1);
  EXPECT_DOUBLE_EQ(t.hi, 1e4);
  ASSERT_EQ(t.ticks.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_DOUBLE_EQ(t.ticks[k], std::pow(10.0, k));
  EXPECT_EQ(t.minor.size(), 4u * 8u);
  // Less than a decade: 1-2-5 labels.
  t = log_limits(12, 75);
  EXPECT_DOUBLE_EQ(t.lo, 10);
  EXPECT_DOUBLE_EQ(t.hi, 100);
  t = log_ticks(10, 80);
  std::vector<double> want = {10, 20, 50};
  ASSERT_EQ(t.ticks.size(), want.size());
  for (std::size_t k = 0; k < want.size(); ++k) EXPECT_DOUBLE_EQ(t.ticks[k], want[k]);
  // Under three decades: the 1-2-5 series, not whole decades.
  EXPECT_DOUBLE_EQ(log_limits(1.5, 128).lo, 1);
  EXPECT_DOUBLE_EQ(log_limits(1.5, 128).hi, 200);
  // Many decades: thinned to at most ~8 labels.
  t = log_limits(1e-12, 1e12);
  EXPECT_LE(t.ticks.size(), 9u);
  EXPECT_GE(t.ticks.size(), 4u);
}

TEST(Ticks, Labels) {
  EXPECT_EQ(tick_label(0.2, 0.1), "0.2");
  EXPECT_EQ(tick_label(40, 10), "40");
  EXPECT_EQ(tick_label(-40, 10), "\u221240");
  EXPECT_EQ(tick_label(1e-17, 0.1), "0.0");
  EXPECT_EQ(tick_label(-1e-17, 1), "0");
  EXPECT_EQ(tick_label(0.05, 0.05), "0.05");
  EXPECT_EQ(tick_label(2.5, 0.5), "2.5");
}

// ----------------------------------------------------------------------------- PNG / SVG

TEST(Figure, PngDecodesWithTheRightSizeAndPixels) {
  Figure fig(400, 300);
  fig.png_scale(2);
  auto& ax = fig.axes();
  ax.xlim(0, 10).ylim(0, 10).grid(false).xlabel("x (mm)").ylabel("y (mm)").title("square");
  const std::vector<double> sx = {2, 4, 4, 2}, sy = {2, 2, 4, 4};
  ax.fill(sx, sy, {.color = Color::hex(0xff0000), .alpha = 1.0});
  const std::vector<double> lx = {6, 9}, ly = {8, 8};
  ax.line(lx, ly, {.color = Color::hex(0x0000ff), .width = 6});
  const std::string png = render_png(fig);

  ASSERT_GT(png.size(), 33u);
  EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  EXPECT_EQ(png.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(png, 16), 800u);
  EXPECT_EQ(be32(png, 20), 600u);

  Image img(png);
  ASSERT_TRUE(img.ok());
  EXPECT_EQ(img.width(), 800);
  EXPECT_EQ(img.height(), 600);
  const FigureGeometry g = layout(fig);
  ASSERT_EQ(g.panels.size(), 1u);
  const PanelGeometry& p = g.panels[0];
  EXPECT_DOUBLE_EQ(g.width, 400);
  EXPECT_DOUBLE_EQ(g.height, 300);
  const double s = fig.png_scale();
  expect_color(img.rgb(p.to_x(3) * s, p.to_y(3) * s), Color::hex(0xff0000));
  expect_color(img.rgb(p.to_x(7.5) * s, p.to_y(8) * s), Color::hex(0x0000ff));
  expect_color(img.rgb(p.to_x(8) * s, p.to_y(3) * s), Color::hex(0xffffff));
  // the plot box lies inside the figure, with room for the labels
  EXPECT_GT(p.left, 20);
  EXPECT_GT(p.top, 10);
  EXPECT_LT(p.left + p.width, 400);
  EXPECT_LT(p.top + p.height, 290);
}

TEST(Figure, SvgCarriesTheLabelsAndEscapes) {
  Figure fig;
  fig.title("Settlement <vs> g & more");
  auto& ax = fig.axes();
  ax.xlabel("g-level (g)").ylabel("settlement (mm)");
  const std::vector<double> g = {1, 10, 20, 40, 80}, s = {0, 0.167, 0.281, 0.455, 0.718};
  ax.line(g, s, {.label = "centrifuge", .marker = Marker::Circle});
  ax.line(g, s, {.label = "DEM", .dash = Dash::Dashed, .marker = Marker::Square, .hollow = true});
  ax.vline(40, {.label = "40 g test"});
  ax.text(0.05, 0.9, "σ′v at 10 cm", {.axes_coords = true});
  const std::string svg = render_svg(fig);
  EXPECT_NE(svg.find("<svg"), std::string::npos);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  for (const char* t :
       {"g-level (g)", "settlement (mm)", "centrifuge", "DEM", "40 g test", "σ′v at 10 cm"})
    EXPECT_NE(svg.find(t), std::string::npos) << t;
  EXPECT_NE(svg.find("<title>Settlement &lt;vs&gt; g &amp; more</title>"), std::string::npos);
  EXPECT_EQ(svg.find("<vs>"), std::string::npos);
  // tick labels are in the text layer too, but not in the description
  EXPECT_NE(svg.find(">80</text>"), std::string::npos);
  const std::size_t d0 = svg.find("<desc>"), d1 = svg.find("</desc>");
  ASSERT_LT(d0, d1);
  const std::string desc = svg.substr(d0, d1 - d0);
  EXPECT_NE(desc.find("settlement (mm)"), std::string::npos);
  EXPECT_EQ(desc.find("; 80;"), std::string::npos);
  // well-formed-ish: one root, balanced text elements
  std::size_t opens = 0, closes = 0;
  for (std::size_t p = svg.find("<text"); p != std::string::npos; p = svg.find("<text", p + 1))
    ++opens;
  for (std::size_t p = svg.find("</text>"); p != std::string::npos; p = svg.find("</text>", p + 1))
    ++closes;
  EXPECT_EQ(opens, closes);
  EXPECT_GT(opens, 10u);
}

TEST(Figure, SaveWritesByExtensionOrBoth) {
  const fs::path d = temp_dir("save");
  Figure fig;
  const std::vector<double> x = {0, 1, 2}, y = {0, 1, 4};
  fig.axes().line(x, y);
  save(fig, (d / "stem").string());
  EXPECT_TRUE(fs::exists(d / "stem.png"));
  EXPECT_TRUE(fs::exists(d / "stem.svg"));
  save(fig, (d / "only.PNG").string());
  EXPECT_TRUE(fs::exists(d / "only.PNG"));
  EXPECT_FALSE(fs::exists(d / "only.PNG.svg"));
  save(fig, (d / "v1.5mm").string());  // a dot in the stem is not an extension
  EXPECT_TRUE(fs::exists(d / "v1.5mm.png"));
  EXPECT_TRUE(fs::exists(d / "v1.5mm.svg"));
  const std::string png = read_file((d / "stem.png").string());
  EXPECT_EQ(png.substr(1, 3), "PNG");
  for (const auto& e : fs::directory_iterator(d))  // no temporary files left behind
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << e.path();
  fs::remove_all(d);
}

TEST(Figure, RobustToBadData) {
  Figure fig(300, 0, 2, 2);
  const double nan = std::nan(""), inf = INFINITY;
  const std::vector<double> x = {0, 1, nan, 3, 4, 1e300, -inf}, y = {1, nan, 2, 3, -1e308, 5, 6};
  fig.axes(0, 0).line(x, y, {.marker = Marker::Cross});
  fig.axes(0, 1).yscale(Scale::Log).line(x, y);  // non-positive values skipped
  fig.axes(1, 0);                                // empty
  fig.axes(1, 1).xlim(0, 1).ylim(0, 1).line(std::vector<double>{-1e9, 1e9},
                                            std::vector<double>{-1e9, 1e9});
  EXPECT_NO_THROW(render_png(fig));
  EXPECT_NO_THROW(render_svg(fig));
  EXPECT_THROW(fig.axes(0, 0).line(std::vector<double>{1, 2}, std::vector<double>{1}),
               std::invalid_argument);
  EXPECT_THROW(fig.axes(2, 0), std::out_of_range);
  EXPECT_THROW(fig.axes().xlim(1, 1), std::invalid_argument);
}

TEST(Figure, LogAxesAndReversedAxes) {
  Figure fig(480, 0, 1, 2);
  const std::vector<double> s = {5, 20, 50, 100, 400, 800},
                            m = {2e4, 3.5e4, 5e4, 6.5e4, 1.1e5, 1.4e5};
  fig.axes(0, 0)
      .xscale(Scale::Log)
      .yscale(Scale::Log)
      .xlabel("σ′v (kPa)")
      .ylabel("M (kPa)")
      .line(s, m);
  fig.axes(0, 1).ylim(200, 0).line(m, s);  // depth-like axis, 0 at the top
  const FigureGeometry g = layout(fig);
  const PanelGeometry& a = g.panels[0];
  EXPECT_DOUBLE_EQ(a.x0, 5);  // 2.2 decades of data: snapped to the 1-2-5 series
  EXPECT_DOUBLE_EQ(a.x1, 1000);
  EXPECT_DOUBLE_EQ(a.y0, 2e4);  // less than a decade of data: snapped to the 1-2-5 series
  EXPECT_DOUBLE_EQ(a.y1, 2e5);
  EXPECT_NEAR(a.to_x(std::sqrt(5000.0)), a.left + a.width / 2, 1e-9);  // log mapping
  const PanelGeometry& b = g.panels[1];
  EXPECT_NEAR(b.to_y(0), b.top, 1e-9);
  EXPECT_NEAR(b.to_y(200), b.top + b.height, 1e-9);
  const std::string svg = render_svg(fig);
  EXPECT_NE(svg.find(">1000</text>"), std::string::npos);
  EXPECT_NE(svg.find(">10\u2075</text>"), std::string::npos);         // 10^5 with a superscript
  EXPECT_NE(svg.find(">5\u00d710\u2074</text>"), std::string::npos);  // 5x10^4, same style
}

TEST(Figure, StackedPanelsShareX) {
  Figure fig(640, 0, 3, 1);
  fig.share_x().title("three g-levels");
  const char* names[] = {"1 g", "40 g", "80 g"};
  for (int k = 0; k < 3; ++k) {
    const std::vector<double> x = {-200.0 + 10 * k, 300.0 - 20 * k}, y = {0, 1.0 + k};
    fig.axes(k).title(names[k]).line(x, y);
  }
  const FigureGeometry g = layout(fig);
  ASSERT_EQ(g.panels.size(), 3u);
  for (int k = 1; k < 3; ++k) {
    EXPECT_GT(g.panels[k].top, g.panels[k - 1].top + g.panels[k - 1].height);
    EXPECT_EQ(g.panels[k].x0, g.panels[0].x0);
    EXPECT_EQ(g.panels[k].x1, g.panels[0].x1);
  }
  EXPECT_LE(g.panels[0].x0, -200);
  EXPECT_GE(g.panels[0].x1, 300);
  const std::string svg = render_svg(fig);
  for (const char* n : names)
    EXPECT_NE(svg.find(std::string(">") + n + "</text>"), std::string::npos);
}

TEST(Figure, OneSidedLimits) {
  Figure fig(480, 0, 1, 2);
  const std::vector<double> x = {10, 80}, y = {0.02, 0.718};
  fig.axes(0, 0).ylim(0, NAN).xlim(NAN, 100).line(x, y);
  fig.axes(0, 1).ylim(NAN, 0.5).line(x, y);
  const FigureGeometry g = layout(fig);
  EXPECT_EQ(g.panels[0].y0, 0);
  EXPECT_NEAR(g.panels[0].y1, 0.8, 1e-12);
  EXPECT_EQ(g.panels[0].x0, 0);  // the automatic end snaps to the grid
  EXPECT_EQ(g.panels[0].x1, 100);
  EXPECT_EQ(g.panels[1].y0, 0);
  EXPECT_EQ(g.panels[1].y1, 0.5);
  EXPECT_THROW(fig.axes(0, 0).ylim(NAN, NAN), std::invalid_argument);
  EXPECT_THROW(fig.axes(0, 0).ylim(0, INFINITY), std::invalid_argument);
}

TEST(Figure, EqualAspect) {
  Figure fig(600);
  const std::vector<double> x = {-150, 850, 850, -150}, y = {0, 0, 200, 200};
  fig.axes().equal_aspect().tight().fill(x, y);
  const PanelGeometry p = layout(fig).panels[0];
  EXPECT_NEAR((p.x1 - p.x0) / (p.y1 - p.y0), p.width / p.height, 1e-9);
  EXPECT_DOUBLE_EQ(p.x0, -150);
  EXPECT_DOUBLE_EQ(p.x1, 850);
}

// ----------------------------------------------------------------------------- disks

TEST(Disks, ColoursAtKnownPlaces) {
  Figure fig(400, 300);
  DiskLayer d;
  d.x = {2, 7};
  d.y = {5, 5};
  d.r = {1.5, 1.5};
  d.category = {3, -1};
  d.legend = {{3, "marker layer 3"}};
  fig.axes().xlim(0, 10).ylim(0, 10).grid(false).disks(d);
  Image img(render_png(fig));
  ASSERT_TRUE(img.ok());
  const PanelGeometry p = layout(fig).panels[0];
  const double s = fig.png_scale();
  expect_color(img.rgb(p.to_x(2) * s, p.to_y(5) * s), category_color(3));
  expect_color(img.rgb(p.to_x(7) * s, p.to_y(5) * s), d.other);
  expect_color(img.rgb(p.to_x(4.5) * s, p.to_y(5) * s), Color::hex(0xffffff));
}

TEST(Disks, EightyThousandQuickly) {
  // A 1000 x 200 mm bed of 80 000 disks coloured by a value, with a colour bar.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ux(-150, 850), uy(0, 200), ur(0.37, 0.75);
  DiskLayer d;
  const std::size_t n = 80000;
  for (std::size_t i = 0; i < n; ++i) {
    d.x.push_back(ux(rng));
    d.y.push_back(uy(rng));
    d.r.push_back(ur(rng));
    d.value.push_back(std::sin(d.x.back() / 50) * 12);
  }
  d.symmetric = true;
  d.cmap = Colormap::Diverging;
  d.colorbar_label = "rotation (°)";
  DiskLayer by_layer = d;
  by_layer.value.clear();
  by_layer.category.resize(n);
  for (std::size_t i = 0; i < n; ++i) by_layer.category[i] = static_cast<int>(d.y[i] / 20);

  Figure fig(640, 0, 2, 1);
  fig.axes(0).equal_aspect().tight().grid(false).xlabel("x (mm)").ylabel("y (mm)").disks(d);
  fig.axes(1).equal_aspect().tight().grid(false).xlabel("x (mm)").ylabel("y (mm)").disks(by_layer);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string png = render_png(fig);
  const std::string svg = render_svg(fig);
  const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("[ info ] 2 x 80000 disks: PNG %zu kB + SVG %zu kB in %.2f s\n", png.size() / 1024,
              svg.size() / 1024, sec);
  // no timing assertion (timings never go into tests: this one failed on a loaded machine);
  // what keeps it quick is the raster path, checked here
  EXPECT_NE(svg.find("<image"), std::string::npos);  // rasterised inside the SVG
  EXPECT_LT(svg.size(), 8u << 20);
  EXPECT_NE(svg.find("rotation (°)"), std::string::npos);  // the colour bar label
  Image img(png);
  ASSERT_TRUE(img.ok());

  // The vector path (small layers) stays vector.
  Figure small;
  DiskLayer s3;
  s3.x = {0, 1, 2};
  s3.y = {0, 0, 0};
  s3.r = {0.5, 0.5, 0.5};
  s3.value = {0, 1, 2};
  small.axes().equal_aspect().disks(s3);
  const std::string svg3 = render_svg(small);
  EXPECT_EQ(svg3.find("<image"), std::string::npos);
  EXPECT_THROW(small.axes().disks(DiskLayer{.x = {1}, .y = {1}, .r = {}}), std::invalid_argument);
}

TEST(Colors, PalettesAndColormaps) {
  EXPECT_NE(cycle_color(0), cycle_color(1));
  EXPECT_EQ(cycle_color(0), cycle_color(8));
  for (std::size_t i = 0; i < 8; ++i) {  // readable on white: not too light
    const Color c = cycle_color(i);
    EXPECT_LT(0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b, 0.75) << i;
  }
  for (std::size_t i = 0; i < 20; ++i)
    for (std::size_t j = 0; j < i; ++j) EXPECT_NE(category_color(i), category_color(j));
  EXPECT_EQ(colormap(Colormap::Viridis, 0).css(), "#440154");
  EXPECT_EQ(colormap(Colormap::Viridis, 1).css(), "#fde725");
  EXPECT_EQ(colormap(Colormap::Viridis, 2).css(), "#fde725");  // clamped
  EXPECT_EQ(colormap(Colormap::Diverging, 0.5).css(), "#f7f7f7");
  EXPECT_EQ(Color::hex(0x0072B2).css(), "#0072b2");
}
