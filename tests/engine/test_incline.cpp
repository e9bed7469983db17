// A disk on a frictional incline (a long wall segment at angle theta), gravity on, no damping;
// and a disk rolling on a flat floor.
//
// Analytic answers for a solid disk (I = m r^2 / 2) released from rest on a plane inclined at
// theta with Coulomb friction mu (friction at the wall contact is min(ball mu, wall mu): both
// are set to mu):
//  (a) tan(theta) < 3 mu: it rolls without slipping.  Rolling needs a friction force
//      F = m g sin(theta) / 3 <= mu m g cos(theta), i.e. tan(theta) <= 3 mu; then the centre
//      accelerates at a = (2/3) g sin(theta) and the spin at -a / r, and the contact point
//      does not move (slip ~ 0).
//  (b) tan(theta) > 3 mu: it slides and spins: friction is mu m g cos(theta), so
//      a = g (sin(theta) - mu cos(theta)) and |spin acceleration| = mu m g cos(theta) r / I
//      = 2 mu g cos(theta) / r, and the slip speed grows at g (sin(theta) - 3 mu cos(theta)).
//  (c) mu = 0: a = g sin(theta), no spin at all.
// The disk starts at the static overlap m g cos(theta) / Kn, so the normal force is
// m g cos(theta) from the first step (no normal oscillation, none to damp).  The engine's
// contact point sits in the middle of the overlap, lever arm r - overlap / 2, which changes
// these answers by overlap / (2 r) ~ 1e-6: negligible here.
//
// In (a) the shear spring starts at zero force and oscillates (undamped) about the steady
// rolling force, at omega_t = sqrt(Ks (1/m + r^2/I)); fitting a straight line to v(t) over
// many such periods averages it out: the relative error of the fitted acceleration is of order
// 1 / (omega_t T_run) ~ 1e-3 or less, well within the 1 % asked for.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::slope;
using scarp::testing::wall;
using scarp::testing::wall_contact;

namespace {

// 1 % was asked for; the fitting error estimated above is <~ 1e-3 (measured: ~2e-6), so the
// tests use 0.2 % to keep the power to catch a small error in a lever arm or a stiffness.
constexpr double kAccelTol = 2e-3;

struct InclineRun {
  double accel = 0, spin_accel = 0;   // fitted, along the downhill direction; spin (rad/s^2)
  double max_slip_speed = 0;          // max |contact-point velocity| along the incline
  double slip_distance = 0;           // integral of the contact-point velocity
  double v_end = 0, w_end = 0, max_abs_spin = 0;
  double max_fs_over_cap = 0, min_fs_over_cap_late = 1e300;
  double fn_rel_dev = 0;              // max |Fn / (m g cos theta) - 1|
  double fn = 0, ks = 0, omega_t = 0, fs_roll = 0;
  bool always_in_contact = true;
};

InclineRun run_incline(double theta_deg, double mu, long steps) {
  const double th = theta_deg * std::numbers::pi / 180.0;
  const double r = 1e-3, kn = 1e7, g = kStandardGravity;
  World::Settings s;
  s.g_level = 1.0;
  s.threads = 1;
  World w(s);
  const double L = 1.0;
  // downhill d = (cos, -sin), outward normal n = (sin, cos)
  const double dx = std::cos(th), dy = -std::sin(th), nx = std::sin(th), ny = std::cos(th);
  const Wall wl = wall(0.0, 0.0, L * dx, L * dy, mu);
  w.add_wall(wl);
  const BallMaterial mat = material(kn, mu, 0.0);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double Kn = law::series(kn, wl.kn);
  const double ov = m * g * std::cos(th) / Kn;
  const double s0 = 0.01;
  w.add_ball(s0 * dx + (r - ov) * nx, s0 * dy + (r - ov) * ny, r, mat);
  InclineRun out;
  out.fn = m * g * std::cos(th);
  out.ks = law::series(mat.ks, wl.ks);
  out.omega_t = std::sqrt(out.ks * (1.0 / m + r * r / (0.5 * m * r * r)));
  out.fs_roll = m * g * std::sin(th) / 3.0;
  const double arm = r - 0.5 * ov;
  std::vector<double> t, v, om;
  for (long k = 0; k < steps; ++k) {
    const double h = w.dt();
    w.step(1);
    const double vs = w.vx()[0] * dx + w.vy()[0] * dy;  // downhill speed
    const double wz = w.spin()[0];
    // contact-point velocity: v_c = v + w z x (-arm n) = (vs + w arm) d
    const double slip = vs + wz * arm;
    out.max_slip_speed = std::max(out.max_slip_speed, std::fabs(slip));
    out.slip_distance += slip * h;
    out.max_abs_spin = std::max(out.max_abs_spin, std::fabs(wz));
    const auto cs = w.contacts();
    const ContactRecord* c = wall_contact(cs, 0, 0);
    if (!c) {
      out.always_in_contact = false;
      continue;
    }
    out.fn_rel_dev = std::max(out.fn_rel_dev, std::fabs(c->fn / out.fn - 1.0));
    if (mu > 0) {
      const double ratio = std::fabs(c->fs) / (mu * c->fn);
      out.max_fs_over_cap = std::max(out.max_fs_over_cap, ratio);
      if (k > steps / 2) out.min_fs_over_cap_late = std::min(out.min_fs_over_cap_late, ratio);
    }
    if (k >= steps / 4) {  // fit after the start-up transient
      t.push_back(w.time() - 0.5 * h);  // velocities live at half steps
      v.push_back(vs);
      om.push_back(wz);
    }
  }
  out.accel = slope(t, v);
  out.spin_accel = slope(t, om);
  out.v_end = v.back();
  out.w_end = om.back();
  return out;
}

}  // namespace

TEST(Incline, RollsWithoutSlipWhenTanBelowThreeMu) {
  const double theta = 20.0, mu = 0.5;  // tan 20 = 0.364 < 3 mu = 1.5 (and < 1.5 mu, so the
                                        // start-up overshoot of the shear spring cannot slip)
  const double th = theta * std::numbers::pi / 180.0, g = kStandardGravity, r = 1e-3;
  ASSERT_LT(std::tan(th), 1.5 * mu);
  const InclineRun o = run_incline(theta, mu, 6000);
  const double a = 2.0 / 3.0 * g * std::sin(th);
  std::printf("  rolling: a = %.6f m/s^2 (analytic %.6f, rel %.2e), spin acc %.3f (analytic %.3f)\n",
              o.accel, a, o.accel / a - 1.0, o.spin_accel, -a / r);
  std::printf("  max slip speed %.3e m/s (v_end %.4f), slip distance %.3e m, max |Fs|/(mu Fn) %.3f\n",
              o.max_slip_speed, o.v_end, o.slip_distance, o.max_fs_over_cap);
  EXPECT_TRUE(o.always_in_contact);
  EXPECT_NEAR(o.accel, a, kAccelTol * a);
  EXPECT_NEAR(o.spin_accel, -a / r, kAccelTol * a / r);
  // Never at the Coulomb cap: the contact is elastic throughout (no sliding).
  EXPECT_LT(o.max_fs_over_cap, 1.0);
  // Contact point: it only moves by the shear spring's elastic stretch, |Fs| / Ks <= mu Fn / Ks,
  // while the centre travels centimetres; its speed is bounded by the shear oscillation's,
  // ~ Fs_roll omega_t / Ks (allow 3x for the start-up overshoot and sampling).
  EXPECT_LE(std::fabs(o.slip_distance), mu * o.fn / o.ks);
  EXPECT_LE(o.max_slip_speed, 3.0 * o.fs_roll * o.omega_t / o.ks);
  EXPECT_LT(o.max_slip_speed, 1e-3 * o.v_end);
  EXPECT_LT(o.fn_rel_dev, 1e-6);
}

TEST(Incline, SlidesAndSpinsWhenTanAboveThreeMu) {
  const double theta = 30.0, mu = 0.1;  // tan 30 = 0.577 > 3 mu = 0.3
  const double th = theta * std::numbers::pi / 180.0, g = kStandardGravity, r = 1e-3;
  const InclineRun o = run_incline(theta, mu, 6000);
  const double a = g * (std::sin(th) - mu * std::cos(th));
  const double alpha = 2.0 * mu * g * std::cos(th) / r;
  std::printf("  sliding: a = %.6f m/s^2 (analytic %.6f, rel %.2e); spin acc %.4f (analytic %.4f, rel %.2e)\n",
              o.accel, a, o.accel / a - 1.0, o.spin_accel, -alpha, -o.spin_accel / alpha - 1.0);
  std::printf("  slip speed at end %.4f m/s, Fs/(mu Fn) late >= %.12f\n", o.v_end + o.w_end * r,
              o.min_fs_over_cap_late);
  EXPECT_TRUE(o.always_in_contact);
  EXPECT_NEAR(o.accel, a, kAccelTol * a);
  EXPECT_NEAR(o.spin_accel, -alpha, kAccelTol * alpha);  // spins in the rolling sense (clockwise)
  // sliding: the shear force sits at the cap, |Fs| = mu Fn, and never above it
  EXPECT_LE(o.max_fs_over_cap, 1.0 + 1e-12);
  EXPECT_GT(o.min_fs_over_cap_late, 1.0 - 1e-12);
  // the contact point really slides, and faster and faster
  EXPECT_GT(o.v_end + o.w_end * r, 0.5 * o.v_end * (1.0 - 3.0 * mu / std::tan(th)));
  EXPECT_LT(o.fn_rel_dev, 1e-6);
}

TEST(Incline, FrictionlessSlidesWithoutSpin) {
  const double theta = 25.0;
  const double th = theta * std::numbers::pi / 180.0, g = kStandardGravity;
  const InclineRun o = run_incline(theta, 0.0, 6000);
  const double a = g * std::sin(th);
  std::printf("  frictionless: a = %.6f m/s^2 (analytic %.6f, rel %.2e), max |spin| %g\n", o.accel,
              a, o.accel / a - 1.0, o.max_abs_spin);
  EXPECT_TRUE(o.always_in_contact);
  EXPECT_NEAR(o.accel, a, kAccelTol * a);
  EXPECT_EQ(o.max_abs_spin, 0.0);
  EXPECT_LT(o.fn_rel_dev, 1e-6);
}

// A disk rolling without slip on a flat floor (gravity normal to it, so nothing drives it
// along): with no damping it keeps v and w exactly, and no shear force builds.  The engine's
// contact point is mid-overlap, so rolling without slip there means w = -v / (r - ov / 2).
TEST(Incline, RollingOnFlatFloorKeepsRolling) {
  const double r = 1e-3, kn = 1e7, mu = 0.5, v0 = 0.2, g = kStandardGravity;
  World::Settings s;
  s.threads = 1;
  World w(s);
  const Wall fl = wall(-1.0, 0.0, 1.0, 0.0, mu);
  w.add_wall(fl);
  const BallMaterial mat = material(kn, mu, 0.0);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double ov = m * g / law::series(kn, fl.kn);
  w.add_ball(0.0, r - ov, r, mat);
  const double w0 = -v0 / (r - 0.5 * ov);
  w.set_ball_velocity(0, v0, 0.0, w0);
  const double fn = m * g;
  double max_fs = 0;
  const long steps = 10000;  // ~0.2 s: the disk rolls ~4 cm, several list rebuilds
  for (long k = 0; k < steps; ++k) {
    w.step(1);
    const auto cs = w.contacts();
    const ContactRecord* c = wall_contact(cs, 0, 0);
    ASSERT_NE(c, nullptr) << "step " << k;
    max_fs = std::max(max_fs, std::fabs(c->fs));
  }
  std::printf("  after %ld steps: x = %.4f m, v = %.15f (v0 %.15f), w = %.9f (w0 %.9f), max|Fs|/Fn = %.2e, rebuilds %ld\n",
              steps, w.x()[0], w.vx()[0], v0, w.spin()[0], w0, max_fs / fn, w.rebuild_count());
  EXPECT_GT(w.rebuild_count(), 5);
  EXPECT_NEAR(w.vx()[0], v0, 1e-9 * v0);
  EXPECT_NEAR(w.spin()[0], w0, 1e-9 * std::fabs(w0));
  // Round-off only: the floor's closest point (-1 + 2 t) is rounded to ~1e-16 m, which tilts
  // the normal by ~1e-13 rad and feeds the undamped shear spring; it stays at ~1e-9 Fn.  A
  // real slip (e.g. a lever arm of r instead of r - ov/2) would give |Fs| ~ 0.1 Fn here.
  EXPECT_LT(max_fs, 1e-7 * fn);
  EXPECT_NEAR(w.x()[0], v0 * w.time(), 1e-6 * v0 * w.time());
}

// Control for the previous test: the same disk launched with no spin slides; friction
// decelerates it and spins it up until it rolls.  Friction acts at the contact point and the
// normal force balances gravity, so the angular momentum about a point of the contact line,
// L = I w - m arm v (arm = r - ov/2, the engine's lever arm), is conserved: exactly, too, in
// the discrete scheme (the friction impulse changes m v by -Fs h and I w by -arm Fs h).  Hence
// the final rolling speed v = v0 / (1 + I / (m arm^2)) = (2/3) v0.  After sliding stops the
// shear spring rings (undamped) about zero with velocity amplitude mu Fn / (m omega_t) ~ 2e-3
// v, so the final speeds are averaged over many ringing periods.
TEST(Incline, SlidingDiskOnFloorEndsRollingAtTwoThirds) {
  const double r = 1e-3, kn = 1e7, mu = 0.3, v0 = 0.05, g = kStandardGravity;
  World::Settings s;
  s.threads = 1;
  World w(s);
  const Wall fl = wall(-1.0, 0.0, 1.0, 0.0, mu);
  w.add_wall(fl);
  const BallMaterial mat = material(kn, mu, 0.0);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double ov = m * g / law::series(kn, fl.kn);
  w.add_ball(0.0, r - ov, r, mat);
  w.set_ball_velocity(0, v0, 0.0, 0.0);
  const double arm = r - 0.5 * ov, inertia = 0.5 * m * r * r;
  const double L0 = -m * arm * v0;
  // sliding lasts v0 / (3 mu g) = 5.7 ms; run 30 ms, average over the last 15 ms
  const double h = w.dt();
  const long steps = static_cast<long>(0.03 / h);
  double vsum = 0, wsum = 0, max_dL = 0, max_cap = 0;
  long nav = 0;
  bool slid = false;
  for (long k = 0; k < steps; ++k) {
    w.step(1);
    const double L = inertia * w.spin()[0] - m * arm * w.vx()[0];
    max_dL = std::max(max_dL, std::fabs(L - L0));
    const auto cs = w.contacts();
    const ContactRecord* c = wall_contact(cs, 0, 0);
    ASSERT_NE(c, nullptr);
    max_cap = std::max(max_cap, std::fabs(c->fs) / (mu * c->fn));
    if (std::fabs(c->fs) >= mu * c->fn * (1.0 - 1e-12)) slid = true;
    if (k >= steps / 2) {
      vsum += w.vx()[0];
      wsum += w.spin()[0];
      ++nav;
    }
  }
  const double v_roll = v0 / (1.0 + inertia / (m * arm * arm));
  const double v_mean = vsum / static_cast<double>(nav), w_mean = wsum / static_cast<double>(nav);
  std::printf("  mean v = %.7f m/s (analytic %.7f = 2/3 v0), -w arm / v = %.6f, max |dL|/|L0| = %.1e\n",
              v_mean, v_roll, -w_mean * arm / v_mean, max_dL / std::fabs(L0));
  EXPECT_TRUE(slid);
  EXPECT_LE(max_cap, 1.0 + 1e-12);
  EXPECT_LT(max_dL, 1e-9 * std::fabs(L0));
  EXPECT_NEAR(v_mean, v_roll, 1e-3 * v_roll);
  EXPECT_NEAR(-w_mean * arm, v_roll, 1e-3 * v_roll);
}
