// Numerical guards (src/engine/guards.h), tested here with the other run-robustness pieces.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.h"
#include "engine/guards.h"
#include "engine/world.h"

using namespace scarp;

namespace {
World small_world() {
  World w(World::Settings{.g_level = 0.0});  // nothing moves unless a test makes it
  BallMaterial mat;
  for (int i = 0; i < 10; ++i) w.add_ball(0.01 * i, 0.005, 0.002, mat, 0, 100 + i);
  w.add_wall(Wall{-0.01, 0.0, 0.11, 0.0});
  return w;
}
std::string guard_error(const World& w, const GuardLimits& g, GuardHistory* h = nullptr) {
  try {
    check_world(w, g, "fault-40g", h);
  } catch (const RunError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Guards, HealthyWorldPasses) {
  World w = small_world();
  w.step(100);
  GuardLimits g{.x_min = -0.01, .x_max = 0.11, .y_min = 0.0, .y_max = 0.1, .margin_m = 0.002,
                .max_kinetic_energy_J = 1.0};
  EXPECT_NO_THROW(check_world(w, g, "settle"));
  EXPECT_NO_THROW(check_world(World{}, g, "empty"));
}

TEST(Guards, NanVelocityNamesStageStepAndParticle) {
  World w = small_world();
  w.step(3);
  w.set_ball_velocity(4, std::nan(""), 0.0, 0.0);
  EXPECT_EQ(guard_error(w, GuardLimits{}),
            "fault-40g: step 3: disk id 104 (index 4) at (0.04, 0.005) m: velocity is not finite "
            "(vx=nan, vy=0, spin=0); the run is numerically unstable (try a smaller "
            "contact.dt_safety, or check the stiffness and density values)");
}

TEST(Guards, NonFinitePositionAndForce) {
  World w = small_world();
  w.set_ball_velocity(2, std::numeric_limits<double>::infinity(), 0, 0);
  w.step(1);  // the position becomes infinite
  const std::string e = guard_error(w, GuardLimits{});
  EXPECT_NE(e.find("step 1: disk id 102 (index 2) at (inf, 0.005) m: position is not finite"),
            std::string::npos)
      << e;
  World f = small_world();
  f.set_ball_stiffness(0, std::numeric_limits<double>::infinity(), 1.0);
  f.set_ball_stiffness(1, std::numeric_limits<double>::infinity(), 1.0);
  f.add_ball(0.003, 0.005, 0.002, BallMaterial{}, 0, 7);  // overlapping ball 0
  f.set_fixed_dt(1e-6);
  f.step(1);
  const std::string fe = guard_error(f, GuardLimits{});
  EXPECT_NE(fe.find("not finite"), std::string::npos) << fe;
}

TEST(Guards, DiskOutsideTheBox) {
  World w = small_world();
  GuardLimits g{.x_min = 0.0, .x_max = 0.05, .y_min = 0.0, .y_max = 0.1, .margin_m = 0.001};
  EXPECT_EQ(guard_error(w, g),
            "fault-40g: step 0: disk id 106 (index 6) at (0.06, 0.005) m: outside the box [0, "
            "0.05] x [0, 0.1] m (margin 0.001 m); a disk escaped through a wall (too fast for "
            "the wall stiffness, or a gap between walls)");
  g.x_max = 0.085;
  g.margin_m = 0.0;
  EXPECT_NE(guard_error(w, g).find("disk id 109"), std::string::npos);
  g.margin_m = 0.01;
  EXPECT_EQ(guard_error(w, g), "");
}

TEST(Guards, KineticEnergyLimitAndRunaway) {
  World w = small_world();
  w.set_ball_velocity(3, 10.0, 0.0, 0.0);
  const double ke = kinetic_energy(w);
  EXPECT_NEAR(ke, 0.5 * w.mass()[3] * 100.0, 1e-12);
  GuardLimits g{.max_kinetic_energy_J = ke / 2};
  const std::string e = guard_error(w, g);
  EXPECT_NE(e.find("disk id 103 (index 3)"), std::string::npos) << e;
  EXPECT_NE(e.find("the kinetic energy"), std::string::npos) << e;
  EXPECT_NE(e.find("exceeds the limit"), std::string::npos) << e;

  GuardLimits r{.runaway_factor = 100, .runaway_floor_J = 1e-9};
  GuardHistory h;
  World q = small_world();
  q.set_ball_velocity(1, 0.01, 0.0, 0.0);
  EXPECT_EQ(guard_error(q, r, &h), "");
  EXPECT_GT(h.kinetic_energy_J, 0.0);
  q.set_ball_velocity(1, 0.05, 0.0, 0.0);  // x25: fine
  EXPECT_EQ(guard_error(q, r, &h), "");
  q.set_ball_velocity(1, 1.0, 0.0, 0.0);  // x400
  const std::string re = guard_error(q, r, &h);
  EXPECT_NE(re.find("the kinetic energy grew from"), std::string::npos) << re;
  EXPECT_NE(re.find("more than 100 times"), std::string::npos) << re;
}
