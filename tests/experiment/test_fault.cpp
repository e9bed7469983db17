// The fault stage on a tiny bed: the block moves the commanded distance along the fault, the
// captures happen at their throws, the footwall far field barely moves while the hanging wall
// rises about the throw, a normal-sense run moves the block down, and a run killed after any
// checkpoint resumes bit-identically.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <stdexcept>

#include "analysis/bulk.h"
#include "config/experiment_toml.h"
#include "engine/world.h"
#include "experiment/container.h"
#include "experiment/fault.h"
#include "experiment/specimen.h"
#include "fault_bed.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/json_reader.h"
#include "engine/stiffness.h"
#include "experiment/bed.h"

using namespace scarp;
using namespace scarp::fault_test;

namespace {

StageContext context_for(const std::string& dir) {
  StageContext ctx;
  ctx.dir = dir;
  ctx.threads = 1;
  ctx.checkpoint_every_s = 1e9;
  return ctx;
}

FaultResult fault_tiny(const ExperimentConfig& c, double g, const std::string& dir,
                       StageContext* ctx_in = nullptr) {
  FaultOptions o;
  o.g_level = g;
  o.specimen = tiny_bed();
  StageContext ctx = ctx_in ? *ctx_in : context_for(dir);
  ctx.dir = dir;
  return run_fault(c, o, ctx);
}

// Mean displacement of the disks with initial x in [x0, x1] between two worlds (by id).
void mean_displacement(const World& a, const World& b, double x0, double x1, double& ux,
                       double& uy) {
  std::map<long, std::size_t> ib;
  for (std::size_t i = 0; i < b.size(); ++i) ib[b.id()[i]] = i;
  double sx = 0, sy = 0;
  long n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a.x()[i] < x0 || a.x()[i] > x1) continue;
    const std::size_t j = ib.at(a.id()[i]);
    sx += b.x()[j] - a.x()[i];
    sy += b.y()[j] - a.y()[i];
    ++n;
  }
  ASSERT_GT(n, 5);
  ux = sx / static_cast<double>(n);
  uy = sy / static_cast<double>(n);
}

}  // namespace

TEST(FaultPlan, CapturesEveryProfileThrowAndTheSnapshots) {
  FaultConfig f;
  const std::vector<CapturePlan> p = capture_plan(f);
  ASSERT_EQ(p.size(), 20u);  // S1..S20; 10..50 mm fall on the 2.5 mm grid
  for (std::size_t k = 0; k < p.size(); ++k)
    EXPECT_NEAR(p[k].throw_m, 0.0025 * static_cast<double>(k + 1), 1e-12);
  int snaps = 0;
  for (const CapturePlan& c : p) snaps += c.snapshot ? 1 : 0;
  EXPECT_EQ(snaps, 5);
  EXPECT_TRUE(p[3].snapshot);   // 10 mm
  EXPECT_TRUE(p.back().snapshot);
  f.profile_every_m = 0.004;
  f.throw_m = 0.01;
  f.snapshot_throws_m = {0.005};
  const std::vector<CapturePlan> q = capture_plan(f);
  ASSERT_EQ(q.size(), 4u);  // 4, 5 (snapshot), 8, 10 (final)
  EXPECT_NEAR(q[1].throw_m, 0.005, 1e-15);
  EXPECT_TRUE(q[1].snapshot);
  EXPECT_NEAR(q[3].throw_m, 0.01, 1e-15);
  EXPECT_TRUE(q[3].snapshot);
}

TEST(FaultPlan, Labels) {
  EXPECT_EQ(throw_label(0.0025), "2.5mm");
  EXPECT_EQ(throw_label(0.010), "10mm");
  EXPECT_EQ(throw_label(0.0), "0mm");
  EXPECT_EQ(g_label(80), "80");
  EXPECT_EQ(g_label(12.5), "12.5");
  EXPECT_EQ(fault_dir_name(40), "fault-40g");
}

TEST(FaultSpeed, AutomaticSpeedKeepsTheInertialNumberAtTheLimit) {
  const ExperimentConfig c0 = tiny_config("unused");
  const World w = load_specimen(tiny_bed());
  ExperimentConfig c = c0;
  c.fault.speed_m_s = 0;
  for (double g : {1.0, 40.0, 80.0}) {
    const SpeedChoice s = choose_fault_speed(c, w, g);
    EXPECT_TRUE(s.automatic);
    EXPECT_LE(s.inertial_number, c.fault.max_inertial_number * (1 + 1e-9)) << g;
    EXPECT_GT(s.inertial_number, 0.85 * c.fault.max_inertial_number) << g;  // 2-digit rounding
    EXPECT_NEAR(s.band_width_m, 10 * s.mean_diameter_m, 1e-15);
    EXPECT_NEAR(s.inertial_number,
                analysis::inertial_number(s.speed_m_s / s.band_width_m, s.mean_diameter_m, 1850,
                                          s.mean_stress_Pa),
                1e-12);
  }
  // higher g, higher stress, faster quasi-static speed (I ~ v / sqrt(p))
  EXPECT_GT(choose_fault_speed(c, w, 80).speed_m_s, choose_fault_speed(c, w, 1).speed_m_s);
  c.fault.speed_m_s = 0.123;
  const SpeedChoice f = choose_fault_speed(c, w, 1);
  EXPECT_FALSE(f.automatic);
  EXPECT_EQ(f.speed_m_s, 0.123);
}

TEST(FaultStage, BlockMovesTheCommandedDistanceAndCapturesAtTheThrows) {
  TempDir t("fault_basic");
  const ExperimentConfig c = tiny_config(t.str());
  const std::string dir = t.str() + "/fault-1g";
  const FaultResult r = fault_tiny(c, 1.0, dir);
  const double b = 60.0 * std::numbers::pi / 180.0, slip = c.fault.throw_m / std::sin(b);
  const double step_motion = 1e-6;  // far more than one step's motion at 0.05 m/s
  EXPECT_GE(r.final_throw_m, c.fault.throw_m);
  EXPECT_LT(r.final_throw_m, c.fault.throw_m + step_motion);
  const World w1 = load_specimen(dir + "/specimen.scarp");
  double dx = 0, dy = 0;
  w1.group_displacement(kBlockGroup, dx, dy);
  EXPECT_NEAR(dx, slip * std::cos(b), step_motion);
  EXPECT_NEAR(dy, slip * std::sin(b), step_motion);
  EXPECT_NEAR(dy, r.final_throw_m, 1e-12);
  // walls 1, 4, 5 moved with the block, walls 2 and 3 did not
  for (const Wall& wl : w1.walls()) {
    if (wl.label == 2) {
      EXPECT_EQ(wl.ay, 0.0);
    }
    if (wl.label == 3) {
      EXPECT_EQ(wl.ax, c.specimen.box_right_m);
    }
    if (wl.label == 4) {
      EXPECT_NEAR(wl.ax, c.specimen.box_left_m + dx, 1e-12);
    }
  }
  // captures at 1, 2 (snapshot), 3 mm, each reached within one step
  ASSERT_EQ(r.captures.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(r.captures[k].target_m, 0.001 * static_cast<double>(k + 1), 1e-12);
    EXPECT_GE(r.captures[k].throw_m, r.captures[k].target_m - 1e-12);
    EXPECT_LT(r.captures[k].throw_m, r.captures[k].target_m + step_motion);
    if (k) {
      EXPECT_GT(r.captures[k].step, r.captures[k - 1].step);
    }
  }
  EXPECT_TRUE(r.captures[1].snapshot);
  EXPECT_EQ(r.speed.speed_m_s, 0.05);
  EXPECT_GT(r.steps_fault, 0);
  // the simulated time is the slip over the speed
  EXPECT_NEAR(r.simulated_time_s, slip / 0.05, 2e-6 / 0.05);

  // the sand: hanging wall up by about the throw, footwall far field barely moving
  const World w0 = load_specimen(dir + "/initial.scarp");
  double hx = 0, hy = 0, fx = 0, fy = 0;
  mean_displacement(w0, w1, -0.028, -0.018, hx, hy);
  mean_displacement(w0, w1, 0.045, 0.058, fx, fy);
  EXPECT_GT(hy, 0.6 * c.fault.throw_m);
  EXPECT_LT(hy, 1.3 * c.fault.throw_m);
  EXPECT_LT(std::hypot(fx, fy), 0.15 * c.fault.throw_m);
  // the sand resists the block: it pushes back down on it
  EXPECT_LT(r.captures.back().fy_N_per_m, 0.0);

  // files
  for (const char* f : {"profiles.csv", "reaction.csv", "markers_0mm.csv", "markers_1mm.csv",
                        "markers_2mm.csv", "markers_3mm.csv", "summary.json", "stage.done",
                        "initial.scarp", "specimen.scarp"})
    EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
  const CsvTable p = read_csv(dir + "/profiles.csv",
                              {"x_mm", "dy_mm_at_1mm", "dy_mm_at_2mm", "dy_mm_at_3mm"});
  EXPECT_GT(p.rows.size(), 60u);
  // the profile: up on the hanging wall, flat on the far footwall
  double up = 0, far = 0;
  long nu = 0, nf = 0;
  for (const auto& row : p.rows) {
    if (row[0] < -20) up += row[3], ++nu;
    if (row[0] > 45) far += row[3], ++nf;
  }
  EXPECT_GT(up / static_cast<double>(nu), 1.5);
  EXPECT_LT(std::fabs(far / static_cast<double>(nf)), 0.5);
  const CsvTable re = read_csv(dir + "/reaction.csv", {"throw_mm", "fx_N_per_m", "fy_N_per_m"});
  EXPECT_EQ(re.rows.size(), 3u);
  const CsvTable mk = read_csv(dir + "/markers_3mm.csv",
                               {"id", "marker_layer", "x0_mm", "y0_mm", "x_mm", "y_mm"});
  EXPECT_GT(mk.rows.size(), 20u);
  const std::string js = read_file(dir + "/summary.json");
  for (const char* k : {"\"stage\": \"fault\"", "\"final_throw_mm\"", "\"inertial_number\"",
                        "\"speed_m_s\"", "\"captures\"", "\"state_hash\"", "\"prototype\"",
                        "\"kappa_mid_depth\""})
    EXPECT_NE(js.find(k), std::string::npos) << k;

  // a rerun finds the run finished and does nothing
  FaultOptions o;
  o.g_level = 1;
  const ExperimentConfig c2 = c;
  StageContext ctx = context_for(dir);
  const FaultResult again = run_fault(c2, o, ctx);
  EXPECT_TRUE(again.skipped);
  EXPECT_EQ(again.state_hash, r.state_hash);
  EXPECT_EQ(again.steps_fault, r.steps_fault);
}

TEST(FaultStage, NormalSenseMovesTheBlockDown) {
  TempDir t("fault_normal");
  ExperimentConfig c = tiny_config(t.str());
  c.fault.sense = "normal";
  c.fault.throw_m = 0.002;
  c.fault.snapshot_throws_m = {};
  const std::string dir = t.str() + "/fault-1g";
  const FaultResult r = fault_tiny(c, 1.0, dir);
  const World w1 = load_specimen(dir + "/specimen.scarp");
  double dx = 0, dy = 0;
  w1.group_displacement(kBlockGroup, dx, dy);
  const double b = 60.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(dy, -0.002, 1e-6);
  EXPECT_NEAR(dx, -0.002 / std::tan(b), 1e-6);
  EXPECT_NEAR(r.final_throw_m, 0.002, 1e-6);
  const World w0 = load_specimen(dir + "/initial.scarp");
  double hx = 0, hy = 0;
  mean_displacement(w0, w1, -0.025, -0.018, hx, hy);
  EXPECT_LT(hy, -0.5 * 0.002);
}

// Both senses to a throw of a quarter of the bed at 80 g: every disk stays in the sand's
// region (above walls 1 and 2, on its side of the fault face; container.h), and the block moved
// exactly along the fault.  Before the container was sealed, a normal block opened the
// footwall's face below the tip and the footwall's disks fell through it.
TEST(FaultStage, EitherSenseToAQuarterOfTheBedAt80gKeepsEveryDiskInside) {
  for (const char* sense : {"reverse", "normal"}) {
    SCOPED_TRACE(sense);
    TempDir t(std::string("fault_quarter_") + sense);
    ExperimentConfig c = tiny_config(t.str());
    c.fault.sense = sense;
    c.fault.throw_m = 0.25 * c.specimen.height_m;  // 6 mm
    c.fault.profile_every_m = 0.003;
    c.fault.snapshot_throws_m = {};
    const std::string dir = t.str() + "/fault-80g";
    const FaultResult r = fault_tiny(c, 80.0, dir);
    const World w1 = load_specimen(dir + "/specimen.scarp");
    const double b = 60.0 * std::numbers::pi / 180.0, s = std::string(sense) == "normal" ? -1 : 1;
    double dx = 0, dy = 0;
    w1.group_displacement(kBlockGroup, dx, dy);
    const double step_motion = 1e-6;
    EXPECT_GE(std::fabs(dy), c.fault.throw_m);
    EXPECT_LT(std::fabs(dy), c.fault.throw_m + step_motion);
    EXPECT_NEAR(dx / dy, 1.0 / std::tan(b), 1e-9);  // along the fault, exactly
    EXPECT_EQ(s * dy > 0, true);
    // the walls where the block put them: wall 1's end (the block's corner) on the fault
    // plane, and, normal, wall 5 from that corner to the tip
    for (const Wall& wl : w1.walls()) {
      if (wl.label == 1) {
        EXPECT_NEAR(wl.bx, dx, 1e-12);
        EXPECT_NEAR(wl.by, dy, 1e-12);
      }
      if (wl.label == 5 && s < 0) {
        EXPECT_NEAR(wl.ax, dx, 1e-12);
        EXPECT_NEAR(wl.ay, dy, 1e-12);
        EXPECT_EQ(wl.bx, 0.0);
        EXPECT_EQ(wl.by, 0.0);
      }
    }
    // every disk centre in the sand's region: above the base on its side of the fault
    const double nx = -std::sin(b), ny = std::cos(b);  // the fault plane's normal, up-left
    long outside = 0;
    for (std::size_t i = 0; i < w1.size(); ++i) {
      const double x = w1.x()[i], y = w1.y()[i];
      const double side = nx * (x - dx) + ny * (y - dy);  // > 0: the hanging wall's side
      const bool hanging = side > 0;
      const bool above = hanging ? y > dy : y > 0.0;
      const bool in_box = x > c.specimen.box_left_m + dx && x < c.specimen.box_right_m;
      outside += !(above && in_box);
    }
    EXPECT_EQ(outside, 0);
    EXPECT_EQ(static_cast<long>(w1.size()), r.disks);
  }
}

namespace {

struct Killed : std::runtime_error {
  Killed() : std::runtime_error("killed") {}
};

// Runs to the end, killing the run after the k-th checkpoint (of each attempt) and
// resuming, until it finishes.  Returns the result and the number of kills.
FaultResult run_with_kills(const ExperimentConfig& c, double g, const std::string& dir,
                           int kill_after, int& kills, long& kill_step) {
  kills = 0;
  for (;;) {
    int n = 0;
    StageContext ctx = context_for(dir);
    ctx.checkpoint_every_s = 0;  // a checkpoint at every check
    if (kills == 0)
      ctx.after_checkpoint = [&](long step) {
        if (++n == kill_after) {
          kill_step = step;
          throw Killed();
        }
      };
    try {
      return fault_tiny(c, g, dir, &ctx);
    } catch (const Killed&) {
      ++kills;
    }
  }
}

// A number of a run's summary.json (NaN when missing).
double summary_number(const std::string& dir, const char* key) {
  const JsonValue j = read_json(dir + "/summary.json");
  const JsonValue* v = j.find(key);
  return v && v->is_number() ? v->number() : std::nan("");
}

// The tiny study faulted to 2 mm with no snapshots: the resume, kappa and damping tests.
ExperimentConfig short_config(const std::string& dir) {
  ExperimentConfig c = tiny_config(dir);
  c.fault.throw_m = 0.002;
  c.fault.snapshot_throws_m = {};
  return c;
}

// A run killed after its kill_after-th checkpoint and resumed once (checked): its result, and
// the step it was killed at.
FaultResult killed_once_and_resumed(const ExperimentConfig& c, double g, const std::string& dir,
                                    int kill_after, long* kill_step = nullptr) {
  int kills = 0;
  long step = -1;
  const FaultResult r = run_with_kills(c, g, dir, kill_after, kills, step);
  EXPECT_EQ(kills, 1) << kill_after;
  EXPECT_TRUE(r.resumed) << kill_after;
  if (kill_step) *kill_step = step;
  return r;
}

}  // namespace

TEST(FaultStage, KilledAndResumedRunIsBitIdentical) {
  for (const char* sense : {"reverse", "normal"}) {  // normal: wall 5's end slides with the block
  SCOPED_TRACE(sense);
  TempDir t(std::string("fault_resume_") + sense);
  ExperimentConfig c = short_config(t.str());
  c.fault.sense = sense;
  // at 4 g from the 1 g bed: the ramp 1 -> 2 -> 4 g is settled first, then the faulting
  const FaultResult ref = fault_tiny(c, 4.0, t.str() + "/ref");
  EXPECT_GT(ref.steps_settle, 0);
  const std::string ref_profiles = read_file(t.str() + "/ref/profiles.csv");
  const std::string ref_reaction = read_file(t.str() + "/ref/reaction.csv");
  // kill during the ramp (1st checkpoint) and during the faulting (a late one)
  for (int kill_after : {1, 2, 12}) {
    const std::string dir = t.str() + "/k" + std::to_string(kill_after);
    long kill_step = -1;
    const FaultResult r = killed_once_and_resumed(c, 4.0, dir, kill_after, &kill_step);
    if (kill_after == 1) {
      EXPECT_LT(kill_step, ref.start_step);  // killed while settling at 2 or 4 g
    }
    if (kill_after == 12) {
      EXPECT_GT(kill_step, ref.start_step);  // killed while faulting
    }
    EXPECT_EQ(r.state_hash, ref.state_hash) << kill_after;
    EXPECT_EQ(r.end_step, ref.end_step) << kill_after;
    EXPECT_EQ(r.steps_settle, ref.steps_settle) << kill_after;  // a resumed level counted whole
    EXPECT_EQ(read_file(dir + "/profiles.csv"), ref_profiles) << kill_after;
    EXPECT_EQ(read_file(dir + "/reaction.csv"), ref_reaction) << kill_after;
    EXPECT_EQ(load_specimen(dir + "/specimen.scarp").state_hash(),
              load_specimen(t.str() + "/ref/specimen.scarp").state_hash());
    EXPECT_FALSE(fs::exists(dir + "/fault.ckpt"));  // removed once finished
  }
  }
}

// fault.kappa_as_at_g (issue 15's factor 1): at the run's own g-level the scale is exactly 1
// and the run is the default run, bit for bit; at 4 g with kappa held at its 1 g value, every
// disk's stiffness is Eq. 13's times (4 / 1)^(1 - m), the bed settles to it before the block
// moves (at least as many settling steps as the plain 4 g run), the summary's kappa is the 1 g
// run's, and a run killed while settling or faulting resumes bit-identically.
TEST(FaultStage, KappaHeldAtAnotherGLevel) {
  TempDir t("fault_kappa");
  const ExperimentConfig c = short_config(t.str());
  const FaultResult ref1 = fault_tiny(c, 1.0, t.str() + "/ref1");
  const FaultResult ref4 = fault_tiny(c, 4.0, t.str() + "/ref4");
  ExperimentConfig k = c;
  k.fault.kappa_as_at_g = 1.0;
  const FaultResult same = fault_tiny(k, 1.0, t.str() + "/same");
  EXPECT_EQ(same.state_hash, ref1.state_hash);
  EXPECT_EQ(same.steps_settle, 0);
  EXPECT_NE(same.fingerprint, ref1.fingerprint);  // another experiment all the same

  const FaultResult r = fault_tiny(k, 4.0, t.str() + "/k4");
  EXPECT_NE(r.state_hash, ref4.state_hash);
  EXPECT_GE(r.steps_settle, ref4.steps_settle);  // the ramp, the last level at the new stiffness
  const double m = c.contact.stiffness_exponent;
  const double scale = std::pow(4.0, 1.0 - m);
  // every disk's stiffness, against Eq. 13 at its depth (the final positions: the disks have
  // moved a little since the last refresh, so to 1e-3)
  const World w = load_specimen(t.str() + "/k4/specimen.scarp");
  World eq13 = w;
  apply_depth_stiffness(eq13, depth_stiffness_from(c.contact));
  for (std::size_t i = 0; i < w.size(); ++i) {
    ASSERT_NEAR(w.kn()[i] / eq13.kn()[i], scale, 1e-3 * scale) << i;
    ASSERT_NEAR(w.ks()[i] / eq13.ks()[i], scale, 1e-3 * scale) << i;
  }
  // a bed already at the run's g-level settles to a scaled stiffness before the block moves
  ExperimentConfig soft = c;
  soft.fault.kappa_as_at_g = 4.0;  // at 1 g: kappa held at its 4 g value, the disks softer
  const FaultResult rs = fault_tiny(soft, 1.0, t.str() + "/soft1");
  EXPECT_GT(rs.steps_settle, 0);
  EXPECT_NEAR(summary_number(t.str() + "/soft1", "stiffness_scale"), std::pow(0.25, 1.0 - m), 1e-12);
  EXPECT_NE(rs.state_hash, ref1.state_hash);
  auto kappa = [](const std::string& dir) {
    return summary_number(dir, "kappa_mid_depth");
  };
  const double k1 = kappa(t.str() + "/ref1"), k4 = kappa(t.str() + "/ref4");
  EXPECT_NEAR(k4 / k1, std::pow(4.0, m - 1.0), 0.02 * k4 / k1);  // Eq. 13: kappa ~ N^(m - 1)
  EXPECT_NEAR(kappa(t.str() + "/k4") / k1, 1.0, 0.02);  // (p from the bed measured at each g)
  EXPECT_NEAR(summary_number(t.str() + "/k4", "stiffness_scale"), scale,
              1e-12 * scale);

  for (int kill_after : {1, 3, 12}) {
    const std::string dir = t.str() + "/kill" + std::to_string(kill_after);
    const FaultResult rk = killed_once_and_resumed(k, 4.0, dir, kill_after);
    EXPECT_EQ(rk.state_hash, r.state_hash) << kill_after;
    EXPECT_EQ(rk.steps_settle, r.steps_settle) << kill_after;
  }
}

// fault.local_damping: every disk damps with it from the start of the block's motion (the
// saved initial state too), the bed's contact.local_damping otherwise.
TEST(FaultStage, LocalDampingOfTheFaultRun) {
  TempDir t("fault_damping");
  const ExperimentConfig c = short_config(t.str());
  const FaultResult ref = fault_tiny(c, 1.0, t.str() + "/ref");
  const World w_ref = load_specimen(t.str() + "/ref/specimen.scarp");
  for (double a : w_ref.damping()) ASSERT_EQ(a, c.contact.local_damping);
  ExperimentConfig d = c;
  d.fault.local_damping = 0.2;
  const FaultResult r = fault_tiny(d, 1.0, t.str() + "/low");
  EXPECT_NE(r.state_hash, ref.state_hash);
  for (const char* f : {"/low/specimen.scarp", "/low/initial.scarp"}) {
    const World w = load_specimen(t.str() + f);
    for (double a : w.damping()) ASSERT_EQ(a, 0.2) << f;
  }
  EXPECT_EQ(summary_number(t.str() + "/low", "local_damping"), 0.2);
  EXPECT_EQ(summary_number(t.str() + "/ref", "local_damping"),
            c.contact.local_damping);
}

// fault.wall_friction: every wall (the bed's base and end walls, the block's fault face) has it
// from the start of the block's motion (the saved initial state too), the bed's otherwise.
TEST(FaultStage, WallFrictionOfTheFaultRun) {
  TempDir t("fault_wall_friction");
  const ExperimentConfig c = short_config(t.str());
  ASSERT_EQ(c.contact.wall_friction, 0.0);
  const FaultResult ref = fault_tiny(c, 1.0, t.str() + "/ref");
  const World w_ref = load_specimen(t.str() + "/ref/specimen.scarp");
  ASSERT_GE(w_ref.walls().size(), 5u);
  for (const Wall& wl : w_ref.walls()) ASSERT_EQ(wl.mu, 0.0) << wl.label;
  ExperimentConfig d = c;
  d.fault.wall_friction = 0.5;
  const FaultResult r = fault_tiny(d, 1.0, t.str() + "/rough");
  EXPECT_NE(r.state_hash, ref.state_hash);  // the disks on the base and the end walls grip
  for (const char* f : {"/rough/specimen.scarp", "/rough/initial.scarp"}) {
    const World w = load_specimen(t.str() + f);
    bool face = false;
    for (const Wall& wl : w.walls()) {
      ASSERT_EQ(wl.mu, 0.5) << f << " " << wl.label;
      face = face || wl.label == kFaultFaceLabel;
    }
    EXPECT_TRUE(face) << f;
  }
  EXPECT_EQ(summary_number(t.str() + "/rough", "wall_friction"), 0.5);
  EXPECT_EQ(summary_number(t.str() + "/ref", "wall_friction"), 0.0);
  // killed while faulting and resumed: the walls keep the friction (saved with the world)
  EXPECT_EQ(killed_once_and_resumed(d, 1.0, t.str() + "/rough-killed", 2).state_hash, r.state_hash);
}

// A bed generated for another dip (its wall 5 along 60 degrees) faulted at 75 degrees: the
// fault stage installs the skirt of the run's own dip and length, so no gap opens at the tip.
TEST(FaultStage, ABedOfAnotherDipGetsTheRunsFaultFace) {
  TempDir t("fault_other_dip");
  ExperimentConfig c = tiny_config(t.str());
  c.fault.dip_deg = 75;
  c.fault.throw_m = 0.004;
  c.fault.snapshot_throws_m = {};
  const std::string dir = t.str() + "/fault-1g";
  fault_tiny(c, 1.0, dir);
  const World w1 = load_specimen(dir + "/specimen.scarp");
  const double b = 75.0 * std::numbers::pi / 180.0;
  double dx = 0, dy = 0;
  w1.group_displacement(kBlockGroup, dx, dy);
  bool seen = false;
  for (const Wall& wl : w1.walls())
    if (wl.label == kFaultFaceLabel) {
      seen = true;
      // from the block's corner down along 75 degrees, past the tip
      EXPECT_NEAR(wl.ax, dx, 1e-12);
      EXPECT_NEAR(wl.ay, dy, 1e-12);
      EXPECT_NEAR(std::atan2(wl.ay - wl.by, wl.ax - wl.bx), b, 1e-9);
      EXPECT_LT(wl.by, -0.001);
    }
  EXPECT_TRUE(seen);
  for (std::size_t i = 0; i < w1.size(); ++i) EXPECT_GT(w1.y()[i], 0.0);  // none fell through
}

TEST(FaultStage, NoBedIsAnInputError) {
  TempDir t("fault_nobed");
  const ExperimentConfig c = tiny_config(t.str());
  FaultOptions o;
  o.g_level = 1;
  StageContext ctx = context_for(t.str() + "/fault-1g");
  EXPECT_THROW(run_fault(c, o, ctx), InputError);
}

TEST(FaultStage, AFinishedRunOfAnotherExperimentIsRedone) {
  TempDir t("fault_other");
  ExperimentConfig c = tiny_config(t.str());
  c.fault.throw_m = 0.001;
  c.fault.snapshot_throws_m = {};
  const std::string dir = t.str() + "/fault-1g";
  const FaultResult a = fault_tiny(c, 1.0, dir);
  EXPECT_TRUE(fault_finished(dir, stage_fingerprint(c, Stage::Fault)));
  c.fault.throw_m = 0.002;  // another experiment in the same folder (a forced run)
  EXPECT_FALSE(fault_finished(dir, stage_fingerprint(c, Stage::Fault)));
  const FaultResult b = fault_tiny(c, 1.0, dir);
  EXPECT_FALSE(b.skipped);
  EXPECT_NEAR(b.final_throw_m, 0.002, 1e-6);
  EXPECT_TRUE(fault_finished(dir, stage_fingerprint(c, Stage::Fault)));
}

TEST(Examples, LoadWithTheStrictLoader) {
  for (const char* f : {"default.toml", "full-study.toml"}) {
    const std::string path = std::string(SCARP_SOURCE_DIR) + "/examples/" + f;
    ExperimentConfig c;
    ASSERT_NO_THROW(c = load_experiment(path)) << f;
    EXPECT_EQ(c.fault.throw_m, 0.050) << f;
    EXPECT_EQ(c.fault.dip_deg, 60.0) << f;
    EXPECT_EQ(c.specimen.height_m, 0.200) << f;
    EXPECT_EQ(c.fault.g_levels.back(), 80.0) << f;
  }
  // the full study is the paper's: every table at its default (the fingerprint of the
  // defaults) but the deposition damping (0.1: examples/full-study.toml says why)
  ExperimentConfig full = load_experiment(std::string(SCARP_SOURCE_DIR) + "/examples/full-study.toml");
  ExperimentConfig paper;
  EXPECT_NE(fingerprint(full), fingerprint(paper));
  paper.specimen.deposition_damping = 0.1;
  EXPECT_EQ(fingerprint(full), fingerprint(paper));
}

TEST(FaultCli, NoBedIsOneLineError) {
  TempDir t("fault_cli");
  const std::string toml = t.str() + "/e.toml";
  write_file_atomic(toml, "[output]\ndir = \"" + t.str() + "/out\"\n");
  const std::string err = t.str() + "/err.txt";
  const std::string cmd = std::string(SCARP_BINARY) + " fault " + toml + " --g 80 --quiet 2>" + err;
  const int rc = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
  const std::string e = read_file(err);
  EXPECT_EQ(std::count(e.begin(), e.end(), '\n'), 1) << e;
  EXPECT_NE(e.find("scarp generate"), std::string::npos) << e;
}

TEST(FaultStage, SameResultForAnyThreadCount) {
  TempDir t("fault_threads");
  ExperimentConfig c = tiny_config(t.str());
  c.fault.throw_m = 0.001;
  c.fault.snapshot_throws_m = {};
  const FaultResult one = fault_tiny(c, 1.0, t.str() + "/one");
  c.threads = 3;
  const FaultResult three = fault_tiny(c, 1.0, t.str() + "/three");
  EXPECT_EQ(one.state_hash, three.state_hash);
  EXPECT_EQ(read_file(t.str() + "/one/profiles.csv"), read_file(t.str() + "/three/profiles.csv"));
}
