// Determinism: the state after N steps is bit-identical for any number of OpenMP threads and
// from run to run, and a save_state / load_state round trip continues bit-identically.
//
// The system: 2000 disks of the paper's three radii, placed on a jittered grid by a seeded
// std::mt19937_64 (so the pack itself is reproducible on every platform: only the engine's
// arithmetic is under test; the jitter is drawn as raw 64-bit integers, not through the
// implementation-defined std::uniform_real_distribution), dropped into a box with 6e12 N/m
// walls under 40 g (a centrifuge stage; it packs the column in a few hundred steps) and left
// to settle: collisions, sliding contacts and list rebuilds all happen during the runs compared.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <sstream>
#include <string>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::load;
using scarp::testing::material;
using scarp::testing::save;
using scarp::testing::wall;

namespace {

constexpr long kSettle = 1000;  // steps from the grid to a dense, still-moving pack
constexpr int kDisks = 2000;
constexpr long kN = 500;        // steps of each compared run

double unit(std::mt19937_64& rng) {  // [0, 1) from the top 53 bits: exactly reproducible
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

void build_pack(World& w) {
  const double radii[3] = {1.49e-3, 1.05e-3, 0.74e-3};
  const double width = 0.12, spacing = 3.0e-3;
  w.add_wall(wall(0.0, 0.0, width, 0.0, 0.0));
  w.add_wall(wall(width, 0.0, width, 0.3, 0.0));
  w.add_wall(wall(0.0, 0.3, 0.0, 0.0, 0.0));
  std::mt19937_64 rng(20240611ull);
  const int cols = static_cast<int>(width / spacing) - 1;
  int placed = 0;
  for (int row = 0; placed < kDisks; ++row)
    for (int col = 0; col < cols && placed < kDisks; ++col, ++placed) {
      const double u = unit(rng);
      const double r = radii[u < 0.766 ? 0 : (u < 0.844 ? 1 : 2)];
      const double jx = (unit(rng) - 0.5) * (spacing - 2.0 * r);
      const double jy = (unit(rng) - 0.5) * (spacing - 2.0 * r);
      const std::size_t i = w.add_ball(spacing * (col + 1) + jx, spacing * (row + 0.5) + jy, r,
                                       material(1e7, 0.73, 0.7));
      w.set_ball_velocity(i, 0.2 * (unit(rng) - 0.5), 0.2 * (unit(rng) - 0.5), 0.0);
    }
}

World::Settings settings(int threads) {
  World::Settings s;
  s.g_level = 40.0;
  s.threads = threads;
  s.serial_below = 0;  // a small pack: parallel anyway, or there would be nothing to compare
  return s;
}

// The settled pack, built once (1 thread) and shared by the tests as a saved state.
const std::string& settled_state() {
  static const std::string s = [] {
    World w(settings(1));
    build_pack(w);
    w.step(kSettle);
    return save(w);
  }();
  return s;
}

std::uint64_t run_from_settled(int threads, long steps) {
  World w;
  load(w, settled_state());
  w.set_serial_below(0);
  w.set_threads(threads);
  w.step(steps);
  return w.state_hash();
}

}  // namespace

TEST(Determinism, SettlingFromScratchIndependentOfThreads) {
  std::uint64_t h[2];
  long rebuilds[2];
  for (int t = 1; t <= 2; ++t) {
    World w(settings(t));
    build_pack(w);
    w.step(kSettle);
    h[t - 1] = w.state_hash();
    rebuilds[t - 1] = w.rebuild_count();
    if (t == 1) {
      const Diagnostics d = w.diagnostics();
      std::printf("  %zu disks, %zu + %zu contacts, %ld rebuilds, KE %.3e J\n", d.balls,
                  d.contacts_ball_ball, d.contacts_ball_wall, w.rebuild_count(),
                  d.kinetic_energy_J);
      EXPECT_GT(d.contacts_ball_ball, 500u);
      EXPECT_GT(w.rebuild_count(), 3);
      // the shared fixture is this very state
      World f;
      load(f, settled_state());
      EXPECT_EQ(f.state_hash(), h[0]);
    }
  }
  EXPECT_EQ(h[0], h[1]) << "1 vs 2 threads";
  EXPECT_EQ(rebuilds[0], rebuilds[1]);
}

TEST(Determinism, SameHashForOneAndTwoThreadsAndRepeatedRuns) {
  World start;
  load(start, settled_state());
  const std::uint64_t h0 = start.state_hash();
  const std::uint64_t a1 = run_from_settled(1, kN);
  const std::uint64_t b2 = run_from_settled(2, kN);
  const std::uint64_t c1 = run_from_settled(1, kN);
  const std::uint64_t d2 = run_from_settled(2, kN);
  std::printf("  hashes: start %016llx; 1 thread %016llx, 2 threads %016llx\n",
              static_cast<unsigned long long>(h0), static_cast<unsigned long long>(a1),
              static_cast<unsigned long long>(b2));
  EXPECT_NE(a1, h0);  // it moved
  EXPECT_EQ(a1, b2) << "1 vs 2 threads";
  EXPECT_EQ(a1, c1) << "1 thread, run twice";
  EXPECT_EQ(b2, d2) << "2 threads, run twice";
}

// The pack is below the size where the engine goes parallel on its own: here it is made to
// split anyway, into every lane count up to four and into deliberately uneven lanes (as the
// adaptive split makes on cores of unequal speed), with the AVX2 and the scalar contact kernel,
// and every run must end in the same state.
TEST(Determinism, SameHashForEveryThreadCountAndLaneSplit) {
  struct Case {
    int threads;
    std::vector<double> shares;  // empty: the adaptive split
    kernel::Kind kind = kernel::best_kind();
  };
  const Case cases[] = {{1, {}},
                        {2, {}},
                        {3, {}},
                        {4, {}},
                        {2, {1.0, 3.0}},
                        {2, {6.0, 1.0}},
                        {3, {1.0, 2.0, 7.0}},
                        {1, {}, kernel::Kind::scalar},
                        {2, {1.0, 3.0}, kernel::Kind::scalar}};
  std::uint64_t first = 0;
  for (const Case& c : cases) {
    World w;
    load(w, settled_state());
    w.set_serial_below(0);
    w.set_threads(c.threads);
    w.set_lane_shares(c.shares);
    w.set_kernel_kind(c.kind);
    w.set_adaptive_threads(false);  // every lane count asked for (the governor would drop
                                    // 3 and 4 threads on a 2-core machine; test_threads.cpp)
    w.step(kN);
    const std::vector<std::size_t> lanes = w.lane_sizes();
    ASSERT_EQ(lanes.size(), static_cast<std::size_t>(c.threads));
    if (!c.shares.empty()) {  // the split follows the shares (to within a ball's weight)
      const double big = *std::max_element(c.shares.begin(), c.shares.end());
      const double small = *std::min_element(c.shares.begin(), c.shares.end());
      EXPECT_GT(static_cast<double>(*std::max_element(lanes.begin(), lanes.end())),
                0.5 * big / small * static_cast<double>(*std::min_element(lanes.begin(), lanes.end())));
    }
    const std::uint64_t h = w.state_hash();
    std::printf("  %d threads, %s kernel, lanes", c.threads, kernel::name(c.kind));
    for (const std::size_t n : lanes) std::printf(" %zu", n);
    std::printf(": %016llx\n", static_cast<unsigned long long>(h));
    if (&c == &cases[0]) first = h;
    EXPECT_EQ(h, first) << c.threads << " threads";
  }
}

TEST(Determinism, SaveLoadRoundTripContinuesBitIdentically) {
  // A: 2N steps straight.  B: N steps, save, load into a fresh World, N more steps.
  // (1 thread: thread independence is the previous test's business, and 2 threads on a busy
  // 2-core machine are slow)
  const std::uint64_t a = run_from_settled(1, 2 * kN);
  World b;
  load(b, settled_state());
  b.set_threads(1);
  b.step(kN);
  const std::string mid = save(b);
  World c;
  load(c, mid);
  EXPECT_EQ(c.state_hash(), b.state_hash());
  EXPECT_EQ(c.step_count(), b.step_count());
  EXPECT_EQ(c.time(), b.time());
  c.set_threads(1);
  c.step(kN);
  EXPECT_EQ(c.state_hash(), a);
  // the original B, continued without the round trip, agrees too
  b.step(kN);
  EXPECT_EQ(b.state_hash(), a);
}

TEST(Determinism, SavedBytesAreAFunctionOfTheState) {
  // Regression test: the Settings are written field by field (no padding bytes).
  World b;
  load(b, settled_state());
  b.set_threads(1);
  b.step(10);
  const std::string mid = save(b);
  World c;
  load(c, mid);
  EXPECT_TRUE(save(c) == mid) << "saving the loaded world gives other bytes";
  EXPECT_TRUE(save(b) == mid) << "saving twice gives other bytes";
}

TEST(Determinism, LoadRejectsTruncatedState) {
  const std::string& s = settled_state();
  World w;
  std::istringstream in(s.substr(0, s.size() / 2), std::ios::binary);
  EXPECT_THROW(w.load_state(in), std::runtime_error);
  std::istringstream junk(std::string(64, 'x'), std::ios::binary);
  EXPECT_THROW(w.load_state(junk), std::runtime_error);
}
