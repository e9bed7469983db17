// The figure kinds the experiment stages draw, built from synthetic data: each must render to
// PNG and SVG.  Set SCARP_GALLERY_DIR=some/dir to keep the files (and an HTML page of them) for
// a look by eye.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "output/plot.h"
#include "output/report.h"

using namespace scarp;
using namespace scarp::plot;

namespace {

std::filesystem::path gallery_dir() {
  if (const char* d = std::getenv("SCARP_GALLERY_DIR")) return d;
  return std::filesystem::temp_directory_path() / ("scarp_gallery_" + std::to_string(::getpid()));
}

void emit(const Figure& fig, const std::string& name, HtmlReport& rep) {
  const auto dir = gallery_dir();
  std::filesystem::create_directories(dir);
  save(fig, (dir / name).string());
  EXPECT_GT(std::filesystem::file_size(dir / (name + ".png")), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / (name + ".svg")), 1000u);
  rep.figure(fig, name);
}

// A smooth step: the surface uplift of a reverse fault, dy(x) for throw h.
double profile(double x, double h, double width) { return h / (1 + std::exp((x + 20) / width)); }

}  // namespace

TEST(Gallery, TheFiguresOfTheStudy) {
  HtmlReport rep("scarp figure gallery");

  {  // settlement vs g-level: numerical (several Kn0) and measured
    Figure fig;
    auto& ax = fig.axes();
    ax.title("Surface settlement relative to 1 g").xlabel("g-level (g)").ylabel("settlement (mm)");
    const std::vector<double> g = {1, 10, 20, 30, 40, 50, 60, 70, 80};
    std::vector<double> meas;
    for (double n : g)
      meas.push_back(200 * std::pow(15.35 * n * 0.1, 0.6) / 4631 -
                     200 * std::pow(15.35 * 0.1, 0.6) / 4631);
    for (double kn0 : {0.4, 0.5, 0.6, 0.7}) {
      std::vector<double> s;
      for (double v : meas) s.push_back(v * 0.5 / kn0);
      char label[64];
      std::snprintf(label, sizeof label, "DEM, Kn0 = %.1f\u00d710\u2077 N/m", kn0);
      ax.line(g, s, {.label = label, .marker = Marker::Circle, .marker_size = 4});
    }
    ax.line(g, meas,
            {.label = "centrifuge (Eq. 2)",
             .color = Color::gray(0.1),
             .width = 2,
             .dash = Dash::Dashed,
             .marker = Marker::Square,
             .hollow = true});
    emit(fig, "fig15_settlement", rep);
  }
  {  // constrained modulus vs stress, log-log
    Figure fig;
    auto& ax = fig.axes();
    ax.xscale(Scale::Log).yscale(Scale::Log).title("Constrained modulus");
    ax.xlabel("\u03c3\u2032v (kPa)").ylabel("M (kPa)");
    std::vector<double> s, m;
    for (double v = 1.5; v < 130; v *= 1.3) {
      s.push_back(v);
      m.push_back(4631 * std::pow(v, 0.4));
    }
    ax.line(s, m, {.label = "M = 4631 \u03c3\u2070\u00b7\u2074"});
    ax.scatter(s, m, {.label = "DEM", .marker = Marker::TriangleUp});
    emit(fig, "modulus_loglog", rep);
  }
  {  // surface profiles at many throws, legend outside
    Figure fig(560);
    auto& ax = fig.axes();
    ax.title("Surface profiles, 80 g").xlabel("x (mm)").ylabel("dy (mm)").legend(Loc::OutsideRight);
    std::vector<double> x;
    for (double v = -300; v <= 500; v += 2) x.push_back(v);
    for (int k = 1; k <= 20; ++k) {
      const double h = 2.5 * k;
      std::vector<double> y;
      for (double v : x) y.push_back(profile(v, h, 8 + k));
      ax.line(x, y,
              {.label = k % 4 == 0 ? "h = " + std::to_string(static_cast<int>(h)) + " mm" : "",
               .color = colormap(Colormap::Viridis, k / 21.0),
               .width = 1.0});
    }
    ax.vline(-60, {.label = "uplift start (paper)", .dash = Dash::Dotted});
    ax.hline(0, {.color = Color::gray(0.5), .width = 0.6});
    ax.text(-55, 45, "full uplift", {.halign = HAlign::Left});
    emit(fig, "profiles_many_throws", rep);
  }
  {  // three g-levels stacked, with distortion zone bands on marker layers
    Figure fig(640, 0, 3, 1);
    fig.share_x().title("Marker layers and the distortion zone");
    const char* names[] = {"1 g", "40 g", "80 g"};
    for (int k = 0; k < 3; ++k) {
      auto& ax = fig.axes(k);
      ax.title(names[k]).ylabel("y (mm)").equal_aspect().ylim(0, 260);
      if (k == 2) ax.xlabel("x (mm)");
      std::vector<double> x;
      for (double v = -150; v <= 500; v += 5) x.push_back(v);
      for (int layer = 1; layer <= 10; ++layer) {
        std::vector<double> y;
        for (double v : x)
          y.push_back(20 * layer + profile(v + layer * 3.0, 50, 6 + 4 * (2 - k) + layer));
        ax.line(x, y, {.color = category_color(static_cast<std::size_t>(layer - 1)), .width = 1.0});
      }
      std::vector<double> bx = {0, 30, 70, 110}, lo = {0, 60, 130, 200}, hi = {0, 90, 160, 200};
      for (double& v : hi) v += 0;
      std::vector<double> ux = {0, 5, 30, 60}, uy = {0, 60, 130, 200};
      std::vector<double> lx = {0, 40, 90, 140 - 10.0 * k};
      ax.line(
          ux, uy,
          {.label = "upper bound", .color = Color::gray(0.1), .width = 1.6, .dash = Dash::Dashed});
      ax.line(
          lx, uy,
          {.label = "lower bound", .color = Color::gray(0.1), .width = 1.6, .dash = Dash::DashDot});
      std::vector<double> poly_x = ux, poly_y = uy;
      for (std::size_t i = lx.size(); i-- > 0;) {
        poly_x.push_back(lx[i]);
        poly_y.push_back(uy[i]);
      }
      ax.fill(poly_x, poly_y,
              {.label = "distortion zone", .color = Color::hex(0xD55E00), .alpha = 0.2});
    }
    emit(fig, "fig9_three_g_levels", rep);
  }
  {  // particle pictures: by marker layer, and by rotation with a colour bar
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(-150, 850), uy(0, 200);
    std::discrete_distribution<int> size({0.766, 0.078, 0.156});
    const double radii[] = {1.49, 1.05, 0.74};
    DiskLayer d;
    for (int i = 0; i < 28759; ++i) {
      d.x.push_back(ux(rng));
      d.y.push_back(uy(rng));
      d.r.push_back(radii[size(rng)]);
      const double y = d.y.back();
      const int band = static_cast<int>(std::lround(y / 20.0));
      d.category.push_back(std::fabs(y - 20 * band) < 2.0 && band > 0 ? band - 1 : -1);
      d.value.push_back(30 * std::exp(-std::pow((d.x.back() - 0.5 * y) / 25, 2)) - 3);
    }
    for (int layer = 0; layer < 10; layer += 3)
      d.legend.push_back({layer, "marker " + std::to_string(20 * (layer + 1)) + " mm"});
    DiskLayer rot = d;
    rot.category.clear();
    rot.legend.clear();
    rot.cmap = Colormap::Diverging;
    rot.symmetric = true;
    rot.colorbar_label = "rotation (\u00b0)";
    Figure fig(720, 0, 2, 1);
    fig.axes(0)
        .equal_aspect()
        .tight()
        .grid(false)
        .ylabel("y (mm)")
        .title("Marker layers")
        .legend(Loc::None)
        .disks(d);
    fig.axes(1)
        .equal_aspect()
        .tight()
        .grid(false)
        .xlabel("x (mm)")
        .ylabel("y (mm)")
        .title("Particle rotation")
        .disks(rot);
    emit(fig, "particles", rep);
    // zoom on the fault tip, with outlines
    Figure zoom(480);
    DiskLayer z = d;
    z.edge = Color::gray(0.3);
    z.legend.clear();
    zoom.axes()
        .equal_aspect()
        .xlim(-60, 60)
        .ylim(0, 60)
        .grid(false)
        .xlabel("x (mm)")
        .ylabel("y (mm)")
        .disks(z);
    emit(zoom, "particles_zoom", rep);
  }
  const auto dir = gallery_dir();
  rep.write((dir / "gallery.html").string());
  if (!std::getenv("SCARP_GALLERY_DIR")) std::filesystem::remove_all(dir);
}
