// Renumbering the balls (World::reorder, World::spatial_order): every ball keeps its state,
// its identity and its contacts' shear history; only the order in which each ball sums its
// forces changes, so the renumbered world follows the same physics up to rounding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <utility>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

// A frictional pile that has settled under gravity and is sheared by a tilted floor, so that
// its contacts carry shear forces well away from zero.
World sheared_pile(int threads) {
  World::Settings s;
  s.g_level = 1.0;
  s.threads = threads;
  s.serial_below = 0;
  World w(s);
  const double r = 1e-3;
  const int cols = 30, rows = 12;
  const double width = 2.0 * r * (cols + 1);
  w.add_wall(wall(0.0, 0.0, width, 0.002, 0.5));
  w.add_wall(wall(width, 0.0, width, 1.0, 0.5));
  w.add_wall(wall(0.0, 1.0, 0.0, 0.0, 0.5));
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      // two sizes, so that the pile is not a perfect crystal
      const double ri = ((i + j) % 3 == 0) ? 0.8 * r : 0.999 * r;
      w.add_ball(r * (2.0 * i + 1.0 + (j % 2)), 0.003 + r * (1.0 + 1.7320508075688772 * j), ri,
                 material(1e7, 0.5, 0.7));
    }
  w.step(4000);
  return w;
}

// The ball-ball contacts by the persistent ids of their balls: (smaller id, larger id) ->
// (normal force, shear force).
std::map<std::pair<long, long>, std::pair<double, double>> contacts_by_id(const World& w) {
  std::map<std::pair<long, long>, std::pair<double, double>> out;
  for (const ContactRecord& c : w.contacts()) {
    if (c.j < 0) continue;
    const long a = w.id()[static_cast<std::size_t>(c.i)], b = w.id()[static_cast<std::size_t>(c.j)];
    // (swapping the ends reverses the normal, the tangent and the force on j: the scalar
    // shear force along the tangent is the same from either end)
    out[{std::min(a, b), std::max(a, b)}] = {c.fn, c.fs};
  }
  return out;
}

}  // namespace

TEST(Reorder, SpatialOrderIsRowsOfCellsFromTheBottomLeftToRight) {
  World w;
  const BallMaterial m = material(1e7, 0.5, 0.7);
  // 2 mm cells (the largest diameter), positions clear of the cells' edges
  w.add_ball(0.011, 0.0005, 1e-3, m);    // row 0, column 5
  w.add_ball(0.000, 0.0000, 1e-3, m);    // row 0, column 0 (the origin of the cells)
  w.add_ball(0.0056, 0.0111, 1e-3, m);   // row 5, column 2
  w.add_ball(0.0051, 0.0005, 1e-3, m);   // row 0, column 2
  w.add_ball(0.0003, 0.0111, 1e-3, m);   // row 5, column 0
  w.add_ball(0.0001, 0.0001, 1e-3, m);   // row 0, column 0: ties keep the index order
  w.add_ball(0.0001, 0.0025, 1e-3, m);   // row 1, column 0
  EXPECT_EQ(w.spatial_order(), (std::vector<std::size_t>{1, 5, 3, 0, 6, 4, 2}));
  // 5 mm cells: balls 1, 5 and 6 share a cell; 3 and 2 are in column 1, 0 in column 2
  EXPECT_EQ(w.spatial_order(0.005), (std::vector<std::size_t>{1, 5, 6, 3, 0, 4, 2}));
}

TEST(Reorder, EveryBallKeepsItsStateAndIdentity) {
  World w = sheared_pile(1);
  World v = w;
  std::vector<std::size_t> order(w.size());
  std::iota(order.rbegin(), order.rend(), std::size_t{0});  // reversed
  v.reorder(order);
  ASSERT_EQ(v.size(), w.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::size_t i = order[k];
    EXPECT_EQ(v.id()[k], w.id()[i]);
    EXPECT_EQ(v.x()[k], w.x()[i]);
    EXPECT_EQ(v.y()[k], w.y()[i]);
    EXPECT_EQ(v.theta()[k], w.theta()[i]);
    EXPECT_EQ(v.vx()[k], w.vx()[i]);
    EXPECT_EQ(v.spin()[k], w.spin()[i]);
    EXPECT_EQ(v.radius()[k], w.radius()[i]);
    EXPECT_EQ(v.mass()[k], w.mass()[i]);
    EXPECT_EQ(v.kn()[k], w.kn()[i]);
    EXPECT_EQ(v.friction()[k], w.friction()[i]);
    EXPECT_EQ(v.tag()[k], w.tag()[i]);
  }
}

TEST(Reorder, ContactHistorySurvivesAndThePhysicsIsTheSameUpToRounding) {
  World w = sheared_pile(1);
  World v = w;
  std::vector<std::size_t> order(w.size());
  std::iota(order.rbegin(), order.rend(), std::size_t{0});
  v.reorder(order);
  w.step(1);
  v.step(1);
  const auto a = contacts_by_id(w), b = contacts_by_id(v);
  ASSERT_GT(a.size(), 250u);
  ASSERT_EQ(a.size(), b.size());
  double max_fs = 0;
  for (const auto& [key, f] : a) {
    ASSERT_TRUE(b.count(key)) << key.first << "-" << key.second;
    const auto g = b.at(key);
    max_fs = std::max(max_fs, std::fabs(f.second));
    // a lost history would restart the shear force from one step's increment
    EXPECT_NEAR(g.first, f.first, 1e-9 * (1.0 + std::fabs(f.first)));
    EXPECT_NEAR(g.second, f.second, 1e-9 * (1.0 + std::fabs(f.first)));
  }
  EXPECT_GT(max_fs, 1e-3) << "the pile must carry shear forces for the test to mean anything";
  // a few hundred steps later the two are still the same pile (rounding only)
  w.step(300);
  v.step(300);
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_NEAR(v.x()[k], w.x()[order[k]], 1e-9);
    EXPECT_NEAR(v.y()[k], w.y()[order[k]], 1e-9);
  }
}

TEST(Reorder, LeavingBallsOutRemovesThemLikeRemoveBalls) {
  World w = sheared_pile(1);
  World v = w;
  std::vector<char> cut(w.size(), 0);
  std::vector<std::size_t> keep;
  for (std::size_t i = 0; i < w.size(); ++i) {
    cut[i] = w.y()[i] > 0.012;
    if (!cut[i]) keep.push_back(i);
  }
  ASSERT_LT(keep.size(), w.size());
  w.remove_balls(cut);
  v.reorder(keep);
  EXPECT_EQ(w.state_hash(), v.state_hash());
  w.step(200);
  v.step(200);
  EXPECT_EQ(w.state_hash(), v.state_hash());
}

TEST(Reorder, RenumberedWorldIsBitIdenticalOverThreads) {
  World w1 = sheared_pile(1);
  w1.reorder(w1.spatial_order());
  World w2 = w1;
  w2.set_threads(2);
  w2.set_adaptive_threads(false);
  w1.step(500);
  w2.step(500);
  EXPECT_EQ(w1.state_hash(), w2.state_hash());
}

TEST(Reorder, RefusesABallListedTwiceOrOutOfRange) {
  World w = sheared_pile(1);
  std::vector<std::size_t> twice = {0, 1, 1};
  EXPECT_THROW(w.reorder(twice), std::invalid_argument);
  std::vector<std::size_t> out = {0, w.size()};
  EXPECT_THROW(w.reorder(out), std::invalid_argument);
}
