// A disk touching a wall segment's END contacts the endpoint like a point: the normal points
// from the endpoint to the disk's centre (not along the wall's face normal) and the normal
// force is Kn * overlap, with overlap = r - |centre - endpoint|, Kn = series(ball kn, wall kn).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::material;
using scarp::testing::wall;

namespace {

// Puts a disk whose centre is at distance r - overlap from (ex, ey) in direction phi, steps
// once (forces come from the positions at the start of the step) and checks the contact.
void endpoint_case(const Wall& wl, double ex, double ey, double phi_deg) {
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double r = 1e-3, ov = 2e-6, kn = 1e7;
  const double phi = phi_deg * std::numbers::pi / 180.0;
  const double ux = std::cos(phi), uy = std::sin(phi);
  w.add_wall(wl);
  w.add_ball(ex + (r - ov) * ux, ey + (r - ov) * uy, r, material(kn, 0.5, 0.0));
  w.set_fixed_dt(1e-9);
  // the exact centre-endpoint distance as stored (the position is rounded)
  const double dx = w.x()[0] - ex, dy = w.y()[0] - ey, d = std::hypot(dx, dy);
  const double fn_expected = law::series(kn, wl.kn) * (r - d);
  w.step(1);
  const auto cs = w.contacts();
  ASSERT_EQ(cs.size(), 1u);
  const ContactRecord& c = cs[0];
  EXPECT_EQ(c.i, 0);
  EXPECT_EQ(c.j, -1);
  EXPECT_NEAR(c.nx, dx / d, 1e-12);
  EXPECT_NEAR(c.ny, dy / d, 1e-12);
  EXPECT_NEAR(c.nx, ux, 1e-9);
  EXPECT_NEAR(c.ny, uy, 1e-9);
  // the contact point sits mid-overlap (the ball reaches ov past the endpoint, into the
  // wall), at the lever arm r - overlap/2 the engine uses
  const double ov_now = r - std::hypot(w.x()[0] - ex, w.y()[0] - ey);
  EXPECT_NEAR(c.cx, ex - 0.5 * ov_now * c.nx, 1e-15);
  EXPECT_NEAR(c.cy, ey - 0.5 * ov_now * c.ny, 1e-15);
  EXPECT_NEAR(std::hypot(c.cx - w.x()[0], c.cy - w.y()[0]), r - 0.5 * ov_now, 1e-15);
  EXPECT_NEAR(c.fn, fn_expected, 1e-8 * fn_expected);
  EXPECT_NEAR(c.fn, law::series(kn, wl.kn) * ov, 1e-6 * c.fn);
  EXPECT_EQ(c.fs, 0.0);  // at rest: no tangential displacement yet
  // the ball feels exactly Fn along n (no gravity, no other contact)
  EXPECT_NEAR(w.force_x()[0], c.fn * c.nx, 1e-12 * c.fn);
  EXPECT_NEAR(w.force_y()[0], c.fn * c.ny, 1e-12 * c.fn);
  EXPECT_EQ(w.diagnostics().contacts_ball_wall, 1u);
}

}  // namespace

TEST(WallEndpoint, FirstEndOfHorizontalWall) {
  endpoint_case(wall(0.0, 0.0, 0.01, 0.0), 0.0, 0.0, 135.0);
}

TEST(WallEndpoint, SecondEndOfHorizontalWall) {
  endpoint_case(wall(0.0, 0.0, 0.01, 0.0), 0.01, 0.0, -30.0);
}

TEST(WallEndpoint, EndOfSlopedWall) {
  // wall along 30 degrees from (0.002, 0.001); beyond its far end, offset by 100 degrees
  const double L = 0.02, a = 30.0 * std::numbers::pi / 180.0;
  const double bx = 0.002 + L * std::cos(a), by = 0.001 + L * std::sin(a);
  endpoint_case(wall(0.002, 0.001, bx, by), bx, by, 30.0 + 70.0);
  endpoint_case(wall(0.002, 0.001, bx, by), 0.002, 0.001, 30.0 + 180.0 + 40.0);
}

TEST(WallEndpoint, NoContactBeyondTheEndEvenIfNearTheLine) {
  // The centre is within r of the wall's infinite line but farther than r from its end.
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double r = 1e-3;
  w.add_wall(wall(0.0, 0.0, 0.01, 0.0));
  w.add_ball(-0.8 * r, 0.8 * r, r, material(1e7, 0.5, 0.0));  // 1.13 r from (0, 0)
  w.set_fixed_dt(1e-9);
  w.step(1);
  EXPECT_TRUE(w.contacts().empty());
  EXPECT_EQ(w.force_x()[0], 0.0);
  EXPECT_EQ(w.force_y()[0], 0.0);
}

TEST(WallEndpoint, FaceContactUsesFaceNormal) {
  // Control: above the interior the normal is the face normal and Fn = Kn * overlap.
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double r = 1e-3, ov = 3e-6, kn = 1e7;
  const Wall wl = wall(0.0, 0.0, 0.01, 0.0);
  w.add_wall(wl);
  w.add_ball(0.004, r - ov, r, material(kn, 0.5, 0.0));
  w.set_fixed_dt(1e-9);
  w.step(1);
  const auto cs = w.contacts();
  ASSERT_EQ(cs.size(), 1u);
  EXPECT_NEAR(cs[0].nx, 0.0, 1e-15);
  EXPECT_NEAR(cs[0].ny, 1.0, 1e-15);
  EXPECT_NEAR(cs[0].cx, 0.004, 1e-15);
  EXPECT_NEAR(cs[0].cy, -0.5 * (r - w.y()[0]), 1e-15);  // mid-overlap, inside the wall
  EXPECT_NEAR(cs[0].fn, law::series(kn, wl.kn) * ov, 1e-8 * cs[0].fn);
}
