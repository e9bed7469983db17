// `scarp analyze` on a saved tiny fault run: the run summary holds the documented keys (every
// length at model and prototype scale), the figures are drawn, the study analysis and the
// report come out, and measured profiles are read and compared.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "config/experiment_toml.h"
#include "experiment/analyze.h"
#include "experiment/fault.h"
#include "experiment/specimen.h"
#include "experiment/study.h"
#include "fault_bed.h"
#include "io/atomic_file.h"

using namespace scarp;
using namespace scarp::fault_test;

namespace {

// One saved tiny run at 1 g in <root>/fault-1g, with the experiment file beside it.
ExperimentConfig tiny_study(const TempDir& t) {
  ExperimentConfig c = tiny_config(t.str());
  c.output.figures = true;
  write_file_atomic(t.str() + "/experiment.toml", dump_experiment(c));
  FaultOptions o;
  o.g_level = 1;
  o.specimen = tiny_bed();
  StageContext ctx;
  ctx.dir = t.str() + "/fault-1g";
  ctx.checkpoint_every_s = 1e9;
  run_fault(c, o, ctx);
  return c;
}

}  // namespace

TEST(Analyze, RunSummaryHasTheDocumentedKeys) {
  TempDir t("analyze_run");
  const ExperimentConfig c = tiny_study(t);
  const std::string dir = t.str() + "/fault-1g";
  // the configuration is found beside the run
  const ExperimentConfig cr = config_for_run(dir);
  EXPECT_EQ(cr.specimen.height_m, c.specimen.height_m);
  EXPECT_EQ(fingerprint(cr), fingerprint(c));
  const RunAnalysis a = analyze_fault_run(cr, dir, true);
  EXPECT_EQ(a.g_level, 1.0);
  EXPECT_EQ(a.profiles.dy_m.size(), 3u);
  EXPECT_NEAR(a.profiles.throw_m.back(), 0.003, 1e-6);
  EXPECT_EQ(a.metrics.size(), 3u);
  // a reverse fault lifts the hanging wall by about the throw
  EXPECT_GT(a.final_metrics.plateau_uplift_m, 0.5 * 0.003);
  EXPECT_LT(a.final_metrics.plateau_uplift_m, 1.5 * 0.003);
  EXPECT_EQ(a.hinges.size(), 4u);  // marker layers at 6, 12, 18, 24 mm (the top one lowered)
  const std::string js = read_file(dir + "/analysis/summary.json");
  for (const char* k :
       {"\"stage\": \"analyze\"", "\"g_level\"", "\"prototype_scale\"", "\"height_mm\"",
        "\"final_throw_mm\"", "\"surface\"", "\"footwall_level_mm\"", "\"plateau_uplift_mm\"",
        "\"scarp_x_mm\"", "\"max_slope_deg\"", "\"angular_distortion\"", "\"zone_start_x_mm\"",
        "\"zone_end_x_mm\"", "\"zone_width_mm\"", "\"equivalent_width_mm\"",
        "\"surface_by_throw\"", "\"throw_mm\"", "\"horizontal_strain\"", "\"max_extension\"",
        "\"max_shortening\"", "\"distortion_zone\"", "\"levels\"", "\"mean_band_width_mm\"",
        "\"near_surface_dip_deg\"", "\"curves_over_footwall\"", "\"rupture_outcrop\"",
        "\"reached\"", "\"increment_width_mm\"", "\"particles\"", "\"max_shear_strain\"",
        "\"reaction\"", "\"measured\"", "\"options\"", "\"figures\"", "\"prototype\"",
        "\"zone_start_x_m\"", "\"height_m\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;
  for (const std::string& f : a.figures) {
    EXPECT_TRUE(fs::exists(dir + "/" + f + ".png")) << f;
    EXPECT_TRUE(fs::exists(dir + "/" + f + ".svg")) << f;
  }
  EXPECT_GE(a.figures.size(), 6u);
  // the lengths follow the largest disk, or the grain given (scarp analyze --grain-m)
  double dmax = 0;
  const World bed = load_specimen(tiny_bed());
  for (double r : bed.radius()) dmax = std::max(dmax, 2.0 * r);
  EXPECT_EQ(a.grain_m, dmax);
  EXPECT_FALSE(a.grain_given);
  EXPECT_DOUBLE_EQ(a.windows.metrics.smoothing_half_width_m, 3.36 * dmax);
  EXPECT_NE(js.find("\"grain_from\": \"the largest disk diameter\""), std::string::npos);
  const RunAnalysis g = analyze_fault_run(cr, dir, false, nullptr, {.grain_m = 2.5 * dmax});
  EXPECT_TRUE(g.grain_given);
  EXPECT_EQ(g.grain_m, 2.5 * dmax);
  EXPECT_DOUBLE_EQ(g.windows.metrics.smoothing_half_width_m, 3.36 * 2.5 * dmax);
  EXPECT_DOUBLE_EQ(g.windows.strain_cutoff_m, 2.0 * 2.5 * dmax);
  EXPECT_DOUBLE_EQ(g.windows.hinge_grid_m, std::max(1e-4, std::min(0.001, 2.5 * dmax / 3.0)));
  const std::string jg = read_file(dir + "/analysis/summary.json");
  EXPECT_NE(jg.find("\"grain_from\": \"scarp analyze --grain-m\""), std::string::npos);
  EXPECT_NE(jg.find("\"grain_mm\""), std::string::npos);
  // the slip across the band over the window given (scarp analyze --slip-half-window-m,
  // --slip-end-fraction), else half the bed's height and its outer quarters
  EXPECT_DOUBLE_EQ(a.band_slip.half_window_m, 0.5 * cr.specimen.height_m);
  EXPECT_DOUBLE_EQ(a.band_slip.end_fraction, 0.25);
  const RunAnalysis s = analyze_fault_run(cr, dir, false, nullptr,
                                          {.slip_half_window_m = 0.03, .slip_end_fraction = 0.3});
  EXPECT_DOUBLE_EQ(s.band_slip.half_window_m, 0.03);
  EXPECT_DOUBLE_EQ(s.band_slip.end_fraction, 0.3);
  EXPECT_EQ(s.grain_m, dmax);  // the other lengths stay the run's
  const std::string js2 = read_file(dir + "/analysis/summary.json");
  EXPECT_NE(js2.find("\"window_from\": \"scarp analyze --slip-half-window-m / --slip-end-fraction\""), std::string::npos);
  EXPECT_NE(js2.find("\"half_window_mm\": 30"), std::string::npos);
}

TEST(Analyze, StudyAnalysisReportAndMeasuredProfiles) {
  TempDir t("analyze_study");
  ExperimentConfig c = tiny_study(t);
  // measured profiles at 1 g: a ramp, and one at another g-level that must be ignored
  const std::string meas = t.str() + "/measured.csv";
  {
    std::ofstream f(meas);
    f << "x_mm,dy_mm,throw_mm,g_level\n";
    for (int x = -25; x <= 55; x += 5) {
      const double dy = x < 0 ? 2.0 : x > 20 ? 0.0 : 2.0 * (1 - x / 20.0);
      f << x << "," << dy << ",2,1\n" << x << "," << 9.0 << ",2,80\n";
    }
  }
  c.output.measured_profiles_csv = meas;
  const std::vector<MeasuredProfile> mp = read_measured_profiles(meas);
  ASSERT_EQ(mp.size(), 2u);
  EXPECT_EQ(mp[0].x_m.size(), 17u);
  StageContext ctx;
  ctx.dir = t.str() + "/analyze";
  const StudyAnalysis s = analyze_study(c, ctx);
  ASSERT_EQ(s.runs.size(), 1u);
  ASSERT_EQ(s.runs[0].measured.size(), 1u);
  EXPECT_NEAR(s.runs[0].measured[0].throw_m, 0.002, 1e-12);
  EXPECT_GT(s.runs[0].measured[0].points, 10u);
  EXPECT_TRUE(std::isfinite(s.runs[0].measured[0].rms_m));
  EXPECT_LT(s.runs[0].measured[0].rms_m, 0.005);  // not the 9 mm of the 80 g rows
  EXPECT_TRUE(fs::exists(t.str() + "/analyze/summary.json"));
  const std::string js = read_file(t.str() + "/analyze/summary.json");
  for (const char* k : {"\"stage\": \"analyze-study\"", "\"runs\"", "\"trends\"",
                        "\"widest_band_at_lowest_g\"", "\"mean_band_width_mm\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;
  StudyResult r;
  r.analysis = s;
  r.faults.push_back(read_fault_result(t.str() + "/fault-1g"));
  const std::string rep = write_study_report(c, r);
  const std::string html = read_file(rep);
  EXPECT_NE(html.find("Against the paper"), std::string::npos);
  EXPECT_NE(html.find("-60"), std::string::npos);
  EXPECT_NE(html.find("<svg"), std::string::npos);
}

TEST(Analyze, NotARunIsAnInputError) {
  TempDir t("analyze_bad");
  const ExperimentConfig c = tiny_config(t.str());
  EXPECT_THROW(analyze_fault_run(c, t.str(), false), InputError);
}

TEST(Analyze, CompareProfilesAtCommonThrows) {
  ProfileSet a, b;
  for (int i = 0; i <= 100; ++i) a.x_m.push_back(-0.05 + 0.001 * i);
  for (int i = 0; i <= 50; ++i) b.x_m.push_back(-0.05 + 0.002 * i);
  a.target_m = {0.001, 0.002};
  b.target_m = {0.002, 0.003};
  for (double t : a.target_m) {
    std::vector<double> dy;
    for (double x : a.x_m) dy.push_back(x < 0 ? t : 0.0);
    a.dy_m.push_back(dy);
  }
  for (double t : b.target_m) {
    std::vector<double> dy;
    for (double x : b.x_m) dy.push_back((x < 0 ? t : 0.0) + 1e-5);
    b.dy_m.push_back(dy);
  }
  const std::vector<ProfileDifference> d = compare_profiles(a, b);
  ASSERT_EQ(d.size(), 1u);  // only 2 mm is common
  EXPECT_NEAR(d[0].throw_m, 0.002, 1e-15);
  EXPECT_EQ(d[0].points, a.x_m.size());
  // b is 0.01 mm higher everywhere, plus the interpolated step at x = 0 (one sample off)
  EXPECT_GT(d[0].rms_m, 0.99e-5);
  EXPECT_LT(d[0].rms_m, 2.5e-4);
  EXPECT_TRUE(d[0].within);
}
