// The calibration stage: the analytic chain (Eqs. 5-9), the sweep pairs, and on a small bed a
// tiny grid whose 'measured' curve is one of the pairs' own results, so the answer is known;
// finished pairs are read back, an interrupted pair resumes.
#include <gtest/gtest.h>

#include "config/experiment_toml.h"

#include <cmath>

#include "consolidate_bed.h"
#include "experiment/calibrate.h"
#include "experiment/consolidate.h"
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

}  // namespace

TEST(CalibrateAnalytic, PaperChain) {
  ExperimentConfig c;
  const AnalyticCalibration a = analytic_calibration(c, 1.3e-3, 3.5, 7e-6, 15.35);
  EXPECT_NEAR(a.K0_eq8, 0.294, 5e-4);
  EXPECT_NEAR(a.nu_eq9, 0.227, 5e-4);
  EXPECT_NEAR(a.kn_over_ks_eq7, 3.08, 0.01);
  EXPECT_EQ(a.kn_over_ks_used, 3.0);
  EXPECT_NEAR(a.nu_used, 2.0 / 9.0, 1e-12);
  EXPECT_NEAR(a.K0_used, (2.0 / 9.0) / (7.0 / 9.0), 1e-12);
  EXPECT_EQ(a.contact_kn_N_m, 0.25e7);
  EXPECT_GT(a.E_kPa, 0.0);
  EXPECT_GT(a.M_eq1_kPa, a.E_kPa);  // constrained > Young's for nu > 0
  EXPECT_NEAR(a.sigma_ref_kPa, 0.1535, 1e-9);
  EXPECT_FALSE(a.lines.empty());
}

TEST(CalibratePairs, SweepsShareThePaperPair) {
  const std::vector<CalibrationPair> p = calibration_pairs(CalibrationConfig{});
  ASSERT_EQ(p.size(), 7u);  // 4 Kn0 + 4 m, (0.5e7, 0.4) in both
  int both = 0;
  for (const CalibrationPair& q : p) both += q.kn0_sweep && q.m_sweep;
  EXPECT_EQ(both, 1);
  EXPECT_EQ(p[1].kn0_N_m, 0.5e7);
  EXPECT_EQ(p[1].m, 0.4);
  EXPECT_TRUE(p[1].m_sweep);
  EXPECT_EQ(p[1].dir, "pairs/kn0_5MN_m_0.4");
}

TEST(Calibrate, PicksThePairThatMadeTheMeasuredCurve) {
  const std::string bed = small_bed();
  TempDir t("calibrate_pick");
  ExperimentConfig c = small_config(t.str());
  c.consolidation.g_levels = {1, 20, 40};
  c.calibration.kn0_grid_N_m = {0.25e7, 1.0e7};
  c.calibration.m_for_kn0_sweep = 0.4;
  c.calibration.m_grid = {0.0};
  c.calibration.kn0_for_m_sweep = 1.0e7;
  CalibrateOptions o;
  o.specimen_path = bed;
  const std::string dir = t.str() + "/calibrate";

  // 1. against Eq. 2, killed in the middle of the second pair, then rerun
  {
    StageContext ctx = context(dir, 0.0);
    int n = 0, pair_checkpoints = 0;
    ctx.after_checkpoint = [&](long) {
      ++n;
      if (fs::exists(dir + "/pairs/kn0_2.5MN_m_0.4/pair_result.csv") && ++pair_checkpoints == 2)
        throw Killed{};
    };
    EXPECT_THROW(run_calibrate(c, ctx, o), Killed);
    EXPECT_TRUE(fs::exists(dir + "/pairs/kn0_10MN_m_0.4/consolidate.ckpt"));
  }
  const CalibrateResult r1 = run_calibrate(c, context(dir), o);
  ASSERT_EQ(r1.pairs.size(), 3u);
  EXPECT_TRUE(r1.pairs[0].reused);   // finished before the kill
  EXPECT_FALSE(r1.pairs[1].reused);  // resumed from its checkpoint
  EXPECT_FALSE(r1.pairs[2].reused);
  EXPECT_EQ(r1.measured_source, "eq2");
  // a softer contact settles more
  EXPECT_GT(r1.pairs[0].settlement_m.back(), r1.pairs[1].settlement_m.back());
  for (const CalibrationPair& p : r1.pairs) EXPECT_TRUE(std::isfinite(p.error.rms_m));
  // the resumed pair ends where an uninterrupted consolidation with its law ends
  {
    ConsolidateOptions co;
    co.specimen_path = bed;
    DepthStiffness law = depth_stiffness_from(c.contact);
    law.kn0 = 1.0e7;
    law.exponent = 0.4;
    co.stiffness = law;
    co.save_specimens = false;
    co.figures = false;
    co.particles = false;
    const ConsolidateResult cr = run_consolidate(c, context(t.str() + "/direct"), co);
    for (std::size_t k = 0; k < 3; ++k)
      EXPECT_EQ(cr.levels[k].settlement_m, r1.pairs[1].settlement_m[k]);
  }
  for (const char* f : {"analytic.txt", "measured.csv", "sweep.csv", "summary.json"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;

  // 2. a 'measured' CSV made from each pair's own curve: that pair wins with zero error, and
  //    no pair is run again
  for (std::size_t want : {std::size_t{0}, std::size_t{2}}) {
    const std::string csv = t.str() + "/measured_" + std::to_string(want) + ".csv";
    std::vector<double> mm;
    for (double s : r1.pairs[want].settlement_m) mm.push_back(s * 1e3);
    write_csv(csv, {"g_level", "settlement_mm"}, {r1.pairs[want].g_levels, mm});
    c.calibration.measured_csv = csv;
    const CalibrateResult r2 = run_calibrate(c, context(dir), o);
    EXPECT_EQ(r2.best, want);
    EXPECT_LT(r2.pairs[want].error.rms_m, 1e-12);
    for (const CalibrationPair& p : r2.pairs) EXPECT_TRUE(p.reused);
    EXPECT_EQ(r2.measured_source, csv);
    EXPECT_TRUE(r2.fit.ok);  // B and m of Eq. 2 fitted to the 'measured' data
    EXPECT_GT(r2.fit.B_kPa, 0.0);
  }
  const std::string js = read_file(dir + "/summary.json");
  for (const char* k : {"\"analytic\"", "\"K0_eq8\"", "\"pairs\"", "\"best\"", "\"fit_B_kPa\"",
                        "\"rms_error_mm\"", "\"column_width_mm\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;
  const CsvTable sw = read_csv(dir + "/sweep.csv", {"kn0_N_m", "m", "rms_error_mm",
                                                    "settlement_40g_mm"});
  EXPECT_EQ(sw.rows.size(), 3u);

  // 3. a pair is reused only for the bed and consolidation it was made with: another disk-disk
  //    friction runs every pair again (before the done-manifests a pair_result.csv of the same
  //    g-levels was reused whatever made it)
  c.contact.friction *= 0.5;
  const CalibrateResult r3 = run_calibrate(c, context(dir), o);
  for (const CalibrationPair& p : r3.pairs) EXPECT_FALSE(p.reused);
  EXPECT_TRUE(finished_calibrate(dir, calibrate_fingerprint(c, o)));
  c.contact.friction *= 2.0;
  EXPECT_FALSE(finished_calibrate(dir, calibrate_fingerprint(c, o)));
}
