// The neighbour lists against their oracle: every pair of balls closer than r_i + r_j + skin,
// and every ball closer than r_i + skin to a wall, found by brute force with the same
// arithmetic.  The clouds here do not move during their first step (no gravity, at rest, no
// ball touching another or a wall), so the lists of that step are built at the positions the
// oracle reads.  They mix dense clusters, pairs exactly at the cut-off (which is not a
// candidate: the test is strict) and a hair inside it, balls within the skin of straight and
// slanted walls and just beyond it, and balls scattered far away (which coarsen the cell
// grid); on one thread and on two lanes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <utility>
#include <vector>

#include "engine/contact_law.h"
#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

struct Disk { double x, y, r; };
using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

constexpr double kSkin = 0.5e-3;

// the walls: a floor, a left end, and a slanted face through the cloud's right part
std::vector<Wall> walls() {
  return {wall(-0.01, -0.002, 0.2, -0.002, 0.5), wall(-0.003, 0.2, -0.003, -0.01, 0.5),
          wall(0.12, 0.0, 0.16, 0.05, 0.5)};
}

double wall_distance(const Wall& w, const Disk& d) {
  double cx, cy;
  law::closest_on_segment(w.ax, w.ay, w.bx, w.by, d.x, d.y, cx, cy);
  return std::hypot(d.x - cx, d.y - cy);
}

bool clear(const std::vector<Disk>& d, const Disk& c) {
  for (const Disk& e : d) {
    const double dx = e.x - c.x, dy = e.y - c.y, s = e.r + c.r;
    if (dx * dx + dy * dy <= s * s * (1.0 + 1e-9)) return false;
  }
  for (const Wall& w : walls())
    if (wall_distance(w, c) <= c.r * (1.0 + 1e-9)) return false;
  return true;
}

std::vector<Disk> cloud(unsigned seed, bool scattered) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(0.0015, 0.058), uy(0.0, 0.038), ur(0.4e-3, 1.6e-3);
  std::vector<Disk> d;
  // pairs at exactly r_i + r_j + skin along x from x = 0 (0 + cut and cut - 0 are exact): the
  // engine's strict test leaves them out, as the oracle's does
  for (int k = 0; k < 6; ++k) {
    const double r1 = ur(rng), r2 = ur(rng), cut = r1 + r2 + kSkin;
    const Disk a{0.0, 0.004 + 0.006 * k, r1}, b{cut, a.y, r2};
    if (clear(d, a) && clear(d, b)) d.push_back(a), d.push_back(b);
  }
  for (int tries = 0; tries < 20000 && d.size() < 700; ++tries) {
    const Disk c{ux(rng), uy(rng), ur(rng)};
    if (clear(d, c)) d.push_back(c);
  }
  // a hair inside and outside the cut-off, in many directions
  for (int k = 0; k < 40; ++k) {
    const double r1 = ur(rng), r2 = ur(rng), ang = 0.157 * k;
    const double eps = (k % 2 ? 1.0 : -1.0) * 1e-12;
    const double dist = (r1 + r2 + kSkin) * (1.0 + eps);
    const Disk a{0.07 + 0.004 * (k % 8), 0.005 + 0.008 * (k / 8), r1};
    const Disk b{a.x + dist * std::cos(ang), a.y + dist * std::sin(ang), r2};
    if (clear(d, a) && clear(d, b)) d.push_back(a), d.push_back(b);
  }
  // along the slanted face, on its free side, from a hair off the surface to beyond the skin
  const double len = std::hypot(0.04, 0.05), nx = 0.05 / len, ny = -0.04 / len;
  for (int k = 0; k < 30; ++k) {
    const double r = ur(rng), s = (k + 0.5) / 30.0;
    const double gap = kSkin * (0.05 + 0.07 * k) * (k % 3 == 0 ? 1.0 + 1e-12 : 1.0);
    const Disk c{0.12 + 0.04 * s + nx * (r + gap), 0.05 * s + ny * (r + gap), r};
    if (clear(d, c)) d.push_back(c);
  }
  if (scattered)
    for (int k = 0; k < 5; ++k) d.push_back(Disk{3.0 + 1.5 * k, 2.0 * k, 1e-3});
  return d;
}

Pairs oracle_pairs(const std::vector<Disk>& d) {
  Pairs out;
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t j = i + 1; j < d.size(); ++j) {
      const double dx = d[j].x - d[i].x, dy = d[j].y - d[i].y, cut = d[i].r + d[j].r + kSkin;
      if (dx * dx + dy * dy < cut * cut) out.emplace_back(i, j);
    }
  return out;
}

Pairs oracle_walls(const std::vector<Disk>& d) {
  Pairs out;
  const std::vector<Wall> w = walls();
  for (std::size_t i = 0; i < d.size(); ++i)
    for (std::size_t k = 0; k < w.size(); ++k) {
      double cx, cy;
      law::closest_on_segment(w[k].ax, w[k].ay, w[k].bx, w[k].by, d[i].x, d[i].y, cx, cy);
      const double dx = d[i].x - cx, dy = d[i].y - cy, cut = d[i].r + kSkin;
      if (dx * dx + dy * dy < cut * cut) out.emplace_back(i, k);
    }
  return out;
}

struct Lists { Pairs pairs, walls; };

Lists engine_lists(const std::vector<Disk>& d, int threads) {
  World::Settings s;
  s.g_level = 0.0;
  s.skin = kSkin;
  s.threads = threads;
  s.serial_below = 0;
  s.fixed_dt = 1e-6;
  World w(s);
  w.set_adaptive_threads(false);
  for (const Wall& x : walls()) w.add_wall(x);
  for (const Disk& e : d) w.add_ball(e.x, e.y, e.r, material(1e7, 0.5, 0.7));
  w.step(1);
  EXPECT_EQ(w.lane_sizes().size(), static_cast<std::size_t>(threads));
  for (std::size_t i = 0; i < d.size(); ++i) {  // nothing moved: the lists saw these positions
    EXPECT_EQ(w.x()[i], d[i].x);
    EXPECT_EQ(w.y()[i], d[i].y);
  }
  Lists l{w.candidate_pairs(), w.wall_candidates()};
  EXPECT_EQ(l.pairs.size(), w.pair_capacity());
  // rows are sorted by j within each ball, and every pair is listed once
  std::sort(l.pairs.begin(), l.pairs.end());
  EXPECT_EQ(std::adjacent_find(l.pairs.begin(), l.pairs.end()), l.pairs.end());
  return l;
}

void expect_oracle(const std::vector<Disk>& d, const char* what) {
  const Pairs want = oracle_pairs(d), want_walls = oracle_walls(d);
  for (const int threads : {1, 2}) {
    const Lists got = engine_lists(d, threads);
    EXPECT_EQ(got.pairs, want) << what << ", " << threads << " thread(s)";
    EXPECT_EQ(got.walls, want_walls) << what << ", " << threads << " thread(s)";
  }
}

}  // namespace

TEST(NeighbourList, HoldsEveryPairAndWallWithinTheCutOffAndNoOther) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    const std::vector<Disk> d = cloud(seed, false);
    ASSERT_GT(oracle_pairs(d).size(), 300u);  // dense enough to mean something
    const Pairs ow = oracle_walls(d);  // the walls have candidates, the slanted face too
    ASSERT_GE(std::count_if(ow.begin(), ow.end(), [](const auto& p) { return p.second == 2; }), 5);
    ASSERT_LT(ow.size(), d.size() / 4);
    expect_oracle(d, seed == 1 ? "seed 1" : seed == 2 ? "seed 2" : "seed 3");
  }
}

TEST(NeighbourList, ScatteredBallsCoarsenTheGridButLoseNoPair) {
  expect_oracle(cloud(4, true), "scattered");
}

// The build writes each candidate pair's friction, min(mu_i, mu_j), with its row; a friction
// set after the build is refreshed at the next step without a build.
TEST(NeighbourList, EveryCandidateCarriesThePairsFriction) {
  const std::vector<Disk> d = cloud(5, false);
  World::Settings s;
  s.g_level = 0.0;
  s.skin = kSkin;
  s.threads = 2;
  s.serial_below = 0;
  s.fixed_dt = 1e-6;
  World w(s);
  std::vector<double> mu;
  for (std::size_t i = 0; i < d.size(); ++i) {
    mu.push_back(0.05 + 0.08 * static_cast<double>((i * 7) % 11));
    w.add_ball(d[i].x, d[i].y, d[i].r, material(1e7, mu.back(), 0.7));
  }
  auto expect_frictions = [&](const char* when) {
    const Pairs p = w.candidate_pairs();
    const std::vector<double> f = w.candidate_frictions();
    ASSERT_EQ(p.size(), f.size());
    ASSERT_GT(p.size(), 300u);
    for (std::size_t k = 0; k < p.size(); ++k)
      ASSERT_EQ(f[k], std::min(mu[p[k].first], mu[p[k].second])) << when << ", pair " << k;
  };
  w.step(1);
  expect_frictions("built");
  for (std::size_t i = 0; i < d.size(); i += 3) w.set_ball_friction(i, mu[i] = 0.9 - mu[i]);
  const long builds = w.rebuild_count();
  w.step(1);
  ASSERT_EQ(w.rebuild_count(), builds);
  expect_frictions("set after the build");
}
