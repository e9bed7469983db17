// The container is sealed for either sense and any dip (container.h): at every block position
// the walls cover the sand's boundary with no gap, and a disk anywhere near it touches it once
// per feature.  The oracle is the boundary itself, built here as one polyline (the sand on its
// left): its faces, and its convex vertices in their own regions.  The engine sees the five
// walls as they are - the skirt running on below the tip, the block's corner sliding along the
// footwall's face, shared and coincident end points - and resolves them
// (kernel::resolve_wall_contacts); both must give the same contacts and the same overlaps.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "engine/wall_kernel.h"
#include "engine/world.h"
#include "experiment/container.h"
#include "experiment/specimen.h"
#include "fault_bed.h"

using namespace scarp;

namespace {

constexpr double kRadius = 0.74e-3;  // the smallest disk of the paper's mix

ContainerGeometry geometry(double dip_deg, const std::string& sense, double throw_m) {
  ContainerGeometry g;
  g.box_left_m = -0.150;
  g.box_right_m = 0.350;
  g.wall_height_m = 0.4;
  g.dip_deg = dip_deg;
  g.sense = sense;
  const double slip = throw_m / std::sin(dip_deg * std::numbers::pi / 180.0);
  g.fault_face_length_m = 2.0 * slip + 0.05;  // as container_from
  return g;
}

struct P {
  double x, y;
};

// The sand's boundary at slip s: top of wall 4, the block's two corners, the tip, the
// footwall's two corners, top of wall 3 (zero-length pieces left out).
std::vector<P> boundary(const ContainerGeometry& g, double s) {
  double ux = 0, uy = 0;
  block_direction(g.dip_deg, g.sense, ux, uy);
  const double dx = s * ux, dy = s * uy;
  std::vector<P> p = {{g.box_left_m + dx, g.wall_height_m + dy}, {g.box_left_m + dx, dy}, {dx, dy}};
  if (s > 0) p.push_back({0.0, 0.0});
  p.push_back({g.box_right_m, 0.0});
  p.push_back({g.box_right_m, g.wall_height_m});
  return p;
}

// The oracle's contacts of a disk at (x, y): sum of overlap vectors (r - d) n, and their count.
struct Touch {
  double ox = 0, oy = 0;
  int n = 0;
};
void add(Touch& t, double x, double y, double cx, double cy, double r) {
  const double d = std::hypot(x - cx, y - cy);
  if (!(d < r)) return;
  t.ox += (r - d) * (x - cx) / d;
  t.oy += (r - d) * (y - cy) / d;
  ++t.n;
}
Touch oracle(const std::vector<P>& b, double x, double y, double r) {
  Touch t;
  const std::size_t m = b.size();
  for (std::size_t k = 0; k + 1 < m; ++k) {  // faces: inside the segment, in front of it
    const double ex = b[k + 1].x - b[k].x, ey = b[k + 1].y - b[k].y;
    const double u = ((x - b[k].x) * ex + (y - b[k].y) * ey) / (ex * ex + ey * ey);
    if (u < 0 || u >= 1 || ex * (y - b[k].y) - ey * (x - b[k].x) <= 0) continue;
    add(t, x, y, b[k].x + u * ex, b[k].y + u * ey, r);
  }
  for (std::size_t k = 1; k + 1 < m; ++k) {  // convex vertices (right turns), in their region
    const double ax = b[k].x - b[k - 1].x, ay = b[k].y - b[k - 1].y;
    const double cx = b[k + 1].x - b[k].x, cy = b[k + 1].y - b[k].y;
    if (ax * cy - ay * cx >= 0) continue;
    const double px = x - b[k].x, py = y - b[k].y;
    if (px * ax + py * ay > 0 && px * cx + py * cy < 0) add(t, x, y, b[k].x, b[k].y, r);
  }
  return t;
}

// (x, y) inside the sand: the polygon of the boundary closed across the top (ray casting).
bool inside(const std::vector<P>& b, double x, double y) {
  bool in = false;
  for (std::size_t k = 0, j = b.size() - 1; k < b.size(); j = k++)
    if ((b[k].y > y) != (b[j].y > y) &&
        x < (b[j].x - b[k].x) * (y - b[k].y) / (b[j].y - b[k].y) + b[k].x)
      in = !in;
  return in;
}

Touch engine(const std::array<Wall, 5>& walls, double x, double y, double r) {
  const int cand[5] = {0, 1, 2, 3, 4};
  kernel::WallGeometry g[5];
  unsigned char live[5];
  kernel::resolve_wall_contacts(walls.data(), cand, 5, x, y, r, g, live);
  Touch t;
  for (int k = 0; k < 5; ++k)
    if (live[k] && g[k].front) add(t, x, y, g[k].cx, g[k].cy, r);
  return t;
}

double distance_to_walls(const std::array<Wall, 5>& walls, double x, double y) {
  double best = INFINITY;
  for (const Wall& w : walls) {
    double cx, cy;
    law::closest_on_segment(w.ax, w.ay, w.bx, w.by, x, y, cx, cy);
    best = std::min(best, std::hypot(x - cx, y - cy));
  }
  return best;
}

void check(double dip, const std::string& sense) {
  const double throw_m = 0.05;
  const ContainerGeometry g = geometry(dip, sense, throw_m);
  const double full_slip = throw_m / std::sin(dip * std::numbers::pi / 180.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  long probes = 0, touched = 0, multiple = 0;
  for (int q = 0; q <= 20; ++q) {
    const double s = full_slip * q / 20.0;
    SCOPED_TRACE(sense + " dip " + std::to_string(dip) + " slip " + std::to_string(s));
    const std::array<Wall, 5> walls = container_walls(g, s);
    const std::vector<P> b = boundary(g, s);
    // closed: every point of the boundary lies on a wall (no gap)
    for (std::size_t k = 0; k + 1 < b.size(); ++k)
      for (int j = 0; j <= 400; ++j) {
        const double t = j / 400.0;
        const double x = b[k].x + t * (b[k + 1].x - b[k].x), y = b[k].y + t * (b[k + 1].y - b[k].y);
        ASSERT_LT(distance_to_walls(walls, x, y), 1e-9 * kRadius) << "gap at " << x << ", " << y;
      }
    // covered once: disks near each corner of the boundary, and near its faces, touch it as
    // the oracle does
    // (not round the open top ends of walls 3 and 4, which the sand never reaches)
    for (std::size_t k = 0; k + 1 < b.size(); ++k)
      for (int j = 0; j < 300; ++j) {
        const double ang = 2 * std::numbers::pi * uni(rng), d = 1.2 * kRadius * uni(rng);
        double x = b[k].x + d * std::cos(ang), y = b[k].y + d * std::sin(ang);
        if (k == 0 || j % 3 == 0) {  // a point along the next face, clear of the top ends
          const double t = 0.02 + 0.96 * uni(rng);
          x = b[k].x + t * (b[k + 1].x - b[k].x) + d * std::cos(ang);
          y = b[k].y + t * (b[k + 1].y - b[k].y) + d * std::sin(ang);
        }
        if (!inside(b, x, y)) continue;  // a disk's centre is never outside the sand
        ++probes;
        const Touch o = oracle(b, x, y, kRadius), e = engine(walls, x, y, kRadius);
        touched += o.n > 0;
        multiple += o.n > 1;
        ASSERT_EQ(e.n, o.n) << "contacts of a disk at " << x << ", " << y;
        ASSERT_NEAR(e.ox, o.ox, 1e-7 * kRadius) << x << ", " << y;
        ASSERT_NEAR(e.oy, o.oy, 1e-7 * kRadius) << x << ", " << y;
      }
  }
  // the probes did reach the boundary, and its concave corners (two faces at once)
  EXPECT_GT(probes, 10000);
  EXPECT_GT(touched, probes / 4);
  EXPECT_GT(multiple, 100);
}

}  // namespace

TEST(Container, SealedAndCoveredOnceForEitherSenseAndAnyDip) {
  for (const char* sense : {"reverse", "normal"})
    for (double dip : {30.0, 45.0, 60.0, 75.0, 89.0}) check(dip, sense);
}

TEST(Container, BlockWallsFollowTheSense) {
  const ContainerGeometry rev = geometry(60, "reverse", 0.05), nor = geometry(60, "normal", 0.05);
  const auto r = container_walls(rev, 0.01), n = container_walls(nor, 0.01);
  // the block corner (end of wall 1) moves up-dip for reverse, down-dip for normal
  EXPECT_NEAR(r[0].bx, 0.01 * 0.5, 1e-15);
  EXPECT_NEAR(r[0].by, 0.01 * std::sqrt(3.0) / 2, 1e-15);
  EXPECT_NEAR(n[0].bx, -0.01 * 0.5, 1e-15);
  EXPECT_NEAR(n[0].by, -0.01 * std::sqrt(3.0) / 2, 1e-15);
  // wall 5: the block's skirt (moving) for reverse, the footwall's face (fixed) for normal,
  // which ends at the tip
  EXPECT_EQ(r[4].group, kBlockGroup);
  EXPECT_EQ(n[4].group, -1);
  EXPECT_EQ(n[4].bx, 0.0);
  EXPECT_EQ(n[4].by, 0.0);
  EXPECT_EQ(n[4].end_a_group, kBlockGroup);  // its lower end is the block's corner
  EXPECT_EQ(n[4].ax, n[0].bx);
  EXPECT_EQ(n[4].ay, n[0].by);
  for (const Wall& w : r) EXPECT_EQ(w.side, 1);
  for (const Wall& w : n) EXPECT_EQ(w.side, 1);
}

// The container with the block moving, either sense, stepped with every thread count and lane
// split, both kernels and a save/load half-way: one state hash (the one-sided walls, the shared
// points and the sliding end of a normal fault's wall 5 change no bit with the threads).
TEST(Container, MovingBlockIsBitIdenticalForAnyThreadsKernelAndSaveLoad) {
  for (const char* sense : {"reverse", "normal"}) {
    SCOPED_TRACE(sense);
    const ExperimentConfig c = fault_test::tiny_config("unused");
    World base = load_specimen(fault_test::tiny_bed());
    ContainerGeometry g = container_from(c, 1.0);
    g.sense = sense;
    install_fault_face(base, g);
    double ux = 0, uy = 0;
    block_direction(c.fault.dip_deg, sense, ux, uy);
    base.set_group_velocity(kBlockGroup, 0.2 * ux, 0.2 * uy);  // fast: 0.2 m/s
    base.set_serial_below(0);  // really parallel, small as the bed is
    auto run = [&](int threads, std::vector<double> shares, kernel::Kind kind, bool reload) {
      World w = base;
      w.set_threads(threads);
      w.set_lane_shares(std::move(shares));
      w.set_kernel_kind(kind);
      w.step(1500);
      if (reload) {
        std::stringstream io;
        w.save_state(io);
        World r;
        r.load_state(io);
        r.set_threads(threads);
        r.set_serial_below(0);
        r.set_kernel_kind(kind);
        w = std::move(r);
      }
      w.step(1500);
      return w.state_hash();
    };
    const kernel::Kind best = kernel::best_kind();
    const std::uint64_t ref = run(1, {}, kernel::Kind::scalar, false);
    EXPECT_EQ(run(2, {}, best, false), ref);
    EXPECT_EQ(run(3, {}, best, false), ref);
    EXPECT_EQ(run(2, {1, 3}, best, false), ref);
    EXPECT_EQ(run(3, {6, 1, 2}, kernel::Kind::scalar, false), ref);
    EXPECT_EQ(run(2, {}, best, true), ref);
    // and the block did move the walls: a different state from a block at rest
    World still = base;
    still.set_group_velocity(kBlockGroup, 0.0, 0.0);
    still.step(3000);
    EXPECT_NE(still.state_hash(), ref);
  }
}
