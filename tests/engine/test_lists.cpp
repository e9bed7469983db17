// The neighbour list against its oracle: every pair of balls closer than r_i + r_j + skin,
// found by brute force over all pairs with the same arithmetic.  The engine exposes the
// candidate count (pair_capacity: each pair once), so the clouds here do not move during
// their first step (no gravity, at rest, no ball touching another or a wall): the list of that
// step is built at the positions the oracle reads.  The clouds mix dense clusters, pairs
// placed a hair inside and outside the cut-off, and balls scattered far away (which coarsen
// the cell grid), on one thread and on two lanes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

struct Disk { double x, y, r; };

constexpr double kSkin = 0.5e-3;

bool overlaps(const std::vector<Disk>& d, const Disk& c) {
  for (const Disk& e : d) {
    const double dx = e.x - c.x, dy = e.y - c.y, s = e.r + c.r;
    if (dx * dx + dy * dy <= s * s * (1.0 + 1e-9)) return true;
  }
  return false;
}

// Disks of 0.4-1.6 mm in a 60 x 40 mm box by rejection, then pairs at the cut-off's edge,
// then (when `scattered`) a few balls metres away.
std::vector<Disk> cloud(unsigned seed, bool scattered) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.002, 0.058), uy(0.002, 0.038), ur(0.4e-3, 1.6e-3);
  std::vector<Disk> d;
  for (int tries = 0; tries < 20000 && d.size() < 700; ++tries) {
    const Disk c{ux(rng), uy(rng), ur(rng)};
    if (!overlaps(d, c)) d.push_back(c);
  }
  // a hair inside and outside r_i + r_j + skin, in the four directions
  for (int k = 0; k < 40; ++k) {
    const double r1 = ur(rng), r2 = ur(rng), ang = 0.157 * k;
    const double eps = (k % 2 ? 1.0 : -1.0) * 1e-12;
    const double dist = (r1 + r2 + kSkin) * (1.0 + eps);
    const Disk a{0.07 + 0.004 * (k % 8), 0.005 + 0.008 * (k / 8), r1};
    const Disk b{a.x + dist * std::cos(ang), a.y + dist * std::sin(ang), r2};
    if (!overlaps(d, a) && !overlaps(d, b)) d.push_back(a), d.push_back(b);
  }
  if (scattered)
    for (int k = 0; k < 5; ++k) d.push_back(Disk{3.0 + 1.5 * k, 2.0 * k, 1e-3});
  return d;
}

std::size_t oracle_pairs(const std::vector<Disk>& d) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      const double dx = d[j].x - d[i].x, dy = d[j].y - d[i].y, cut = d[i].r + d[j].r + kSkin;
      if (dx * dx + dy * dy < cut * cut) ++n;
    }
  return n;
}

std::size_t engine_pairs(const std::vector<Disk>& d, int threads) {
  World::Settings s;
  s.g_level = 0.0;
  s.skin = kSkin;
  s.threads = threads;
  s.serial_below = 0;
  s.fixed_dt = 1e-6;
  World w(s);
  // walls well clear of every ball: the ball-wall search runs, and touches nothing
  w.add_wall(wall(-0.01, -0.01, 0.2, -0.01, 0.5));
  w.add_wall(wall(-0.01, 0.2, -0.01, -0.01, 0.5));
  for (const Disk& e : d) w.add_ball(e.x, e.y, e.r, material(1e7, 0.5, 0.7));
  w.step(1);
  for (std::size_t i = 0; i < d.size(); ++i) {  // nothing moved: the list saw these positions
    EXPECT_EQ(w.x()[i], d[i].x);
    EXPECT_EQ(w.y()[i], d[i].y);
  }
  return w.pair_capacity();
}

}  // namespace

TEST(NeighbourList, HoldsEveryPairWithinTheCutOffAndNoOther) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const std::vector<Disk> d = cloud(seed, false);
    const std::size_t want = oracle_pairs(d);
    ASSERT_GT(want, 300u);  // dense enough to mean something
    EXPECT_EQ(engine_pairs(d, 1), want) << "seed " << seed;
    EXPECT_EQ(engine_pairs(d, 2), want) << "seed " << seed << ", two lanes";
  }
}

TEST(NeighbourList, ScatteredBallsCoarsenTheGridButLoseNoPair) {
  const std::vector<Disk> d = cloud(4, true);
  const std::size_t want = oracle_pairs(d);
  EXPECT_EQ(engine_pairs(d, 1), want);
  EXPECT_EQ(engine_pairs(d, 2), want);
}
