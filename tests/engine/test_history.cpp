// Contact history (the incremental shear force) survives neighbour-list rebuilds.
//
// (1) Static: a pyramid of three disks on a frictional floor, settled with damping.  The top
//     disk wedges the two bottom ones apart and floor friction holds them, so the floor
//     contacts carry a static shear force F != 0 (statics: |F| = the horizontal push of the
//     top disk).  Adding a far-away ball forces a rebuild on the next step; the state is
//     static, so the shear force after that step must still be F (if the history were lost it
//     would restart from ~0).
// (2) Dynamic: two identical worlds, one of which is forced to rebuild its lists at a chosen
//     step (by adding a far-away ball that the other world had from the start): since the
//     rebuild must not change any contact's history, both worlds must stay bit-identical.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;
using scarp::testing::wall_contact;

namespace {

void build_pyramid(World& w, double mu) {
  const double r = 1e-3;
  w.add_wall(wall(-0.02, 0.0, 0.02, 0.0, mu));
  w.add_ball(-r, r, r, material(1e7, mu, 0.7));
  w.add_ball(r, r, r, material(1e7, mu, 0.7));
  w.add_ball(0.0, r + std::sqrt(3.0) * r, r, material(1e7, mu, 0.7));
}

}  // namespace

TEST(History, StaticShearForceKeptAcrossRebuild) {
  World::Settings s;
  s.threads = 1;
  World w(s);
  build_pyramid(w, 0.5);
  long steps = 0;
  do {
    w.step(200);
    steps += 200;
  } while (w.diagnostics().unbalanced_ratio > 1e-9 && steps < 200000);
  ASSERT_LT(w.diagnostics().unbalanced_ratio, 1e-9);
  const auto before = w.contacts();
  const ContactRecord* c0 = wall_contact(before, 0, 0);
  const ContactRecord* c1 = wall_contact(before, 1, 0);
  ASSERT_NE(c0, nullptr);
  ASSERT_NE(c1, nullptr);
  // statics of the symmetric pyramid: each floor contact's friction balances the horizontal
  // component of the top disk's push on that bottom disk, and the two are opposite
  double push = 0, top_fs_sum = 0;
  for (const auto& c : before)
    if (c.j == 2) {
      push += std::fabs(c.fn * c.nx - c.fs * c.ny);
      top_fs_sum += c.fs;
    }
  push *= 0.5;
  std::printf("  settled in %ld steps: floor shear %.9e / %.9e N, top-disk horizontal push %.9e N\n",
              steps, c0->fs, c1->fs, push);
  ASSERT_GT(std::fabs(c0->fs), 1e-3 * c0->fn);  // a real static shear force
  EXPECT_NEAR(std::fabs(c0->fs), push, 1e-6 * push);
  EXPECT_NEAR(c0->fs, -c1->fs, 1e-6 * std::fabs(c0->fs));
  const double fs0 = c0->fs, fs1 = c1->fs;
  std::vector<double> bb_fs;
  for (const auto& c : before)
    if (c.j >= 0) bb_fs.push_back(c.fs);

  const long rebuilds = w.rebuild_count();
  w.add_ball(0.5, 0.5, 1e-3, material(1e7, 0.5, 0.7));  // far away: forces a rebuild
  w.step(1);
  EXPECT_EQ(w.rebuild_count(), rebuilds + 1);
  const auto after = w.contacts();
  const ContactRecord* a0 = wall_contact(after, 0, 0);
  const ContactRecord* a1 = wall_contact(after, 1, 0);
  ASSERT_NE(a0, nullptr);
  ASSERT_NE(a1, nullptr);
  EXPECT_NEAR(a0->fs, fs0, 1e-9 * std::fabs(fs0));
  EXPECT_NEAR(a1->fs, fs1, 1e-9 * std::fabs(fs1));
  std::vector<double> bb_after;
  for (const auto& c : after)
    if (c.j >= 0) bb_after.push_back(c.fs);
  ASSERT_EQ(bb_after.size(), bb_fs.size());
  for (std::size_t k = 0; k < bb_fs.size(); ++k)
    EXPECT_NEAR(bb_after[k], bb_fs[k], 1e-9 * std::fabs(fs0) + 1e-9 * std::fabs(bb_fs[k]));
  // and the pyramid stays put (the far ball falls freely: leave it out)
  w.step(2000);
  for (std::size_t i = 0; i < 3; ++i)
    EXPECT_LT(std::hypot(w.force_x()[i], w.force_y()[i]), 1e-6 * std::fabs(fs0)) << "ball " << i;
}

TEST(History, ForcedRebuildLeavesDynamicsBitIdentical) {
  // A disk dragged by a moving frictional floor under a fixed block of other disks: shear
  // forces build and slide; rebuilding the lists at any moment must change nothing.
  const auto build = [](World& w, bool far_ball_now) { scarp::testing::dragged_column(w, far_ball_now); };
  World::Settings s;
  s.threads = 1;
  s.fixed_dt = 1e-5;  // the automatic step must not differ between the two worlds
  World a(s), b(s);
  build(a, true);
  build(b, false);
  a.step(2000);  // settle
  b.step(2000);
  a.set_group_velocity(0, 0.05, 0.0);
  b.set_group_velocity(0, 0.05, 0.0);
  a.step(300);
  b.step(300);
  long sheared = 0;
  for (const auto& c : b.contacts()) sheared += std::fabs(c.fs) > 1e-3 * c.fn ? 1 : 0;
  ASSERT_GT(sheared, 3);
  const long rb = b.rebuild_count();
  b.add_ball(0.5, 0.5, 1e-3, material(1e7, 0.5, 0.7));
  for (int k = 0; k < 500; ++k) {
    a.step(1);
    b.step(1);
    if (k == 0) {
      EXPECT_GT(b.rebuild_count(), rb);
    }
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {  // the far ball falls freely
      ASSERT_EQ(a.x()[i], b.x()[i]) << "ball " << i << " step " << k;
      ASSERT_EQ(a.y()[i], b.y()[i]) << "ball " << i << " step " << k;
      ASSERT_EQ(a.vx()[i], b.vx()[i]) << "ball " << i << " step " << k;
      ASSERT_EQ(a.spin()[i], b.spin()[i]) << "ball " << i << " step " << k;
    }
  }
  EXPECT_GT(a.rebuild_count(), 2);
  const auto ca = a.contacts(), cb = b.contacts();
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].fs, cb[k].fs);
    EXPECT_EQ(ca[k].fn, cb[k].fn);
  }
}
