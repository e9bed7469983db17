// PFC local damping on a linear oscillator: a disk resting on a floor wall under gravity,
// displaced by an initial vertical velocity small enough that it never leaves the floor, so
// the unbalanced force (gravity included) is F = -K u, u the displacement from the static
// position, K = series(ball kn, wall kn).
//
// Derivation.  m u'' = F - alpha |F| sign(v).
//  * Moving away from equilibrium (u v > 0): F = -K u opposes v, so the damping force
//    -alpha |F| sign(v) = -alpha K u: m u'' = -K (1 + alpha) u, a stiffer spring.  From the
//    equilibrium speed v0 to the turning point A: (1/2) m v0^2 = (1/2) K (1 + alpha) A^2.
//  * Moving back (u v < 0): the damping force is +alpha K u, m u'' = -K (1 - alpha) u; back at
//    equilibrium (1/2) m v1^2 = (1/2) K (1 - alpha) A^2.
// So the kinetic energy at successive equilibrium crossings (each half cycle) falls by the
// factor q = (1 - alpha) / (1 + alpha), independent of amplitude: per full cycle the energy
// ratio is q^2 and the fraction removed is 1 - q^2 (~ 4 alpha for small alpha; a viscous
// dashpot removes 1 - exp(-4 pi zeta), whence PFC's equivalence zeta = alpha / pi).  The
// period is T = (pi / omega) (1 / sqrt(1 + alpha) + 1 / sqrt(1 - alpha)), omega = sqrt(K/m).
//
// Discretisation: dt = T0 / 400; the sampled maximum of the kinetic energy per half cycle is
// within (omega dt)^2 ~ 2.5e-4 of the true one, and the one-step lag of sign(v) at the turning
// points changes the work by a similar fraction, so 1 % tolerances are ample for the energy.
// The period is less accurate: for the one step after each turning point the damping still
// has the old sign(v), a wrong impulse 2 alpha K A dt that brings the disk back early by about
// 2 alpha dt / (1 - alpha); so the period gets a tolerance of 0.5 % plus 8 dt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

struct Peaks {
  std::vector<double> ke, t;  // local maxima of the kinetic energy and their times
  double ke0 = 0, omega = 0, dt = 0;
  bool stayed_in_contact = true;
};

Peaks oscillate(double alpha, int half_cycles) {
  const double r = 1e-3, kn = 1e7, g = kStandardGravity;
  World::Settings s;
  s.threads = 1;
  World w(s);
  const Wall fl = wall(-0.01, 0.0, 0.01, 0.0, 0.0);
  w.add_wall(fl);
  const BallMaterial mat = material(kn, 0.0, alpha);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double K = law::series(kn, fl.kn);
  const double ov = m * g / K;  // static overlap
  w.add_ball(0.0, r - ov, r, mat);
  Peaks p;
  p.omega = std::sqrt(K / m);
  // amplitude half the static overlap on the first (stiffened) quarter cycle
  const double v0 = 0.5 * ov * p.omega * std::sqrt(1.0 + alpha);
  w.set_ball_velocity(0, 0.0, -v0, 0.0);
  const double T0 = 2.0 * std::numbers::pi / p.omega;
  const double dt = T0 / 400.0;
  w.set_fixed_dt(dt);
  p.dt = dt;
  p.ke0 = 0.5 * m * v0 * v0;
  std::vector<double> ke{p.ke0};
  std::vector<double> t{0.0};
  const long steps = static_cast<long>(half_cycles) * 300;  // > half_cycles * T / 2 / dt
  for (long k = 0; k < steps; ++k) {
    w.step(1);
    if (w.diagnostics().contacts_ball_wall != 1) p.stayed_in_contact = false;
    const double vy = w.vy()[0];
    ke.push_back(0.5 * m * vy * vy);
    t.push_back(w.time() - 0.5 * dt);
  }
  for (std::size_t k = 1; k + 1 < ke.size(); ++k)
    if (ke[k] > ke[k - 1] && ke[k] >= ke[k + 1]) {
      p.ke.push_back(ke[k]);
      p.t.push_back(t[k]);
    }
  return p;
}

void check_alpha(double alpha) {
  const int half = 6;
  const Peaks p = oscillate(alpha, half);
  ASSERT_TRUE(p.stayed_in_contact);
  ASSERT_GE(p.ke.size(), static_cast<std::size_t>(half - 1));
  const double q = (1.0 - alpha) / (1.0 + alpha);
  std::printf("  alpha %.2f: analytic KE ratio per half cycle %.6f; measured", alpha, q);
  double prev = p.ke0;
  for (std::size_t k = 0; k < 4; ++k) {
    std::printf(" %.6f", p.ke[k] / prev);
    EXPECT_NEAR(p.ke[k] / prev, q, 0.01 * q) << "half cycle " << k + 1;
    prev = p.ke[k];
  }
  // energy fraction removed per full cycle
  const double removed = 1.0 - p.ke[2] / p.ke[0];
  std::printf("; removed per cycle %.5f (analytic %.5f)\n", removed, 1.0 - q * q);
  EXPECT_NEAR(removed, 1.0 - q * q, 0.01 * (1.0 - q * q));
  // period from crossing to crossing two half cycles later
  const double T = std::numbers::pi / p.omega *
                   (1.0 / std::sqrt(1.0 + alpha) + 1.0 / std::sqrt(1.0 - alpha));
  const double Tm = p.t[2] - p.t[0];
  std::printf("  period %.6e s (analytic %.6e s, undamped %.6e s)\n", Tm, T,
              2.0 * std::numbers::pi / p.omega);
  EXPECT_NEAR(Tm, T, 0.005 * T + 8.0 * p.dt);
}

}  // namespace

TEST(LocalDamping, EnergyLossPerHalfCycleAlpha0p1) { check_alpha(0.1); }
TEST(LocalDamping, EnergyLossPerHalfCycleAlpha0p3) { check_alpha(0.3); }
TEST(LocalDamping, EnergyLossPerHalfCycleAlpha0p7) { check_alpha(0.7); }

TEST(LocalDamping, SmallAlphaMatchesCriticalRatioAlphaOverPi) {
  // PFC's equivalence: a viscous oscillator with damping ratio zeta = alpha / pi loses the
  // energy fraction 1 - exp(-4 pi zeta) = 1 - exp(-4 alpha) per cycle; for small alpha this
  // agrees with 1 - q^2 to O(alpha^3).
  const double alpha = 0.02;
  const Peaks p = oscillate(alpha, 6);
  ASSERT_TRUE(p.stayed_in_contact);
  ASSERT_GE(p.ke.size(), 4u);
  const double removed = 1.0 - p.ke[3] / p.ke[1];
  const double zeta = alpha / std::numbers::pi;
  const double viscous = 1.0 - std::exp(-4.0 * std::numbers::pi * zeta);
  std::printf("  alpha %.2f: removed per cycle %.6f, viscous zeta = alpha/pi gives %.6f\n", alpha,
              removed, viscous);
  EXPECT_NEAR(removed, viscous, 0.02 * viscous);
}

TEST(LocalDamping, NoDampingNoLoss) {
  const Peaks p = oscillate(0.0, 6);
  ASSERT_TRUE(p.stayed_in_contact);
  ASSERT_GE(p.ke.size(), 5u);
  for (std::size_t k = 0; k < 5; ++k) EXPECT_NEAR(p.ke[k], p.ke0, 1e-3 * p.ke0);
}
