// Stable integration at the automatic time step next to PFC's stiff 6e12 N/m walls.
//
// A ball-wall contact combines the ball's kn and the wall's in series, so with 6e12 N/m walls
// it is (almost exactly) the ball's own: the automatic step dt = 0.8 sqrt(m / k_sum) (the
// smaller of translation and rotation, k_sum the summed stiffness of the touching contacts,
// the ball's own kn if none) is not shortened by the walls, and the integration stays stable.
//
// Analytic bound for the resting, undamped disk: the central-difference scheme applied to
// m u'' = -K u with omega dt < 2 has the exact discrete solution u_n = U sin(w~ n dt) with
// sin(w~ dt / 2) = omega dt / 2, and half-step velocities v = U omega cos(...).  Starting at
// the equilibrium with half-step velocity v0 = U omega cos(w~ dt / 2), the kinetic energy can
// never exceed KE0 / cos^2(w~ dt / 2) = KE0 / (1 - (omega dt / 2)^2) (= 1.19 KE0 at
// omega dt = 0.8), and it comes arbitrarily close to that bound.  Were the step too long for
// the contact (omega dt > 2: e.g. a wall stiffness not put in series), the amplitude would
// grow exponentially.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

TEST(Stability, AutomaticStepFormula) {
  const double r = 1e-3, kn = 1e7;
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  // free ball: its own kn
  {
    World w(s);
    w.add_ball(0.0, 0.0, r, material(kn, 0.5, 0.7));
    const double m = w.mass()[0];
    EXPECT_NEAR(w.dt(), 0.8 * std::sqrt(m / kn), 1e-14 * std::sqrt(m / kn));
  }
  // ball on a 6e12 N/m floor: series(kn, 6e12) (translation; the rotational step
  // sqrt(I / (ks r^2)) = sqrt(3 m / (2 kn)) is longer)
  {
    World w(s);
    w.add_wall(wall(-0.01, 0.0, 0.01, 0.0));
    w.add_ball(0.0, r - 1e-7, r, material(kn, 0.5, 0.7));
    const double m = w.mass()[0], k = law::series(kn, 6.0e12);
    EXPECT_NEAR(w.dt(), 0.8 * std::sqrt(m / k), 1e-14 * std::sqrt(m / k));
    EXPECT_GT(w.dt(), 0.8 * std::sqrt(m / kn));  // never shorter than the free ball's... barely
    EXPECT_LT(w.dt(), 0.8 * std::sqrt(m / kn) * (1.0 + 1e-6));
  }
  // ball in a corner, two walls: k = 2 series(kn, 6e12)
  {
    World w(s);
    w.add_wall(wall(-0.01, 0.0, 0.01, 0.0));
    w.add_wall(wall(-r + 1e-7, 0.0, -r + 1e-7, 0.01));
    w.add_ball(0.0, r - 1e-7, r, material(kn, 0.5, 0.7));
    const double m = w.mass()[0], k = 2.0 * law::series(kn, 6.0e12);
    EXPECT_NEAR(w.dt(), 0.8 * std::sqrt(m / k), 1e-14 * std::sqrt(m / k));
  }
  // two touching balls of different size and stiffness, one also on the floor: the minimum
  // over balls of 0.8 sqrt(m_i / k_i)
  {
    World w(s);
    w.add_wall(wall(-0.01, 0.0, 0.01, 0.0));
    w.add_ball(0.0, r - 1e-7, r, material(kn, 0.5, 0.7));
    const double r2 = 0.5e-3, kn2 = 3e7;
    w.add_ball(0.0, r - 1e-7 + r + r2 - 1e-7, r2, material(kn2, 0.5, 0.7));
    const double k0 = law::series(kn, 6.0e12) + law::series(kn, kn2);
    const double k1 = law::series(kn, kn2);
    const double expect =
        0.8 * std::min(std::sqrt(w.mass()[0] / k0), std::sqrt(w.mass()[1] / k1));
    EXPECT_NEAR(w.dt(), expect, 1e-14 * expect);
  }
  // a softer rotational spring (ks = 3 kn, unusual) makes rotation the limit:
  // sqrt(I / (ks r^2)) = sqrt(m / (2 ks))
  {
    World w(s);
    BallMaterial mat = material(kn, 0.5, 0.7);
    mat.ks = 3.0 * kn;
    w.add_ball(0.0, 0.0, r, mat);
    const double m = w.mass()[0];
    EXPECT_NEAR(w.dt(), 0.8 * std::sqrt(m / (2.0 * mat.ks)), 1e-14 * std::sqrt(m / kn));
  }
}

TEST(Stability, RestingUndampedDiskOnStiffWallStaysBounded) {
  // At 80 g (the paper's highest stage) the static overlap is 4.6e-7 m.  (At 1 g the
  // oscillation, ~1e-9 m, would sit on a centre coordinate of 1e-3 m whose rounding, 1e-19 m a
  // step, random-walks the amplitude by ~1e-8 over the run.)
  const double r = 1e-3, kn = 1e7, g_level = 80.0, g = g_level * kStandardGravity;
  World::Settings s;
  s.g_level = g_level;
  s.threads = 1;
  World w(s);
  const Wall fl = wall(-0.01, 0.0, 0.01, 0.0, 0.5);
  w.add_wall(fl);
  const BallMaterial mat = material(kn, 0.5, 0.0);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double K = law::series(kn, fl.kn);
  const double ov = m * g / K;
  w.add_ball(0.0, r - ov, r, mat);
  const double omega = std::sqrt(K / m);
  const double v0 = 0.3 * ov * omega;  // amplitude ~0.33 of the static overlap: stays touching
  w.set_ball_velocity(0, 0.0, -v0, 0.0);
  const double dt = w.dt();
  EXPECT_NEAR(dt, 0.8 * std::sqrt(m / K), 1e-14 * dt);
  const double wh = omega * dt;
  const double ke0 = 0.5 * m * v0 * v0;
  const double bound = ke0 / (1.0 - 0.25 * wh * wh);
  double ke_max = 0;
  for (long k = 0; k < 20000; ++k) {
    w.step(1);
    ASSERT_EQ(w.diagnostics().contacts_ball_wall, 1u) << "step " << k;
    const double ke = w.diagnostics().kinetic_energy_J;
    ke_max = std::max(ke_max, ke);
  }
  std::printf("  omega dt = %.6f; max KE / KE0 = %.9f (discrete bound %.9f)\n", wh, ke_max / ke0,
              bound / ke0);
  EXPECT_NEAR(wh, 0.8, 1e-12);
  EXPECT_LE(ke_max, bound * (1.0 + 1e-10));
  EXPECT_GE(ke_max, bound * 0.999);  // the bound is reached: a real oscillation, no decay
}

TEST(Stability, DampedDisksBouncingInStiffBoxLoseEnergy) {
  // 40 disks with random velocities in a closed 6e12 N/m box, no gravity, alpha 0.7: every
  // contact dissipates, so the kinetic energy can never exceed its initial value.
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double L = 0.02;
  w.add_wall(wall(0, 0, L, 0, 0.3));
  w.add_wall(wall(L, 0, L, L, 0.3));
  w.add_wall(wall(L, L, 0, L, 0.3));
  w.add_wall(wall(0, L, 0, 0, 0.3));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uv(-1.0, 1.0), ur(0.6e-3, 1.0e-3);
  for (int a = 0; a < 8; ++a)
    for (int b = 0; b < 5; ++b) {
      const std::size_t i =
          w.add_ball(1.2e-3 + a * 2.4e-3, 1.2e-3 + b * 3.0e-3, ur(rng), material(1e7, 0.5, 0.7));
      w.set_ball_velocity(i, uv(rng), uv(rng), 100.0 * uv(rng));
    }
  w.step(1);
  const double ke0 = w.diagnostics().kinetic_energy_J;
  double ke_max = 0;
  long wall_touch_steps = 0;
  for (long k = 0; k < 30000; ++k) {
    w.step(1);
    const Diagnostics d = w.diagnostics();
    ke_max = std::max(ke_max, d.kinetic_energy_J);
    wall_touch_steps += d.contacts_ball_wall > 0 ? 1 : 0;
    for (std::size_t i = 0; i < w.size(); ++i) {
      ASSERT_TRUE(w.x()[i] > 0 && w.x()[i] < L && w.y()[i] > 0 && w.y()[i] < L)
          << "ball " << i << " escaped at step " << k;
    }
  }
  const double ke_end = w.diagnostics().kinetic_energy_J;
  std::printf("  KE0 %.4e J, max %.4e J, end %.4e J; %ld steps with wall contacts\n", ke0, ke_max,
              ke_end, wall_touch_steps);
  EXPECT_LE(ke_max, ke0);
  EXPECT_LT(ke_end, 0.05 * ke0);
  EXPECT_GT(wall_touch_steps, 200);
}
