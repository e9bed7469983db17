// The usage examples in the output headers compile and run as written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include "output/json.h"
#include "output/plot.h"
#include "output/report.h"
#include "output/vtk.h"

using namespace scarp;

TEST(HeaderExamples, AllRun) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("scarp_examples_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = dir.string();

  // plot.h
  const std::vector<double> g = {1, 10, 20, 40, 80}, s_dem = {0, 0.15, 0.27, 0.44, 0.70},
                            s_cf = {0, 0.167, 0.281, 0.455, 0.718};
  plot::Figure fig;
  auto& ax = fig.axes();
  ax.title("Surface settlement").xlabel("g-level (g)").ylabel("settlement (mm)");
  ax.line(g, s_dem, {.label = "DEM", .marker = plot::Marker::Circle});
  ax.line(g, s_cf, {.label = "centrifuge", .dash = plot::Dash::Dashed});
  plot::save(fig, out + "/fig15");
  EXPECT_TRUE(std::filesystem::exists(out + "/fig15.png"));
  EXPECT_TRUE(std::filesystem::exists(out + "/fig15.svg"));

  const std::vector<double> x = {0, 3, 6}, y = {1, 1, 1}, r = {1.49, 1.05, 0.74};
  const std::vector<int> layer = {0, 1, -1};
  plot::Figure bed(640, 0, 3, 1);
  bed.share_x();
  for (int k = 0; k < 3; ++k)
    bed.axes(k).equal_aspect().tight().grid(false).disks(
        {.x = x, .y = y, .r = r, .category = layer});
  EXPECT_NO_THROW(plot::render_png(bed));

  // json.h
  const std::vector<double> settlements = s_cf;
  Json sj = Json::object();
  sj.set("g_level", 40).set("kn0_N_m", 0.5e7).set("label", "40gRtest21");
  sj.set("settlement_mm", Json::array(settlements));
  sj["fit"].set("rmse_mm", 0.012);
  write_json(out + "/summary.json", sj);
  EXPECT_EQ(sj.dump(0),
            "{\"g_level\":40,\"kn0_N_m\":5e+06,\"label\":\"40gRtest21\","
            "\"settlement_mm\":[0,0.167,0.281,0.455,0.718],\"fit\":{\"rmse_mm\":0.012}}");

  // vtk.h
  World world;
  world.add_ball(0.0, 0.01, 1.49e-3, BallMaterial{}, 2);
  world.add_wall({.ax = -0.15, .ay = 0, .bx = 0, .by = 0});
  const std::vector<int> layer_ids = {2};
  std::filesystem::create_directories(out + "/vtk");
  VtkPolyData p = particles_to_vtk(world);
  p.add_point_data("marker_layer", layer_ids);
  write_vtp(out + "/vtk/balls_0012.vtp", p);
  write_vtp(out + "/vtk/walls_0012.vtp", walls_to_vtk(world.walls()));
  write_pvd(out + "/vtk/balls.pvd", {{0.0, "balls_0000.vtp"}, {0.5, "balls_0012.vtp"}});
  EXPECT_TRUE(std::filesystem::exists(out + "/vtk/balls.pvd"));

  // report.h
  HtmlReport rep("scarp: reverse fault through sand");
  rep.section("Calibration").paragraph("Settlement relative to 1 g.");
  rep.figure(fig, "Fig. 15: settlement vs g-level");
  Table t{.header = {"g-level (g)", "settlement (mm)"}};
  t.add_row({10, 0.167});
  rep.table(t);
  rep.comparison({.caption = "Against the paper",
                  .rows = {{.quantity = "band width at 80 g",
                            .unit = "mm",
                            .simulated = 41.0,
                            .reference = 25.0,
                            .tolerance = 10.0}}});
  rep.write(out + "/report.html");
  EXPECT_NE(rep.html().find("<td class=\"num bad\">16</td>"), std::string::npos);
  std::filesystem::remove_all(dir);
}
