// settle(): the ratio criterion and the optional rest criterion (a measure that must change by
// less than a tolerance over one window, windows at absolute step multiples), including an
// exact resume of the rest criterion's state.  The world is one disk resting on a floor; the
// measure is a constructed one, 1 mm halving every 1000 steps, so the step at which it rests
// is known: the change over the window ending at step 1000 k is 1 mm * 0.5^k, first below
// 1 um at k = 10.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "engine/world.h"
#include "experiment/stage.h"

using namespace scarp;

namespace {

World disk_on_floor() {
  World::Settings s;
  s.threads = 1;
  World w(s);
  Wall floor;
  floor.ax = -0.01, floor.bx = 0.01;
  w.add_wall(floor);
  w.add_ball(0.0, 1e-3, 1e-3, BallMaterial{});
  return w;
}

double decaying(const World& w) {
  return 1e-3 * std::pow(0.5, static_cast<double>(w.step_count()) / 1000.0);
}

SettleOptions options() {
  SettleOptions o;
  o.min_coordination = 0.0;
  o.check_every = 200;
  return o;
}

RestCriterion decaying_rest() {
  RestCriterion rest;
  rest.window_steps = 1000;
  rest.tol = 1e-6;
  rest.measure = decaying;
  return rest;
}

struct Stop {};

}  // namespace

TEST(Settle, RatioAloneReturnsAtTheFirstQuietCheck) {
  World w = disk_on_floor();
  const SettleResult r = settle(w, options(), StageContext{}, {});
  EXPECT_LT(r.ratio, 0.01);
  EXPECT_LE(w.step_count(), 2000);
  EXPECT_EQ(w.step_count() % 200, 0);
}

TEST(Settle, RestCriterionWaitsForTheMeasureToStop) {
  World w = disk_on_floor();
  RestCriterion rest = decaying_rest();
  SettleOptions o = options();
  o.rest = &rest;
  settle(w, o, StageContext{}, {});
  EXPECT_EQ(w.step_count(), 10000);
  EXPECT_NEAR(rest.change, 1e-3 * std::pow(0.5, 10), 1e-15);
  EXPECT_LT(rest.change, rest.tol);
  EXPECT_DOUBLE_EQ(rest.last, decaying(w));
}

TEST(Settle, RestCriterionResumesExactly) {
  World a = disk_on_floor();
  RestCriterion ra = decaying_rest();
  SettleOptions oa = options();
  oa.rest = &ra;
  settle(a, oa, StageContext{}, {});

  // b stops at the checkpoint of step 5400 (inside a window), saving the world and `last`
  World b = disk_on_floor();
  RestCriterion rb = decaying_rest();
  SettleOptions ob = options();
  ob.rest = &rb;
  std::string saved;
  double saved_last = 0;
  try {
    settle(b, ob, StageContext{}, [&](long step) {
      if (step == 5400) {
        std::ostringstream out;
        b.save_state(out);
        saved = out.str();
        saved_last = rb.last;
        throw Stop{};
      }
    });
    FAIL() << "no checkpoint at step 5400";
  } catch (const Stop&) {
  }
  World c = disk_on_floor();
  std::istringstream in(saved);
  c.load_state(in);
  RestCriterion rc = decaying_rest();
  rc.last = saved_last;
  SettleOptions oc = options();
  oc.rest = &rc;
  settle(c, oc, StageContext{}, {});
  EXPECT_EQ(c.step_count(), a.step_count());
  EXPECT_EQ(c.state_hash(), a.state_hash());
  EXPECT_EQ(rc.change, ra.change);
}

namespace {
struct ProgressV2 {
  long step = 0;
  double t = 0;
};
}  // namespace
template <>
struct scarp::record::Fields<ProgressV2> {
  static constexpr const char* name = "test-progress";
  static constexpr int version = 2;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("step", r.step);
    f("t", r.t);
  }
};

// Every stage reads its checkpoint through resume_from: a payload of this scarp comes back with
// its world; one of an older record version (or damaged) is refused in one line that names the
// file and says how to start over.
TEST(Checkpoint, PayloadRoundTripAndAnOlderOneRefusedByName) {
  World w;
  w.add_ball(0.0, 0.01, 1e-3, BallMaterial{});
  w.step(3);
  const std::string payload = checkpoint_payload(ProgressV2{7, 0.25}, w);
  World back;
  const ProgressV2 p = resume_from<ProgressV2>(payload, back, "dir/x.ckpt", "test");
  EXPECT_EQ(p.step, 7);
  EXPECT_EQ(p.t, 0.25);
  EXPECT_EQ(back.state_hash(), w.state_hash());
  std::string old = payload;
  old.replace(old.find("test-progress 2"), 15, "test-progress 1");
  try {
    World w2;
    (void)resume_from<ProgressV2>(old, w2, "dir/x.ckpt", "test");
    FAIL() << "an older checkpoint was resumed";
  } catch (const RunError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
    EXPECT_EQ(m.rfind("dir/x.ckpt: not a checkpoint this scarp's test stage can resume", 0), 0u) << m;
    EXPECT_NE(m.find("expected 'test-progress 2', found 'test-progress 1'"), std::string::npos) << m;
    EXPECT_NE(m.find("delete it to run the stage from the start"), std::string::npos) << m;
  }
  // a damaged world after a good record is refused the same way
  try {
    World w3;
    (void)resume_from<ProgressV2>(payload.substr(0, payload.size() / 2 + 40), w3, "dir/x.ckpt", "test");
    FAIL() << "a damaged checkpoint was resumed";
  } catch (const RunError& e) {
    EXPECT_NE(std::string(e.what()).find("not a checkpoint"), std::string::npos) << e.what();
  }
}
