// The generate stage: where its steps go (and, profiled, its rebuilds and time up to landing),
// and a checkpoint of an older scarp refused by name.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>
#include <string>

#include "consolidate_bed.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "engine/world.h"
#include "experiment/generate.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/checkpoint.h"

using namespace scarp;
using namespace scarp::consol_test;

namespace {

StageContext context_in(const std::string& dir) {
  StageContext ctx;
  ctx.dir = dir;
  ctx.checkpoint_every_s = 1e9;
  return ctx;
}

}  // namespace

TEST(Generate, ReportsWhereItsStepsGo) {
  TempDir t("generate_steps");
  const ExperimentConfig c = small_config(t.str());
  const GenerateResult r = run_generate(c, context_in(t.str() + "/generate"));
  // the deposit falls, lands, settles; the trimmed bed settles again
  EXPECT_GT(r.steps_to_landing, 0);
  EXPECT_GE(r.steps_deposit, r.steps_to_landing);
  EXPECT_GT(r.steps_trimmed, 0);
  EXPECT_EQ(r.steps, r.steps_deposit + r.steps_trimmed);  // one uninterrupted run
  const World w = load_specimen(r.specimen_path);
  EXPECT_EQ(w.step_count(), r.steps);
}

// With --profile, the table says how much of the deposit's steps, list rebuilds and time came
// before it landed; the bed is the same bit for bit.
TEST(Generate, TheProfileSplitsTheDepositAtItsLanding) {
  TempDir t("generate_profile");
  const ExperimentConfig c = small_config(t.str());
  Profile prof;
  StageContext ctx = context_in(t.str() + "/generate");
  ctx.profile = &prof;
  ctx.print_profile = false;
  const GenerateResult r = run_generate(c, ctx);
  EXPECT_EQ(prof.count_of("steps to landing"), r.steps_to_landing);
  const long rebuilds = prof.count_of("list rebuilds to landing");
  EXPECT_GT(rebuilds, 0);
  EXPECT_LT(rebuilds, prof.count_of("neighbour lists"));  // the settling rebuilds too
  EXPECT_GE(prof.count_of("ms to landing"), 0);
  EXPECT_NE(read_file(t.str() + "/generate/profile.txt").find("list rebuilds to landing"), std::string::npos);
  const GenerateResult plain = run_generate(c, context_in(t.str() + "/plain"));
  EXPECT_EQ(read_file(r.specimen_path), read_file(plain.specimen_path));
}

TEST(Generate, RefusesTheCheckpointOfAnOlderScarpByName) {
  TempDir t("generate_old_ckpt");
  const ExperimentConfig c = small_config(t.str());
  const std::string dir = t.str() + "/generate";
  std::filesystem::create_directories(dir);
  // the payload an earlier scarp wrote: its phase line alone, then the world
  World w;
  w.add_ball(0.0, 0.01, 1e-3, BallMaterial{});
  std::ostringstream o;
  o << "phase = 1\n";
  w.save_state(o);
  save_checkpoint(dir, "generate", "generate", o.str());
  try {
    run_generate(c, context_in(dir));
    FAIL() << "an older checkpoint was resumed";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("generate.ckpt"), std::string::npos) << m;
    EXPECT_NE(m.find("older scarp"), std::string::npos) << m;
  }
}
