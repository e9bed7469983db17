// A vertical stack of equal disks on a floor wall, gravity on, local damping 0.7, settled to
// static equilibrium.  Analytic answer (statics of a column): the contact below disk k carries
// the weight of disk k and of every disk above it, sum_{j >= k} m_j g, along the vertical, with
// no shear.  The densities differ from disk to disk so that each contact has its own answer.
//
// Settling criterion: the error of the force below disk k is the sum of the net forces on the
// disks from k up, so it is at most n * mean |net force| = n * ratio * mean |contact force|;
// settling to ratio < 1e-4 first (the brief's criterion) and then on to ratio < 1e-10 makes
// that bound far below the 1e-6 relative tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

TEST(Stack, ContactForcesEqualWeightAbove) {
  const int n = 8;
  const double r = 1e-3, kn = 1e7, g = kStandardGravity;
  World::Settings s;
  s.threads = 1;
  World w(s);
  w.add_wall(wall(-0.01, 0.0, 0.01, 0.0, 0.5));
  for (int k = 0; k < n; ++k)
    w.add_ball(0.0, r + 2.0 * r * k, r, material(kn, 0.5, 0.7, 1000.0 + 350.0 * k));
  w.step(100);  // the diagnostics describe the last step: take some first
  long steps = 100;
  const long max_steps = 400000;
  while (w.diagnostics().unbalanced_ratio >= 1e-4 && steps < max_steps) {
    w.step(100);
    steps += 100;
  }
  std::printf("  ratio < 1e-4 after %ld steps\n", steps);
  ASSERT_LT(w.diagnostics().unbalanced_ratio, 1e-4);
  while (w.diagnostics().unbalanced_ratio >= 1e-10 && steps < max_steps) {
    w.step(100);
    steps += 100;
  }
  const Diagnostics d = w.diagnostics();
  std::printf("  ratio %.2e after %ld steps; %zu ball-ball + %zu ball-wall contacts\n",
              d.unbalanced_ratio, steps, d.contacts_ball_ball, d.contacts_ball_wall);
  ASSERT_LT(d.unbalanced_ratio, 1e-10);
  ASSERT_EQ(d.contacts_ball_ball, static_cast<std::size_t>(n - 1));
  ASSERT_EQ(d.contacts_ball_wall, 1u);

  std::vector<double> weight_above(n + 1, 0.0);  // weight of disks k..n-1
  for (int k = n - 1; k >= 0; --k) weight_above[k] = weight_above[k + 1] + w.mass()[k] * g;
  std::vector<int> seen(n, 0);
  double worst = 0;
  for (const ContactRecord& c : w.contacts()) {
    int below = -1;  // the disk the contact supports
    if (c.j < 0) {
      ASSERT_EQ(c.i, 0);  // only the bottom disk touches the floor
      below = 0;
      EXPECT_NEAR(c.ny, 1.0, 1e-12);  // from the wall up to the ball
    } else {
      ASSERT_EQ(c.j, c.i + 1);  // only neighbours touch
      below = c.j;
      EXPECT_NEAR(c.ny, 1.0, 1e-12);  // from i (lower) to j (upper)
    }
    ++seen[below];
    const double expected = weight_above[below];
    worst = std::max(worst, std::fabs(c.fn / expected - 1.0));
    EXPECT_NEAR(c.fn, expected, 1e-6 * expected) << "contact below disk " << below;
    EXPECT_NEAR(c.fs, 0.0, 1e-9 * expected);
    EXPECT_NEAR(c.nx, 0.0, 1e-12);
  }
  for (int k = 0; k < n; ++k) EXPECT_EQ(seen[k], 1) << "disk " << k;
  std::printf("  worst |Fn / weight above - 1| = %.2e (floor carries %.6e N)\n", worst,
              weight_above[0]);
  // The overlaps are the static ones, weight / Kn: the top of the stack sits where statics says.
  double top = r;
  for (int k = 0; k < n; ++k) {
    const double kc = k == 0 ? law::series(kn, 6.0e12) : law::series(kn, kn);
    top += (k == 0 ? 0.0 : 2.0 * r) - weight_above[k] / kc;
  }
  EXPECT_NEAR(w.y()[n - 1], top, 1e-6 * weight_above[0] / kn);
}
