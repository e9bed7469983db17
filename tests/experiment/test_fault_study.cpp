// `scarp run` as a library call on a tiny study: generate, consolidate, fault, analyse and the
// report; a rerun reuses every finished stage.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "config/experiment_toml.h"
#include "experiment/study.h"
#include "fault_bed.h"
#include "io/atomic_file.h"

using namespace scarp;
using namespace scarp::fault_test;

namespace {

// The tiny study: 3 layers of 120 disks, 1 -> 4 g, a 2 mm throw at 4 g, with figures.
ExperimentConfig tiny_study(const std::string& dir) {
  ExperimentConfig c = tiny_config(dir);
  c.specimen.layers = 3;
  c.specimen.disks_per_layer = 120;
  c.consolidation.g_levels = {1, 4};
  c.fault.g_levels = {4};
  c.fault.throw_m = 0.002;
  c.fault.snapshot_throws_m = {};
  c.output.figures = true;
  return c;
}

StageContext study_context(const std::string& dir) {
  StageContext base;
  base.dir = dir;
  base.checkpoint_every_s = 1e9;
  return base;
}

}  // namespace

TEST(FaultStudy, RunsEveryStageThenReusesThem) {
  TempDir t("fault_study");
  const ExperimentConfig c = tiny_study(t.str());
  const StageContext base = study_context(t.str());
  const StudyResult r = run_study(c, base);
  EXPECT_FALSE(r.generate_reused);
  EXPECT_TRUE(r.consolidate_ran);
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_FALSE(r.faults[0].skipped);
  // the fault stage started from the consolidated bed at 4 g: nothing to settle
  EXPECT_EQ(r.faults[0].steps_settle, 0);
  EXPECT_NE(r.faults[0].bed.find("consolidate/specimen_4g.scarp"), std::string::npos);
  ASSERT_EQ(r.analysis.runs.size(), 1u);
  EXPECT_TRUE(fs::exists(t.str() + "/report.html"));
  EXPECT_TRUE(fs::exists(t.str() + "/fault-4g/analysis/summary.json"));
  EXPECT_TRUE(fs::exists(t.str() + "/analyze/summary.json"));
  const std::string html = read_file(t.str() + "/report.html");
  for (const char* s : {"Specimen", "Faulting", "Against the paper", "Configuration", "4 g"})
    EXPECT_NE(html.find(s), std::string::npos) << s;

  const StudyResult again = run_study(c, base);
  EXPECT_TRUE(again.generate_reused);
  EXPECT_TRUE(again.consolidate_reused);
  ASSERT_EQ(again.faults.size(), 1u);
  EXPECT_TRUE(again.faults[0].skipped);
  EXPECT_EQ(again.faults[0].state_hash, r.faults[0].state_hash);
  // the reused stages' results are the ones their runs recorded, bit for bit, not measured again
  EXPECT_EQ(again.generate.disks, r.generate.disks);
  EXPECT_EQ(again.generate.solid_fraction, r.generate.solid_fraction);
  EXPECT_EQ(again.generate.coordination, r.generate.coordination);
  EXPECT_EQ(again.generate.steps, r.generate.steps);
  EXPECT_EQ(again.generate.specimen_path, r.generate.specimen_path);
  EXPECT_EQ(again.generate.seconds, r.generate.seconds);
  EXPECT_EQ(again.generate.steps_to_landing, r.generate.steps_to_landing);
  EXPECT_EQ(again.consolidate.final_state_hash, r.consolidate.final_state_hash);
  ASSERT_EQ(again.consolidate.levels.size(), r.consolidate.levels.size());
  EXPECT_EQ(again.consolidate.levels.back().surface_m, r.consolidate.levels.back().surface_m);
  EXPECT_EQ(again.consolidate.profiles.size(), r.consolidate.profiles.size());
  EXPECT_EQ(again.faults[0].captures.size(), r.faults[0].captures.size());
  EXPECT_EQ(again.faults[0].captures.back().dy_m, r.faults[0].captures.back().dy_m);
  EXPECT_EQ(again.faults[0].speed.speed_m_s, r.faults[0].speed.speed_m_s);

  // another experiment's stages are not reused: a changed fault key reruns only the fault
  // stage; a changed contact key reruns all of them
  ExperimentConfig other = c;
  other.fault.throw_m *= 0.5;
  const StudyResult third = run_study(other, base);
  EXPECT_TRUE(third.generate_reused);
  EXPECT_TRUE(third.consolidate_reused);
  EXPECT_FALSE(third.faults[0].skipped);
  EXPECT_NEAR(third.faults[0].final_throw_m, other.fault.throw_m, 0.1 * other.fault.throw_m);
  EXPECT_FALSE(fault_finished(t.str() + "/fault-4g", stage_fingerprint(c, Stage::Fault)));
  EXPECT_TRUE(fault_finished(t.str() + "/fault-4g", stage_fingerprint(other, Stage::Fault)));
  EXPECT_TRUE(fault_finished(t.str() + "/fault-4g", ""));  // by any experiment

  // a manifest this scarp cannot read (an older record version) is not reused: the stage runs
  // again, and the reason is given in one line
  {
    const std::string done = t.str() + "/fault-4g/stage.done";
    std::string text = read_file(done);
    text.replace(text.find("fault-result 2"), 14, "fault-result 1");
    write_file_atomic(done, text);
  }
  std::string why;
  EXPECT_FALSE(fault_finished(t.str() + "/fault-4g", "", &why));
  EXPECT_NE(why.find("expected 'fault-result 2', found 'fault-result 1'"), std::string::npos) << why;
  EXPECT_NE(why.find("an older scarp's"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  const StudyResult fourth = run_study(other, base);
  EXPECT_TRUE(fourth.generate_reused);
  EXPECT_FALSE(fourth.faults[0].skipped);
  EXPECT_EQ(fourth.faults[0].state_hash, third.faults[0].state_hash);  // the same run again
}

// A normal fault through the same tiny study: the block sinks, the hanging wall's surface
// subsides, and the report reads it as a subsidence and does not hold it against the paper's
// reverse-fault statements.
TEST(FaultStudy, NormalFaultRunsAndReportsASubsidence) {
  TempDir t("fault_study_normal");
  ExperimentConfig c = tiny_study(t.str());
  c.fault.sense = "normal";
  c.fault.throw_m = 0.004;
  // slow enough for the hanging wall's sand to follow the block down (at the reverse case's
  // 0.05 m/s the surface of this 24 mm bed lags the block by about a disk)
  c.fault.speed_m_s = 0.02;
  const StageContext base = study_context(t.str());
  const StudyResult r = run_study(c, base);
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_NEAR(r.faults[0].block_dy_m, -0.004, 1e-6);
  EXPECT_LT(r.faults[0].block_dx_m, 0.0);
  ASSERT_EQ(r.analysis.runs.size(), 1u);
  const RunAnalysis& a = r.analysis.runs[0];
  EXPECT_TRUE(a.windows.geometry.normal);
  // the hanging wall's surface went down by about the throw
  EXPECT_LT(a.final_windows.plateau.level_m, -0.5 * 0.004) << a.final_windows.plateau.level_m;
  std::printf("  plateau level %.2f mm for a 4 mm throw\n", a.final_windows.plateau.level_m * 1e3);
  EXPECT_TRUE(a.final_windows.plateau.reached) << a.final_windows.plateau.reason;
  EXPECT_TRUE(a.final_windows.far_field.reached) << a.final_windows.far_field.reason;
  EXPECT_LT(a.final_metrics.plateau_uplift_m, 0.0);
  EXPECT_GT(a.final_metrics.max_slope, 0.0);  // the surface rises toward the footwall
  const std::string html = read_file(t.str() + "/report.html");
  for (const char* s : {"normal fault", "down the fault plane", "subsidence",
                        "studied reverse faulting only"})
    EXPECT_NE(html.find(s), std::string::npos) << s;
}
