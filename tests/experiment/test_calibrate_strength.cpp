// The calibration's strength part on tiny specimens (8 disks wide, one confining stress, 3 %
// axial strain at a fast rate: these test the stage's wiring, not a converged strength).  The
// answer is constructed: a first run measures the points, a second run whose target is one
// point's measured angles must pick that point, reusing every test.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "experiment/biaxial.h"
#include "experiment/calibrate.h"
#include "experiment/study.h"
#include "output/report.h"
#include "io/atomic_file.h"
#include "support/test_files.h"

using namespace scarp;
using test::TempDir;
namespace fs = std::filesystem;

namespace {

ExperimentConfig tiny(const std::string& out) {
  ExperimentConfig c;
  c.name = "strength calibration tiny";
  c.threads = 1;
  c.specimen.deposition_damping = 0.1;
  c.biaxial.width_disks = 8;
  c.biaxial.axial_strain_end = 0.03;
  c.biaxial.record_every = 0.002;
  c.biaxial.max_inertial_number = 1e-3;
  c.calibration.strength_confining_kPa = {50};
  c.calibration.strength_rolling_friction_grid = {0.0, 0.4};
  c.output.dir = out;
  c.output.vtk = false;
  c.output.figures = false;
  return c;
}

StageContext context(const std::string& dir) {
  StageContext ctx;
  ctx.dir = dir;
  ctx.checkpoint_every_s = 1e9;
  return ctx;
}

CalibrateOptions strength_only() {
  CalibrateOptions o;
  o.stiffness = false;
  return o;
}

}  // namespace

TEST(CalibrateStrength, PointsAreBiaxialStagesAndTheTargetPointIsPicked) {
  TempDir t("calibrate_strength");
  ExperimentConfig c = tiny(t.str());
  c.output.figures = true;
  const std::string dir = t.str() + "/calibrate";
  const CalibrateResult a = run_calibrate(c, context(dir), strength_only());
  EXPECT_FALSE(a.stiffness);
  EXPECT_TRUE(a.pairs.empty());
  const StrengthCalibration& s = a.strength;
  ASSERT_TRUE(s.ran);
  ASSERT_EQ(s.points.size(), 2u);
  for (const StrengthPointResult& p : s.points) {
    std::printf("  mu %.2f mu_r %.2f: phi_peak %.2f, phi_cs %.2f, psi %.2f deg (%.1f s)\n",
                p.friction, p.rolling_friction, p.mean_peak_friction_deg,
                p.mean_critical_friction_deg, p.mean_dilation_deg, p.seconds);
    EXPECT_EQ(p.friction, c.contact.friction);  // an empty friction grid: the contact's
    ASSERT_TRUE(std::isfinite(p.mean_peak_friction_deg)) << p.dir;
    ASSERT_TRUE(std::isfinite(p.mean_dilation_deg)) << p.dir;
    EXPECT_FALSE(p.reused);
    // a point is exactly the biaxial stage for its keys: its folder's tests are that stage's
    const auto b = finished_biaxial(strength_point_config(c, p.friction, p.rolling_friction),
                                    dir + "/" + p.dir);
    ASSERT_TRUE(b.has_value()) << p.dir;
    EXPECT_EQ(b->tests[0].peak_friction_deg, p.mean_peak_friction_deg);
    // ... and not the stage of another material
    EXPECT_FALSE(finished_biaxial(strength_point_config(c, p.friction, p.rolling_friction + 0.1),
                                  dir + "/" + p.dir)
                     .has_value());
  }
  EXPECT_EQ(s.points[1].dir, "strength/mu_0.73_mur_0.4");
  EXPECT_TRUE(s.found);
  for (const char* f : {"summary.json", "stage.done", "strength/strength.csv",
                        "strength/strength.svg", "strength/mu_0.73_mur_0/summary.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  EXPECT_FALSE(fs::exists(dir + "/sweep.csv"));  // no stiffness part
  // (the envelope of one test, and the critical state of 3 % strain, are missing: "nan")
  const std::string csv = read_file(dir + "/strength/strength.csv");
  EXPECT_EQ(csv.rfind("friction,rolling_friction,phi_peak_deg,", 0), 0u) << csv;
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 3) << csv;

  // the target set to the mu_r = 0.4 point's measured angles: that point is picked, within
  // tolerance, and both points are read back bit for bit
  ExperimentConfig c2 = c;
  c2.calibration.phi_deg = s.points[1].mean_peak_friction_deg;
  c2.calibration.target_dilation_deg = s.points[1].mean_dilation_deg;
  c2.calibration.strength_tolerance_deg = 0.0;
  const CalibrateResult b = run_calibrate(c2, context(dir), strength_only());
  ASSERT_TRUE(b.strength.found);
  EXPECT_EQ(b.strength.best, 1u);
  EXPECT_TRUE(b.strength.within_tolerance);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(b.strength.points[k].reused) << k;
    EXPECT_EQ(b.strength.points[k].mean_peak_friction_deg, s.points[k].mean_peak_friction_deg);
  }
  // the target is the mu_r = 0.4 point's peak angle: the interpolation lands on it exactly
  ASSERT_EQ(b.strength.interpolated_rolling_friction.size(), 1u);
  EXPECT_DOUBLE_EQ(b.strength.interpolated_rolling_friction[0], 0.4);
  // the manifest reads back what was run, and another part's fingerprint does not match it
  CalibrateOptions o2 = strength_only();
  const auto done = finished_calibrate(dir, calibrate_fingerprint(c2, o2));
  ASSERT_TRUE(done.has_value());
  EXPECT_EQ(done->strength.best, 1u);
  EXPECT_FALSE(finished_calibrate(dir, calibrate_fingerprint(c2)).has_value());

  // the study's report shows its own material's measured strength beside the sand's ...
  const StudyResult none;
  const std::string html = read_file(write_study_report(c2, none));
  EXPECT_NE(html.find("Material strength"), std::string::npos);
  EXPECT_NE(html.find("point μ = 0.73, μr = 0; each angle"), std::string::npos);
  EXPECT_EQ(html.find("has not been measured"), std::string::npos);
  // ... and says so when its material is not among the measured points, or when the
  // calibration in the folder was made for other settings (another specimen width)
  ExperimentConfig other = c2;
  other.contact.rolling_friction = 0.2;
  EXPECT_NE(read_file(write_study_report(other, none)).find("has not been measured"),
            std::string::npos);
  ExperimentConfig wider = c2;
  wider.biaxial.width_disks = 9;
  EXPECT_NE(read_file(write_study_report(wider, none)).find("has not been measured"),
            std::string::npos);
}

TEST(CalibrateStrength, PointsThatCannotReachEquilibriumAreMissingNotFatal) {
  TempDir t("calibrate_strength_fail");
  ExperimentConfig c = tiny(t.str());
  c.specimen.settle_max_steps = 50;  // no specimen settles in 50 steps: every point fails
  const std::string dir = t.str() + "/calibrate";
  const CalibrateResult r = run_calibrate(c, context(dir), strength_only());
  ASSERT_EQ(r.strength.points.size(), 2u);
  for (const StrengthPointResult& p : r.strength.points) {
    EXPECT_TRUE(std::isnan(p.mean_peak_friction_deg));
    ASSERT_EQ(p.missing.size(), 1u);
    EXPECT_NE(p.missing[0].find("did not finish"), std::string::npos) << p.missing[0];
    EXPECT_NE(p.missing[0].find("no equilibrium"), std::string::npos) << p.missing[0];
  }
  EXPECT_FALSE(r.strength.found);
  EXPECT_NE(r.strength.why.find("no point has its peak and dilation angles measured"),
            std::string::npos);
  // the stage still ends with its summary (picked: null) and manifest
  EXPECT_TRUE(fs::exists(dir + "/stage.done"));
  EXPECT_NE(read_file(dir + "/summary.json").find("\"picked\": null"), std::string::npos);
}

TEST(CalibrateStrength, NothingToCalibrateIsRefusedBeforeWork) {
  TempDir t("calibrate_strength_none");
  ExperimentConfig c = tiny(t.str());
  c.calibration.strength_rolling_friction_grid.clear();
  try {
    run_calibrate(c, context(t.str() + "/calibrate"), strength_only());
    FAIL() << "an empty grid was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.strength_rolling_friction_grid"),
              std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(t.str() + "/calibrate"));
}

TEST(CalibrateStrength, KeysAreCheckedAndChangeNoConsolidation) {
  EXPECT_THROW(parse_experiment("[calibration]\nstrength_rolling_friction_grid = [-0.1]\n", "e.toml"),
               InputError);
  EXPECT_THROW(parse_experiment("[calibration]\nstrength_rolling_friction_grid = [0.1, 0.1]\n", "e.toml"),
               InputError);
  EXPECT_THROW(parse_experiment("[calibration]\nstrength_confining_kPa = []\n", "e.toml"), InputError);
  try {
    parse_experiment("[calibration]\nstrength_tolerance_deg = -1\n", "e.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calibration.strength_tolerance_deg"), std::string::npos)
        << e.what();
  }
  const ExperimentConfig base;
  ExperimentConfig grid = base;
  grid.calibration.strength_rolling_friction_grid = {0.0, 0.3};
  grid.calibration.target_dilation_deg = 10;
  // the consolidation (and its reuse) does not see the strength keys; the calibration does
  EXPECT_EQ(stage_fingerprint(base, Stage::Consolidate), stage_fingerprint(grid, Stage::Consolidate));
  EXPECT_NE(stage_fingerprint(base, Stage::Calibrate), stage_fingerprint(grid, Stage::Calibrate));
  // with a strength grid the biaxial settings matter to the calibration and the study; without,
  // to neither
  ExperimentConfig wide = grid;
  wide.biaxial.width_disks = 30;
  EXPECT_NE(stage_fingerprint(grid, Stage::Calibrate), stage_fingerprint(wide, Stage::Calibrate));
  EXPECT_NE(fingerprint(grid), fingerprint(wide));
  // (biaxial.confining_kPa is replaced by calibration.strength_confining_kPa)
  ExperimentConfig confined = grid;
  confined.biaxial.confining_kPa = {10};
  EXPECT_EQ(stage_fingerprint(grid, Stage::Calibrate), stage_fingerprint(confined, Stage::Calibrate));
  EXPECT_EQ(fingerprint(grid), fingerprint(confined));
  ExperimentConfig base_wide = base;
  base_wide.biaxial.width_disks = 30;
  EXPECT_EQ(stage_fingerprint(base, Stage::Calibrate), stage_fingerprint(base_wide, Stage::Calibrate));
  // the resolved configuration round-trips the new keys
  const ExperimentConfig back = parse_experiment(dump_experiment(grid), "dump.toml");
  EXPECT_EQ(back.calibration.strength_rolling_friction_grid, grid.calibration.strength_rolling_friction_grid);
  EXPECT_EQ(back.calibration.target_dilation_deg, 10.0);
}
