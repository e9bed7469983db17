// The Coulomb cap |Fs| <= mu Fn holds on every contact at every step, mu = min of the two
// bodies' friction (ball-ball) or of the ball's and the wall's (ball-wall).  The system: a
// granular column of disks of mixed sizes and frictions settles under gravity in a box whose
// floor is then dragged sideways under it, so that many contacts slide (the test also checks
// that the cap is actually reached, else it could not fail).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

void build_column(World& w) {
  const double rmax = 1.0e-3, width = 14e-3;
  // floor (group 0, dragged), fixed side walls; the floor is long enough to stay under the box
  w.add_wall(wall(-0.05, 0.0, 0.05, 0.0, 0.6, 0));
  w.add_wall(wall(-0.5 * width, 0.0, -0.5 * width, 0.05, 0.3));
  w.add_wall(wall(0.5 * width, 0.05, 0.5 * width, 0.0, 0.3));
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> ur(0.7e-3, rmax), umu(0.2, 0.8);
  const int cols = 6, rows = 12;
  for (int row = 0; row < rows; ++row)
    for (int col = 0; col < cols; ++col) {
      const double x = -0.5 * width + rmax * 1.1 + col * 2.2 * rmax;
      const double y = rmax * 1.1 + row * 2.2 * rmax;
      w.add_ball(x + (row % 2) * 0.2e-3, y, ur(rng), material(1e7, umu(rng), 0.7));
    }
}

}  // namespace

TEST(ShearCap, NeverExceededInADraggedColumn) {
  // The cap applies to the normal force the step used, i.e. the overlap at the positions at
  // the start of the step; that Fn is recomputed here from those positions (the records' own
  // fn is checked against the same cap in the ContactRecords test below).
  World::Settings s;
  s.threads = 1;
  World w(s);
  build_column(w);
  long capped_bb = 0, capped_bw = 0, checked = 0;
  double worst = 0;
  for (long k = 0; k < 8000; ++k) {
    if (k == 4000) w.set_group_velocity(0, 0.2, 0.0);  // settle, then drag the floor
    const std::vector<double> x0 = w.x(), y0 = w.y();
    const std::vector<Wall> walls0 = w.walls();
    w.step(1);
    for (const ContactRecord& c : w.contacts()) {
      // (distances as the engine computes them, sqrt(dx^2 + dy^2); the overlap of a grazing
      // contact is a difference of nearly equal numbers, so allow a few ulps of the distance)
      double mu, fn, kn;
      const double ri = w.radius()[c.i];
      if (c.j >= 0) {
        mu = law::pair_friction(w.friction()[c.i], w.friction()[c.j]);
        kn = law::series(w.kn()[c.i], w.kn()[c.j]);
        const double dx = x0[c.j] - x0[c.i], dy = y0[c.j] - y0[c.i];
        fn = law::normal_force(kn, ri + w.radius()[c.j] - std::sqrt(dx * dx + dy * dy));
      } else {
        const Wall& wl = walls0[-c.j - 1];
        mu = law::pair_friction(w.friction()[c.i], wl.mu);
        kn = law::series(w.kn()[c.i], wl.kn);
        double cx, cy;
        law::closest_on_segment(wl.ax, wl.ay, wl.bx, wl.by, x0[c.i], y0[c.i], cx, cy);
        const double dx = x0[c.i] - cx, dy = y0[c.i] - cy;
        fn = law::normal_force(kn, ri - std::sqrt(dx * dx + dy * dy));
      }
      const double cap = mu * fn;
      ASSERT_LE(std::fabs(c.fs), cap * (1.0 + 1e-12) + mu * kn * 8.0 * 2.2e-19)
          << "step " << k << " contact " << c.i << "-" << c.j << " Fn " << fn << " mu " << mu;
      if (cap > 0) worst = std::max(worst, std::fabs(c.fs) / cap);
      if (cap > 0 && std::fabs(c.fs) >= cap * (1.0 - 1e-9)) ++(c.j >= 0 ? capped_bb : capped_bw);
      ++checked;
    }
  }
  std::printf("  %ld contact checks; at the cap: %ld ball-ball, %ld ball-wall; max |Fs|/(mu Fn) = %.15f\n",
              checked, capped_bb, capped_bw, worst);
  EXPECT_GT(capped_bb, 100);  // the cap is really reached: the test can fail
  EXPECT_GT(capped_bw, 100);
}

// The contact records describe the forces that acted in the last step: for every ball, the
// sum of its records' forces (F = fn n + fs t on body j, minus that on i; on the ball for a
// wall) plus its weight is its unbalanced force force_x(), force_y().  Tolerance: the record's
// normal may be evaluated at the positions after the step (x_{n+1} = x_n + v dt) instead of
// the ones the force was computed at, which turns it by at most |v_j - v_i| dt / d; so each
// contact may contribute |F| |v_j - v_i| dt / d (twice that, for safety) besides round-off.
// Records whose magnitudes or set of contacts differ from the step's (fn from the new overlap,
// say) break this, as they break the Coulomb cap above.
TEST(ContactRecords, ObeyCoulombAndSumToTheUnbalancedForce) {
  // Regression test: the records come from the forces the step used.
  World::Settings s;
  s.threads = 1;
  World w(s);
  build_column(w);
  const double g = w.settings().g_level * w.settings().g0;
  double worst = 0;
  for (long k = 0; k < 6000; ++k) {
    if (k == 3000) w.set_group_velocity(0, 0.2, 0.0);
    const double h = w.dt();
    w.step(1);
    const std::size_t n = w.size();
    std::vector<double> fx(n, 0.0), fy(n, 0.0), tol(n, 0.0);
    for (const ContactRecord& c : w.contacts()) {
      const double mu = c.j >= 0 ? law::pair_friction(w.friction()[c.i], w.friction()[c.j])
                                 : law::pair_friction(w.friction()[c.i], w.walls()[-c.j - 1].mu);
      ASSERT_LE(std::fabs(c.fs), mu * c.fn * (1.0 + 1e-12))
          << "step " << k << " contact " << c.i << "-" << c.j;
      const double Fx = c.fn * c.nx - c.fs * c.ny, Fy = c.fn * c.ny + c.fs * c.nx;
      const double F = std::hypot(c.fn, c.fs);
      if (c.j >= 0) {
        fx[c.j] += Fx, fy[c.j] += Fy;
        fx[c.i] -= Fx, fy[c.i] -= Fy;
        const double dv = std::hypot(w.vx()[c.j] - w.vx()[c.i], w.vy()[c.j] - w.vy()[c.i]);
        const double turn = 2.0 * F * dv * h / std::hypot(c.lx, c.ly);
        tol[c.i] += turn;
        tol[c.j] += turn;
      } else {
        fx[c.i] += Fx, fy[c.i] += Fy;
        const Wall& wl = w.walls()[-c.j - 1];
        double gvx = 0, gvy = 0;
        if (wl.group == 0) gvx = k >= 3000 ? 0.2 : 0.0;
        const double dv = std::hypot(w.vx()[c.i] - gvx, w.vy()[c.i] - gvy);
        tol[c.i] += 2.0 * F * dv * h / std::hypot(c.lx, c.ly);
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      fy[i] -= w.mass()[i] * g;
      const double err = std::hypot(fx[i] - w.force_x()[i], fy[i] - w.force_y()[i]);
      const double allowed = tol[i] + 1e-12 * (w.mass()[i] * g + tol[i]) + 1e-12;
      worst = std::max(worst, err / allowed);
      ASSERT_LE(err, allowed) << "ball " << i << " step " << k << ": records give (" << fx[i]
                              << ", " << fy[i] << "), force_x/y (" << w.force_x()[i] << ", "
                              << w.force_y()[i] << ")";
    }
  }
  std::printf("  worst |sum of records + weight - unbalanced force| / allowance = %.3f\n", worst);
}
