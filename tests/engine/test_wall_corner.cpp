// Walls that meet at a point count it once (engine/wall_kernel.h): a disk at a corner shared
// by two walls gets one contact, a disk on a face near the end of another wall only the face's,
// a disk behind a one-sided wall none; a disk in a concave corner touches both faces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/wall_kernel.h"
#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;

namespace {

constexpr double kR = 1e-3, kKn = 1e7;

Wall one_sided(double ax, double ay, double bx, double by) {
  Wall w = scarp::testing::wall(ax, ay, bx, by);
  w.side = 1;
  return w;
}

// One step of a disk at (x, y) among the walls (no gravity): its wall contacts.
std::vector<ContactRecord> contacts_of(const std::vector<Wall>& walls, double x, double y) {
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  for (const Wall& wl : walls) w.add_wall(wl);
  w.add_ball(x, y, kR, material(kKn, 0.5, 0.0));
  w.set_fixed_dt(1e-9);
  w.step(1);
  return w.contacts();
}

double series_kn() { return law::series(kKn, 6e12); }

// A disk on wall 1 (below) at 0.95 r from the corner in the direction 170 degrees: its centre
// projects inside wall 5 (down-left at 60 degrees) at 0.89 r from wall 5's line, behind it.
const double kBehindX = 0.95 * kR * std::cos(170.0 * std::numbers::pi / 180.0);
const double kBehindY = 0.95 * kR * std::sin(170.0 * std::numbers::pi / 180.0);

}  // namespace

// The block's corner of the reverse container: wall 1 (y = 0, x <= 0) and wall 5 (down-left at
// 60 degrees from the corner), the sand above 1 and right of 5: a convex corner.
TEST(WallCorner, ConvexCornerRegionGivesOneContact) {
  const double b = 60.0 * std::numbers::pi / 180.0;
  const std::vector<Wall> walls = {one_sided(-0.05, 0.0, 0.0, 0.0),
                                   one_sided(0.0, 0.0, -0.05 * std::cos(b), -0.05 * std::sin(b))};
  // in the corner's own region (between the faces' normals, 90 and -30 degrees): one contact
  // with the corner point, Fn = Kn overlap, along the direction from the corner
  for (double phi : {-20.0, 0.0, 30.0, 60.0, 85.0}) {
    const double p = phi * std::numbers::pi / 180.0, d = 0.6 * kR;
    const auto cs = contacts_of(walls, d * std::cos(p), d * std::sin(p));
    ASSERT_EQ(cs.size(), 1u) << "phi " << phi;
    EXPECT_NEAR(cs[0].fn, series_kn() * (kR - d), 1e-6 * cs[0].fn) << "phi " << phi;
    EXPECT_NEAR(cs[0].nx, std::cos(p), 1e-9);
    EXPECT_NEAR(cs[0].ny, std::sin(p), 1e-9);
  }
  // in wall 5's strip (below the corner, beyond wall 1's end): wall 5's face only
  {
    const double p = -30.0 * std::numbers::pi / 180.0, d = 0.6 * kR, along = 0.3 * kR;
    const double x = d * std::cos(p) - along * std::cos(b), y = d * std::sin(p) - along * std::sin(b);
    const auto cs = contacts_of(walls, x, y);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].j, -2);
    EXPECT_NEAR(cs[0].fn, series_kn() * (kR - d), 1e-6 * cs[0].fn);
  }
  // on wall 1 near the corner, within r of wall 5's face but behind it: wall 1's face only
  {
    const auto cs = contacts_of(walls, kBehindX, kBehindY);
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].j, -1);
    EXPECT_NEAR(cs[0].fn, series_kn() * (kR - kBehindY), 1e-6 * cs[0].fn);
  }
}

// Two-sided walls double-count that corner (what the container's walls did before): the
// resolution still merges the shared end point, but wall 5 then acts from behind on a disk
// sitting on wall 1.
TEST(WallCorner, TwoSidedWallsActFromBehind) {
  const double b = 60.0 * std::numbers::pi / 180.0;
  std::vector<Wall> walls = {scarp::testing::wall(-0.05, 0.0, 0.0, 0.0),
                             scarp::testing::wall(0.0, 0.0, -0.05 * std::cos(b), -0.05 * std::sin(b))};
  EXPECT_EQ(contacts_of(walls, kBehindX, kBehindY).size(), 2u);
  walls[0].side = walls[1].side = 1;
  EXPECT_EQ(contacts_of(walls, kBehindX, kBehindY).size(), 1u);
}

TEST(WallCorner, SharedEndOfCollinearWallsIsOneContact) {
  // walls 1 and 2 of the container at zero slip, and wall 5 from the same point: the disk
  // right above the tip touches one point once
  const double b = 60.0 * std::numbers::pi / 180.0;
  const std::vector<Wall> walls = {one_sided(-0.05, 0.0, 0.0, 0.0), one_sided(0.0, 0.0, 0.05, 0.0),
                                   one_sided(0.0, 0.0, -0.05 * std::cos(b), -0.05 * std::sin(b))};
  for (double x : {-0.3 * kR, 0.0, 1e-12, 0.3 * kR}) {
    const auto cs = contacts_of(walls, x, 0.8 * kR);
    ASSERT_EQ(cs.size(), 1u) << "x " << x;
    EXPECT_NEAR(cs[0].fn, series_kn() * 0.2 * kR, 1e-6 * cs[0].fn);
    EXPECT_NEAR(cs[0].ny, 1.0, 1e-9);
  }
}

// A T-junction: the end of wall 1 lies on the face of wall 5, which runs on past it (concave
// for the sand, like a block's corner against a longer face).  A disk there touches the face
// and wall 1's face, never wall 1's end point as a third contact.
TEST(WallCorner, EndOnAFaceIsCoveredByTheFace) {
  const double b = 60.0 * std::numbers::pi / 180.0, s = 0.01;
  const double cx = -s * std::cos(b), cy = -s * std::sin(b);  // the corner, on wall 5
  const std::vector<Wall> walls = {
      one_sided(cx - 0.05, cy, cx, cy),                                       // wall 1
      one_sided(-0.05 * std::cos(b), -0.05 * std::sin(b), 0.0, 0.0)};          // wall 5
  // beyond wall 1's end, left of the face: the face alone
  {
    const double p = 75.0 * std::numbers::pi / 180.0, d = 0.7 * kR;
    const auto cs = contacts_of(walls, cx + d * std::cos(p), cy + d * std::sin(p));
    ASSERT_EQ(cs.size(), 1u);
    EXPECT_EQ(cs[0].j, -2);
  }
  // in the corner's bisector: both faces (a concave corner), each with its own overlap
  {
    const double p = 120.0 * std::numbers::pi / 180.0, d = 0.9 * kR;
    const double x = cx + d * std::cos(p), y = cy + d * std::sin(p);
    const auto cs = contacts_of(walls, x, y);
    ASSERT_EQ(cs.size(), 2u);
    const double d1 = y - cy;                                        // to wall 1
    const double d5 = -std::sin(b) * (x - cx) + std::cos(b) * (y - cy);  // to wall 5
    double f1 = 0, f5 = 0;
    for (const auto& c : cs) (c.j == -1 ? f1 : f5) = c.fn;
    EXPECT_NEAR(f1, series_kn() * (kR - d1), 1e-6 * f1);
    EXPECT_NEAR(f5, series_kn() * (kR - d5), 1e-6 * f5);
  }
}

TEST(WallCorner, OneSidedWallIgnoresABallBehindIt) {
  const std::vector<Wall> walls = {one_sided(0.0, 0.0, 0.05, 0.0)};  // front: y > 0
  EXPECT_EQ(contacts_of(walls, 0.02, 0.5 * kR).size(), 1u);
  EXPECT_EQ(contacts_of(walls, 0.02, -0.5 * kR).size(), 0u);
  Wall right = walls[0];
  right.side = -1;  // front: y < 0
  EXPECT_EQ(contacts_of({right}, 0.02, 0.5 * kR).size(), 0u);
  EXPECT_EQ(contacts_of({right}, 0.02, -0.5 * kR).size(), 1u);
}

// The resolution on its own: which candidates stay live.
TEST(WallCorner, ResolutionRules) {
  const Wall walls[3] = {one_sided(-1.0, 0.0, 0.0, 0.0), one_sided(0.0, 0.0, 1.0, 0.0),
                         one_sided(0.0, 1.0, 0.0, 0.0)};  // 3: the line x = 0, front x > 0
  const int cand[3] = {0, 1, 2};
  kernel::WallGeometry g[3];
  unsigned char live[3];
  // right above the point 0 and 1 share: 0 keeps the end contact, 1 drops its own (rule 3);
  // the centre lies on 2's line, not in front of it: no contact (rule 1)
  kernel::resolve_wall_contacts(walls, cand, 3, 0.0, 0.5, 1.0, g, live);
  EXPECT_EQ(g[0].end, 2);
  EXPECT_EQ(g[1].end, 1);
  EXPECT_EQ(live[0], 1);
  EXPECT_EQ(live[1], 0);
  EXPECT_EQ(live[2], 0);
  // right of x = 0 above wall 1: faces of 1 and 2 (a concave corner), 0's end point dropped
  // (it lies on face 1: rule 2)
  kernel::resolve_wall_contacts(walls, cand, 3, 0.3, 0.4, 1.0, g, live);
  EXPECT_EQ(live[0], 0);
  EXPECT_EQ(live[1], 1);
  EXPECT_EQ(live[2], 1);
  // a single candidate is never dropped unless behind
  kernel::resolve_wall_contacts(walls, cand, 1, 0.5, 0.2, 1.0, g, live);
  EXPECT_EQ(live[0], 1);
}
