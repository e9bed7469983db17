// The consolidation stage on a small generated bed (~300 disks): settlement grows with the
// g-level, the stress profile follows gamma N D, outputs are written, a killed run resumes to
// the bit-identical end state, and the narrow-column option cuts and walls the bed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "consolidate_bed.h"
#include "engine/world.h"
#include "engine/stiffness.h"
#include "experiment/bed_measure.h"
#include "experiment/consolidate.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/csv.h"

using namespace scarp;
using namespace scarp::consol_test;

namespace {

struct Killed {};

StageContext context(const std::string& dir, double every_s = 1e9) {
  StageContext ctx;
  ctx.dir = dir;
  ctx.checkpoint_every_s = every_s;
  return ctx;
}

ConsolidateOptions options(const std::string& bed) {
  ConsolidateOptions o;
  o.specimen_path = bed;
  return o;
}

}  // namespace

TEST(ConsolidateLabel, GLevelsInFileNames) {
  EXPECT_EQ(g_label(1), "1");
  EXPECT_EQ(g_label(80), "80");
  EXPECT_EQ(g_label(12.5), "12.5");
}

TEST(Consolidate, SettlementGrowsStressFollowsOverburden) {
  const std::string bed = small_bed();
  TempDir t("consolidate_growth");
  ExperimentConfig c = small_config(t.str());
  c.output.figures = true;  // the figures are part of the stage's contract
  c.consolidation.profile_columns = 3;  // one 6 mm circle in this 300-disk bed scatters by 35 % at 1 g
  const ConsolidateResult r = run_consolidate(c, context(t.str() + "/consolidate"), options(bed));
  ASSERT_EQ(r.levels.size(), 3u);
  EXPECT_GT(r.disks, 200);
  EXPECT_NEAR(r.gamma_kN_m3, 13.8, 1.5);  // the generated small bed is loose (phi ~ 0.76)
  EXPECT_NEAR(r.height_m, 0.040, 0.003);
  EXPECT_EQ(r.levels[0].settlement_m, 0.0);
  EXPECT_GT(r.levels[1].settlement_m, 0.0);
  EXPECT_GT(r.levels[2].settlement_m, r.levels[1].settlement_m);
  // the top marker layer settles too, by about as much
  EXPECT_GT(r.levels[1].settlement_marker_m, 0.0);
  EXPECT_GT(r.levels[2].settlement_marker_m, r.levels[1].settlement_marker_m);
  EXPECT_NEAR(r.levels[2].settlement_marker_m, r.levels[2].settlement_m,
              0.5 * r.levels[2].settlement_m);
  // the measured (Eq. 2) curve grows too, and the moduli are defined after the first level
  EXPECT_GT(r.levels[2].measured_m, r.levels[1].measured_m);
  EXPECT_TRUE(std::isnan(r.levels[0].M_kPa));
  for (std::size_t k = 1; k < 3; ++k) {
    EXPECT_GT(r.levels[k].M_kPa, 0.0);
    EXPECT_GT(r.levels[k].M_eq2_kPa, 0.0);
    EXPECT_LT(r.levels[k].ratio, c.specimen.settle_ratio);
  }
  // stress from the contacts vs gamma N D below 20 mm depth
  for (std::size_t k = 0; k < 3; ++k) {
    const LevelResult& L = r.levels[k];
    EXPECT_LT(L.stress_error_rel, 0.25) << "at " << L.g_level << " g";
    EXPECT_GT(L.K0, 0.2);
    EXPECT_LT(L.K0, 1.5);
    ASSERT_EQ(r.profiles[k].size(), 7u);
    for (const auto& s : r.profiles[k])
      if (s.depth_m > 0.02) {
        EXPECT_NEAR(s.sigma_v_kPa / s.geostatic_kPa, 1.0, 0.35)
            << "depth " << s.depth_m << " at " << L.g_level << " g";
      }
  }
  const std::string d = t.str() + "/consolidate/";
  for (const char* f :
       {"consolidation.csv", "summary.json", "stress_profile_1g.csv", "stress_profile_20g.csv",
        "stress_profile_40g.csv", "settlement.png", "settlement.svg", "modulus.png",
        "modulus.svg", "stress_profile.png", "stress_profile.svg", "specimen_1g.scarp",
        "specimen_20g.scarp", "specimen_40g.scarp"})
    EXPECT_TRUE(fs::exists(d + f)) << f;
  EXPECT_FALSE(fs::exists(d + "consolidate.ckpt"));  // removed when the stage finished
  SpecimenInfo info;
  const World w40 = load_specimen(d + "specimen_40g.scarp", &info);
  EXPECT_EQ(info.g_level, 40.0);
  EXPECT_EQ(info.stage, "consolidate-40g");
  EXPECT_EQ(w40.settings().g_level, 40.0);
  EXPECT_EQ(w40.state_hash(), r.final_state_hash);
  const CsvTable t40 = read_csv(d + "stress_profile_40g.csv",
                                {"depth_mm", "sigma_v_kPa", "sigma_h_kPa", "gamma_N_D_kPa", "K0"});
  EXPECT_EQ(t40.rows.size(), 7u);
  const std::string csv = read_file(d + "consolidation.csv");
  EXPECT_EQ(csv.rfind("g_level,settlement_mm,measured_eq2_mm,surface_mm,M_kPa,sigma_mid_kPa,K0,"
                      "steps,seconds",
                      0),
            0u);
  const std::string js = read_file(d + "summary.json");
  for (const char* k : {"\"settlement_mm\"", "\"K0\"", "\"stress_profile_rms_error_rel\"",
                        "\"measured_eq2_settlement_mm\"", "\"M_kPa\"", "\"specimens\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;
}

TEST(Consolidate, KilledRunResumesBitIdentical) {
  const std::string bed = small_bed();
  TempDir t("consolidate_resume");
  const ExperimentConfig c = small_config(t.str());
  // Run a: uninterrupted, counting the checkpoints it would write at every ratio check.
  StageContext actx = context(t.str() + "/a", 0.0);
  int total = 0;
  actx.after_checkpoint = [&](long) { ++total; };
  const ConsolidateResult a = run_consolidate(c, actx, options(bed));
  ASSERT_GE(total, 4);

  // Run b is killed twice (a third of the way in, then a third further: in the middle of a
  // level or at a level's end), each time rerun from its checkpoint.
  const std::string bdir = t.str() + "/b";
  int kills = 0;
  const int third = total / 3;
  for (int kill_after : {third, third}) {
    StageContext ctx = context(bdir, 0.0);
    int n = 0;
    ctx.after_checkpoint = [&](long) {
      if (++n == kill_after) throw Killed{};
    };
    try {
      run_consolidate(c, ctx, options(bed));
    } catch (const Killed&) {
      ++kills;
    }
    ASSERT_TRUE(fs::exists(bdir + "/consolidate.ckpt"));
  }
  ASSERT_EQ(kills, 2);
  const ConsolidateResult b = run_consolidate(c, context(bdir, 0.0), options(bed));
  EXPECT_EQ(b.final_state_hash, a.final_state_hash);
  ASSERT_EQ(b.levels.size(), a.levels.size());
  for (std::size_t k = 0; k < a.levels.size(); ++k) {
    EXPECT_EQ(b.levels[k].settlement_m, a.levels[k].settlement_m);
    EXPECT_EQ(b.levels[k].steps, a.levels[k].steps);
    EXPECT_EQ(b.levels[k].K0, a.levels[k].K0);
  }
  EXPECT_EQ(read_file(bdir + "/specimen_40g.scarp"), read_file(t.str() + "/a/specimen_40g.scarp"));
  EXPECT_EQ(read_file(bdir + "/specimen_20g.scarp"), read_file(t.str() + "/a/specimen_20g.scarp"));
}

TEST(Consolidate, ColumnIsCutAndWalled) {
  const std::string bed = small_bed();
  World w = load_specimen(bed);
  const std::size_t n0 = w.size(), walls0 = w.walls().size();
  const double across = force_across_line(w, -0.015);
  const ColumnCut cut = cut_column(w, 0.0, 0.03, 0.1, 6e12, 6e12, 0.0);
  EXPECT_GT(cut.removed, 0);
  EXPECT_EQ(w.size() + static_cast<std::size_t>(cut.removed), n0);
  ASSERT_EQ(w.walls().size(), walls0 + 2);
  EXPECT_EQ(cut.left_wall, walls0);
  EXPECT_EQ(w.walls()[walls0].label, 6);
  EXPECT_EQ(w.walls()[walls0 + 1].label, 7);
  EXPECT_EQ(w.walls()[walls0].group, kColumnLeftGroup);
  EXPECT_EQ(cut.target_left_N, across);
  // at 1 g the bed pushes sideways with about K0 gamma H^2 / 2 (a few N per metre)
  EXPECT_GT(cut.target_left_N, 1.0);
  EXPECT_LT(cut.target_left_N, 50.0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    EXPECT_GE(w.x()[i] - w.radius()[i], -0.015);
    EXPECT_LE(w.x()[i] + w.radius()[i], 0.015);
  }
  // the servo brings both walls to the mean target force, then stops them
  ServoOptions so;
  const long steps = servo_column_walls(w, cut, so, "test");
  EXPECT_GT(steps, 0);
  const double target = 0.5 * (cut.target_left_N + cut.target_right_N);
  for (int g : {kColumnLeftGroup, kColumnRightGroup}) {
    double fx = 0, fy = 0, ux = 0, uy = 0;
    w.group_reaction(g, fx, fy);
    EXPECT_NEAR(std::fabs(fx), target, so.tolerance * target + 1e-9);
    w.group_displacement(g, ux, uy);
    EXPECT_EQ(uy, 0.0);  // moved horizontally only
  }
  double dl = 0, dr = 0, dy = 0;
  w.group_displacement(kColumnLeftGroup, dl, dy);
  w.group_displacement(kColumnRightGroup, dr, dy);
  EXPECT_GT(dl, 0.0);  // both moved inward, into the gaps the cut left
  EXPECT_LT(dr, 0.0);
  const std::uint64_t h = w.state_hash();
  w.step(50);  // stopped: the walls stay where they are
  double dl2 = 0;
  w.group_displacement(kColumnLeftGroup, dl2, dy);
  EXPECT_EQ(dl2, dl);
  EXPECT_NE(w.state_hash(), h);

  TempDir t("consolidate_column");
  ExperimentConfig c = small_config(t.str());
  c.consolidation.g_levels = {1, 40};
  c.consolidation.measure_radius_m = 0.005;
  ConsolidateOptions o = options(bed);
  o.column_width_m = 0.03;
  const ConsolidateResult r = run_consolidate(c, context(t.str() + "/col"), o);
  EXPECT_EQ(r.disks, static_cast<long>(w.size()));
  EXPECT_EQ(r.column_width_m, 0.03);
  EXPECT_EQ(r.column_removed, cut.removed);
  EXPECT_GT(r.column_servo_steps, 0);
  EXPECT_GT(r.levels[1].settlement_m, 0.0);
  // (a column ten disks wide carries its weight in a few chains: the central circle's stress
  // is not checked against gamma N D here)
  EXPECT_TRUE(std::isfinite(r.levels[1].stress_error_rel));
}

TEST(Consolidate, MissingSpecimenIsAnInputError) {
  TempDir t("consolidate_missing");
  const ExperimentConfig c = small_config(t.str());
  ConsolidateOptions o;
  o.specimen_path = t.str() + "/nope.scarp";
  try {
    run_consolidate(c, context(t.str() + "/x"), o);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.scarp"), std::string::npos);
  }
}

// The rest criterion (consolidation.rest_window_s, rest_tol_m) makes each level wait for the
// surface to stop after the ratio is met: more steps, a last window below the tolerance, and a
// 40 g bed that hardly moves when settled on for ten more windows.  (On this shallow bed the
// ratio alone happens to end near rest too; on the full 200 mm bed it ends each 10 g level after
// 200-1000 steps, with the surface still moving.)
TEST(Consolidate, RestCriterionWaitsForTheSurfaceToStop) {
  const std::string bed = small_bed();
  TempDir t("consolidate_rest");
  ExperimentConfig c = small_config(t.str());
  const BedWindow win = central_window(c.specimen.box_left_m, c.specimen.box_right_m,
                                       c.consolidation.central_fraction);
  const DepthStiffness law = depth_stiffness_from(c.contact);
  auto further = [&](const std::string& specimen, long steps) {
    World w = load_specimen(specimen);
    const double s0 = mean_surface_m(w, win);
    for (long k = 0; k < steps; k += 200) {
      w.step(200);
      apply_depth_stiffness(w, law);
    }
    return std::fabs(mean_surface_m(w, win) - s0);
  };

  const ConsolidateResult rest = run_consolidate(c, context(t.str() + "/rest"), options(bed));
  c.consolidation.rest_window_s = 0.0;  // the ratio alone
  const ConsolidateResult ratio = run_consolidate(c, context(t.str() + "/ratio"), options(bed));
  ASSERT_EQ(rest.levels.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_LT(rest.levels[k].rest_change_m, c.consolidation.rest_tol_m) << k;
    EXPECT_TRUE(std::isnan(ratio.levels[k].rest_change_m)) << k;
    EXPECT_GT(rest.levels[k].steps, ratio.levels[k].steps) << k;
  }
  World probe = load_specimen(t.str() + "/rest/specimen_40g.scarp");
  const long window = 200 * std::lround(std::ceil(c.consolidation.rest_window_s / (probe.dt() * 200)));
  const double moved_rest = further(t.str() + "/rest/specimen_40g.scarp", 10 * window);
  const double moved_ratio = further(t.str() + "/ratio/specimen_40g.scarp", 10 * window);
  std::printf("40 g: steps %ld (rest) vs %ld (ratio); settlement %.4f vs %.4f mm; moved after: "
              "%.3f vs %.3f um\n",
              rest.levels[2].steps, ratio.levels[2].steps, rest.levels[2].settlement_m * 1e3,
              ratio.levels[2].settlement_m * 1e3, moved_rest * 1e6, moved_ratio * 1e6);
  EXPECT_LT(moved_rest, 5 * c.consolidation.rest_tol_m);
}

TEST(Consolidate, ProfileColumnsWiderThanTheBedAreAnInputError) {
  const std::string bed = small_bed();
  TempDir t("consolidate_columns");
  ExperimentConfig c = small_config(t.str());
  c.consolidation.profile_columns = 5;  // 5 x 12 mm > 0.6 x 60 mm
  try {
    run_consolidate(c, context(t.str() + "/x"), options(bed));
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("consolidation.profile_columns = 5 circles", 0), 0u) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  c.consolidation.profile_columns = 3;  // one 6 mm circle in this 300-disk bed scatters by 35 % at 1 g  // 36 mm: fits exactly
  const ConsolidateResult r = run_consolidate(c, context(t.str() + "/y"), options(bed));
  EXPECT_GT(r.profiles.back().front().contacts, 0u);
}
