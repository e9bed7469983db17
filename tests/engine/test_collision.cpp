// Head-on elastic collision of two disks: no damping, no friction, no gravity.
//
// Analytic answer (linear spring Kn = kn1 kn2 / (kn1 + kn2) between masses m1, m2): the relative
// coordinate is a harmonic oscillator of mass m_eff = m1 m2 / (m1 + m2) for as long as the disks
// overlap, so the contact lasts half a period, T = pi sqrt(m_eff / Kn), whatever the impact
// speed; the collision is perfectly elastic (restitution 1, kinetic energy unchanged) and the
// pair force is equal and opposite, so momentum is conserved to round-off.
//
// Discretisation: the engine's central-difference scheme samples the force at x_n; the step
// on which contact begins (or ends) has the boundary somewhere inside it, so the measured
// duration (touching steps x dt) is within a couple of dt of T.  The energy error of a
// bounce comes only from those two partial steps: the force there is at most Kn v dt, acting
// over at most v dt, so |dE| <~ Kn (v dt)^2 and |dE| / E <~ (omega dt)^2 with
// omega = sqrt(Kn / m_eff).  (For the central-difference scheme on a one-sided spring the
// worst case over the entry phase is ~0.25 (omega dt)^2; we allow (omega dt)^2.)
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;

namespace {

struct Outcome {
  double duration = 0, expected = 0, dt = 0;
  double ke_before = 0, ke_after = 0, e_tol = 0;
  double p_before = 0, p_after = 0, p_scale = 0;
  double restitution = 0;
  long touching_steps = 0;
  bool separated = false;
};

Outcome collide(double r1, double r2, const BallMaterial& m1, const BallMaterial& m2, double v1,
                double v2, double dt_fraction) {
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double gap = 2e-5;
  w.add_ball(0.0, 0.0, r1, m1);
  w.add_ball(r1 + r2 + gap, 0.0, r2, m2);
  w.set_ball_velocity(0, v1, 0.0, 0.0);
  w.set_ball_velocity(1, v2, 0.0, 0.0);
  const double ma = w.mass()[0], mb = w.mass()[1];
  const double kn = law::series(m1.kn, m2.kn);
  const double meff = ma * mb / (ma + mb);
  Outcome o;
  o.expected = std::numbers::pi * std::sqrt(meff / kn);
  o.dt = o.expected * dt_fraction;
  w.set_fixed_dt(o.dt);
  const double omega = std::sqrt(kn / meff);
  o.e_tol = (omega * o.dt) * (omega * o.dt);
  o.ke_before = 0.5 * ma * v1 * v1 + 0.5 * mb * v2 * v2;
  o.p_before = ma * v1 + mb * v2;
  o.p_scale = ma * std::fabs(v1) + mb * std::fabs(v2);
  bool touched = false;
  for (long k = 0; k < 1000000; ++k) {
    w.step(1);
    const auto d = w.diagnostics();
    if (d.contacts_ball_ball > 0) {
      touched = true;
      ++o.touching_steps;
    } else if (touched) {
      o.separated = true;
      break;
    }
  }
  // a few more free-flight steps: velocities must no longer change
  w.step(5);
  o.duration = static_cast<double>(o.touching_steps) * o.dt;
  o.ke_after = w.diagnostics().kinetic_energy_J;
  o.p_after = ma * w.vx()[0] + mb * w.vx()[1];
  o.restitution = -(w.vx()[1] - w.vx()[0]) / (v2 - v1);
  EXPECT_EQ(w.vy()[0], 0.0);
  EXPECT_EQ(w.vy()[1], 0.0);
  EXPECT_EQ(w.spin()[0], 0.0);
  EXPECT_EQ(w.spin()[1], 0.0);
  return o;
}

void check(const Outcome& o) {
  ASSERT_TRUE(o.separated);
  std::printf("  contact duration %.6e s (analytic %.6e s, dt %.3e, %ld steps)\n", o.duration,
              o.expected, o.dt, o.touching_steps);
  std::printf("  KE before %.12e after %.12e (rel %.2e, tol %.2e); restitution %.9f\n",
              o.ke_before, o.ke_after, (o.ke_after - o.ke_before) / o.ke_before, o.e_tol,
              o.restitution);
  std::printf("  momentum before %.17e after %.17e\n", o.p_before, o.p_after);
  EXPECT_NEAR(o.duration, o.expected, 2.0 * o.dt);
  EXPECT_NEAR(o.ke_after, o.ke_before, o.e_tol * o.ke_before);
  // restitution e = sqrt(KE ratio in the centre-of-mass frame): within the same tolerance
  EXPECT_NEAR(o.restitution, 1.0, o.e_tol);
  EXPECT_NEAR(o.p_after, o.p_before, 1e-14 * o.p_scale);
}

}  // namespace

TEST(Collision, HeadOnElasticUnequalDisks) {
  const BallMaterial a = material(1e7, 0.0, 0.0, 1850.0);
  const BallMaterial b = material(2e7, 0.0, 0.0, 2650.0);
  check(collide(1.0e-3, 1.5e-3, a, b, 0.1, -0.05, 1.0 / 200.0));
}

TEST(Collision, HeadOnElasticEqualDisksSwapVelocities) {
  const BallMaterial a = material(1e7, 0.0, 0.0);
  const Outcome o = collide(1.0e-3, 1.0e-3, a, a, 0.2, 0.0, 1.0 / 100.0);
  check(o);
}

TEST(Collision, DurationIndependentOfImpactSpeed) {
  // Linear contact: T does not depend on the speed (a Hertzian contact's would).
  const BallMaterial a = material(1e7, 0.0, 0.0);
  const BallMaterial b = material(0.5e7, 0.0, 0.0, 1000.0);
  const Outcome slow = collide(1.2e-3, 0.8e-3, a, b, 0.02, 0.0, 1.0 / 300.0);
  const Outcome fast = collide(1.2e-3, 0.8e-3, a, b, 0.5, -0.3, 1.0 / 300.0);
  check(slow);
  check(fast);
  EXPECT_NEAR(slow.duration, fast.duration, 2.0 * slow.dt);
}
