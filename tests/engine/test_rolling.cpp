// Rolling resistance (contact_law.h: rolling_moment; PFC's rrlinear, type C of Ai et al. 2011
// without dashpot): the law against hand-worked answers, in a pair and at a wall; its history
// through rebuilds, renumbering and save/load; the time step it shortens; a disk on an incline
// (held below tan(theta) = mu_r, rolling above it at the analytic acceleration); and
// determinism over threads, lanes and kernels with it on.  With every coefficient 0 the world
// must compute, hash and save exactly what it did before rolling resistance existed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "physics_util.h"

using namespace scarp;
using scarp::testing::dragged_column;
using scarp::testing::load;
using scarp::testing::material;
using scarp::testing::save;
using scarp::testing::slope;
using scarp::testing::wall;
using scarp::testing::wall_contact;

namespace {

const ContactRecord* pair_contact(const std::vector<ContactRecord>& cs, int i, int j) {
  for (const auto& c : cs)
    if (c.i == i && c.j == j) return &c;
  return nullptr;
}

// Two equal disks side by side, overlapping by ov, no gravity, no damping, spinning at w0 and
// w1; density 0 makes them kinematic (they keep their place and spin: the contact stays).
World two_disks(double mu_r, double w0, double w1, double density = 1850.0, double ov = 1e-6) {
  World::Settings s;
  s.g_level = 0.0;
  s.threads = 1;
  World w(s);
  const double r = 1e-3;
  w.add_ball(0.0, 0.0, r, material(1e7, 0.5, 0.0, density));
  w.add_ball(2.0 * r - ov, 0.0, r, material(1e7, 0.5, 0.0, density));
  w.set_ball_velocity(0, 0.0, 0.0, w0);
  w.set_ball_velocity(1, 0.0, 0.0, w1);
  w.set_rolling_friction(mu_r);
  return w;
}

}  // namespace

TEST(RollingLaw, MomentFromRelativeRotationAndCap) {
  EXPECT_DOUBLE_EQ(law::effective_radius(2e-3, 2e-3), 1e-3);
  EXPECT_DOUBLE_EQ(law::effective_radius(1e-3, 3e-3), 0.75e-3);
  const double rb = 1e-3, ks = 3e6;
  const double kr = law::rolling_stiffness(ks, rb);
  EXPECT_DOUBLE_EQ(kr, 3.0);  // N m / rad
  // elastic: dM = -kr dtheta
  EXPECT_DOUBLE_EQ(law::rolling_moment(0.0, kr, 1e-6, 0.3, rb, 10.0), -3e-6);
  EXPECT_DOUBLE_EQ(law::rolling_moment(1e-6, kr, -1e-6, 0.3, rb, 10.0), 4e-6);
  // plastic: |M| <= mu_r Rbar Fn = 0.3 * 1e-3 * 10 = 3e-3 N m, either sense
  EXPECT_DOUBLE_EQ(law::rolling_moment(0.0, kr, 1.0, 0.3, rb, 10.0), -3e-3);
  EXPECT_DOUBLE_EQ(law::rolling_moment(0.0, kr, -1.0, 0.3, rb, 10.0), 3e-3);
  // no contact force, no moment; no rolling friction, no moment
  EXPECT_EQ(law::rolling_moment(5e-4, kr, 1e-6, 0.3, rb, 0.0), 0.0);
  EXPECT_EQ(law::rolling_moment(5e-4, kr, 1e-6, 0.0, rb, 10.0), 0.0);
}

// One step of a pair with ball 1 spinning: the rolling moment is -kr (w1 - w0) h, on ball 1,
// and minus it on ball 0, beside the moments of the shear force that the spin also loads.
TEST(Rolling, PairMomentAfterOneStepByHand) {
  World w = two_disks(0.3, 0.0, 2.0);
  const double h = w.dt();
  w.step(1);
  const auto cs = w.contacts();
  const ContactRecord* c = pair_contact(cs, 0, 1);
  ASSERT_NE(c, nullptr);
  const double ks = law::series(w.ks()[0], w.ks()[1]);
  const double rb = law::effective_radius(w.radius()[0], w.radius()[1]);
  const double expect = 0.0 - law::rolling_stiffness(ks, rb) * ((2.0 - 0.0) * h);
  ASSERT_LT(std::fabs(expect), 0.3 * rb * c->fn);  // below the cap: elastic
  EXPECT_EQ(c->mr, expect);
  const double arm = 1e-3 - 0.5 * 1e-6;  // (the step used the initial overlap)
  EXPECT_NEAR(w.moment()[1], -arm * c->fs + c->mr, 1e-12 * std::fabs(arm * c->fs) + 1e-18);
  EXPECT_NEAR(w.moment()[0], -arm * c->fs - c->mr, 1e-12 * std::fabs(arm * c->fs) + 1e-18);
  std::printf("  mr = %.6e N m (by hand %.6e), fs = %.6e N\n", c->mr, expect, c->fs);
}

// Two equal disks turning together in a channel (frictionless floor and sides, squeezed
// together, 1 g): the spin loads their shear spring, whose moments slow both alike; they
// never turn relative to each other, so no rolling moment builds.
TEST(Rolling, TurningTogetherLoadsNoRollingMoment) {
  World::Settings s;
  s.threads = 1;
  World w(s);
  const double r = 1e-3, d = 1e-8;
  w.add_wall(wall(-0.01, 0.0, 0.01, 0.0, 0.0));
  w.add_wall(wall(4.0 * r - 3.0 * d, 0.0, 4.0 * r - 3.0 * d, 0.01, 0.0));
  w.add_wall(wall(0.0, 0.01, 0.0, 0.0, 0.0));
  w.add_ball(r - d, r - 0.6e-8, r, material(1e7, 0.5, 0.7));
  w.add_ball(3.0 * r - 2.0 * d, r - 0.6e-8, r, material(1e7, 0.5, 0.7));
  w.set_ball_velocity(0, 0.0, 0.0, 5.0);
  w.set_ball_velocity(1, 0.0, 0.0, 5.0);
  w.set_rolling_friction(0.3);
  for (int k = 0; k < 2000; ++k) {
    w.step(1);
    const auto cs = w.contacts();
    const ContactRecord* c = pair_contact(cs, 0, 1);
    ASSERT_NE(c, nullptr);
    ASSERT_EQ(c->mr, 0.0) << "step " << k;
    ASSERT_EQ(w.spin()[0], w.spin()[1]) << "step " << k;
  }
  EXPECT_LT(std::fabs(w.spin()[0]), 5.0);  // the shear spring did slow them
}

TEST(Rolling, MomentCappedAtMuRTimesRbarFn) {
  World w = two_disks(0.2, 0.0, 300.0, 0.0);
  const double rb = 0.5e-3;
  for (int k = 0; k < 50; ++k) w.step(1);
  const auto cs = w.contacts();
  const ContactRecord* c = pair_contact(cs, 0, 1);
  ASSERT_NE(c, nullptr);
  EXPECT_DOUBLE_EQ(c->mr, -(0.2 * rb) * c->fn);  // turning ball 1 counterclockwise: resisted
}

// The time step counts the rolling springs: a ball resting on a floor with rolling friction has
// rotational stiffness ks r^2 (shear) + ks r^2 (rolling) against I = m r^2 / 2, so its
// rotational step sqrt(m / (4 ks)) is below the translational sqrt(m / kn) (kn = 3 ks), where
// without rolling the translational one is the smaller.
TEST(Rolling, TimeStepIncludesRollingStiffness) {
  auto resting = [](double mu_r) {
    World::Settings s;
    s.threads = 1;
    World w(s);
    Wall fl = wall(-0.01, 0.0, 0.01, 0.0, 0.5);
    fl.mu_r = mu_r;
    w.add_wall(fl);
    w.add_ball(0.0, 1e-3 - 1e-7, 1e-3, material(1e7, 0.5, 0.7));
    return w;
  };
  World a = resting(0.0), b = resting(0.3);
  const double m = a.mass()[0], safety = a.settings().dt_safety;
  const double kn = law::series(1e7, 6e12), ks = law::series(1e7 / 3.0, 6e12);
  EXPECT_DOUBLE_EQ(a.dt(), safety * std::sqrt(m / kn));
  EXPECT_NEAR(b.dt(), safety * std::sqrt(m / (4.0 * ks)), 1e-12 * b.dt());
  EXPECT_LT(b.dt(), a.dt());
}

namespace {

// A disk released at rest on an incline of theta with friction mu (ball and wall) and wall
// rolling friction mu_r; returns the fitted downhill acceleration over the second half and the
// distance travelled.
struct Roll {
  double accel = 0, travel = 0, v_end = 0, max_mr_over_cap = 0;
};
Roll incline(double theta_deg, double mu, double mu_r, double alpha, long steps) {
  const double th = theta_deg * std::numbers::pi / 180.0, r = 1e-3, kn = 1e7;
  World::Settings s;
  s.threads = 1;
  World w(s);
  const double dx = std::cos(th), dy = -std::sin(th), nx = std::sin(th), ny = std::cos(th);
  Wall wl = wall(0.0, 0.0, dx, dy, mu);
  wl.mu_r = mu_r;
  w.add_wall(wl);
  const BallMaterial mat = material(kn, mu, alpha);
  const double m = scarp::testing::disk_mass(mat.density, r);
  const double ov = m * kStandardGravity * std::cos(th) / law::series(kn, wl.kn);
  const double x0 = 0.01 * dx + (r - ov) * nx, y0 = 0.01 * dy + (r - ov) * ny;
  w.add_ball(x0, y0, r, mat);
  Roll out;
  std::vector<double> t, v;
  for (long k = 0; k < steps; ++k) {
    const double h = w.dt();
    w.step(1);
    const double vs = w.vx()[0] * dx + w.vy()[0] * dy;
    const auto cs = w.contacts();
    if (const ContactRecord* c = wall_contact(cs, 0, 0); c && mu_r > 0.0)
      out.max_mr_over_cap = std::max(out.max_mr_over_cap, std::fabs(c->mr) / (mu_r * r * c->fn));
    if (k >= steps / 2) {
      t.push_back(w.time() - 0.5 * h);
      v.push_back(vs);
    }
  }
  out.accel = slope(t, v);
  out.travel = (w.x()[0] - x0) * dx + (w.y()[0] - y0) * dy;
  out.v_end = w.vx()[0] * dx + w.vy()[0] * dy;
  return out;
}

}  // namespace

// Rolling at the cap, without slip: m a = m g sin - F, I a / r = F r - mu_r r N, so
// a = (2/3) g (sin(theta) - mu_r cos(theta)) (and F = m a / 2 + mu_r N <= mu N here).
TEST(Rolling, InclineRollsAtTheAnalyticAccelerationAboveTheThreshold) {
  const double theta = 25.0, mu = 0.5, mu_r = 0.3;
  const double th = theta * std::numbers::pi / 180.0, g = kStandardGravity;
  const Roll o = incline(theta, mu, mu_r, 0.0, 6000);
  const double a = 2.0 / 3.0 * g * (std::sin(th) - mu_r * std::cos(th));
  std::printf("  a = %.6f m/s^2 (analytic %.6f, rel %.2e); |M| / cap max %.12f\n", o.accel, a,
              o.accel / a - 1.0, o.max_mr_over_cap);
  EXPECT_NEAR(o.accel, a, 2e-3 * a);
  EXPECT_LE(o.max_mr_over_cap, 1.0 + 1e-12);
  // and without rolling friction, (2/3) g sin(theta) as before
  const Roll free = incline(theta, mu, 0.0, 0.0, 6000);
  EXPECT_NEAR(free.accel, 2.0 / 3.0 * g * std::sin(th), 2e-3 * g);
}

// The threshold for a disk on a wall: it stays once tan(theta) < mu_r (the rolling moment can
// balance the friction force's, m g sin(theta) r <= mu_r r m g cos(theta)), and rolls away
// once tan(theta) > mu_r.  Local damping (0.7) settles the springs' start-up oscillation; it
// does not move the threshold (equilibrium is undamped statics).
TEST(Rolling, InclineThresholdAngleIsArctanMuR) {
  const double mu = 0.5, mu_r = 0.3;
  const double theta_c = std::atan(mu_r) * 180.0 / std::numbers::pi;  // 16.70 deg
  const Roll below = incline(theta_c - 1.0, mu, mu_r, 0.7, 20000);
  const Roll above = incline(theta_c + 1.0, mu, mu_r, 0.7, 20000);
  std::printf("  theta_c = %.2f deg: below travels %.3e m (v %.2e m/s), above %.3e m (v %.2e m/s)\n",
              theta_c, below.travel, below.v_end, above.travel, above.v_end);
  EXPECT_LT(std::fabs(below.travel), 1e-6);  // elastic springs only (~1e-8 m)
  EXPECT_LT(std::fabs(below.v_end), 1e-6);
  EXPECT_GT(above.travel, 1e-4);
  EXPECT_GT(above.v_end, 1e-3);
  // with mu_r = 0 the same slope does not hold it
  const Roll none = incline(theta_c - 1.0, mu, 0.0, 0.7, 20000);
  EXPECT_GT(none.travel, 1e-3);
}

TEST(Rolling, HistoryKeptThroughRebuildsAndSaveLoad) {
  World::Settings s;
  s.threads = 1;
  s.fixed_dt = 1e-5;
  World a(s), b(s);
  dragged_column(a, true, 0.3);
  dragged_column(b, false, 0.3);
  a.step(2000);
  b.step(2000);
  a.set_group_velocity(0, 0.05, 0.0);
  b.set_group_velocity(0, 0.05, 0.0);
  a.step(300);
  b.step(300);
  long loaded = 0;
  for (const auto& c : b.contacts()) loaded += std::fabs(c.mr) > 1e-9 * c.fn ? 1 : 0;
  ASSERT_GT(loaded, 3);
  const long rb = b.rebuild_count();
  b.add_ball(0.5, 0.5, 1e-3, material(1e7, 0.5, 0.7));  // forces a rebuild
  for (int k = 0; k < 300; ++k) {
    a.step(1);
    b.step(1);
    for (std::size_t i = 0; i + 1 < a.size(); ++i) {
      ASSERT_EQ(a.x()[i], b.x()[i]) << "ball " << i << " step " << k;
      ASSERT_EQ(a.spin()[i], b.spin()[i]) << "ball " << i << " step " << k;
    }
  }
  EXPECT_GT(b.rebuild_count(), rb);
  // a save / load round trip: the same bytes, the same hash, the same continuation
  const std::string mid = save(a);
  ASSERT_EQ(std::memcmp(mid.data(), "CRW3", 4), 0);  // the format with the rolling section
  World c;
  load(c, mid);
  EXPECT_EQ(c.state_hash(), a.state_hash());
  EXPECT_EQ(save(c), mid);
  EXPECT_TRUE(c.rolling());
  EXPECT_EQ(c.rolling_friction(), 0.3);
  a.step(200);
  c.step(200);
  EXPECT_EQ(c.state_hash(), a.state_hash());
}

// Renumbering moves each pair's rolling moment with its balls, and a pair whose two balls
// swap order gets minus it (it is the moment on the second ball).
TEST(Rolling, RenumberingKeepsEachBallsRollingMoment) {
  World::Settings s;
  s.threads = 1;
  s.fixed_dt = 1e-5;
  World a(s);
  dragged_column(a, false, 0.3);
  a.step(2000);
  a.set_group_velocity(0, 0.05, 0.0);
  a.step(300);
  World b = a;
  std::vector<std::size_t> reversed(b.size());
  for (std::size_t k = 0; k < reversed.size(); ++k) reversed[k] = b.size() - 1 - k;
  b.reorder(reversed);
  a.step(1);
  b.step(1);
  std::map<std::pair<long, long>, double> on_second;  // (id of i, id of j) -> moment on j
  for (const auto& c : a.contacts())
    if (c.j >= 0) on_second[{a.id()[c.i], a.id()[c.j]}] = c.mr;
  int swapped = 0;
  for (const auto& c : b.contacts()) {
    if (c.j < 0) continue;
    const auto it = on_second.find({b.id()[c.j], b.id()[c.i]});  // reversed: i and j swap
    ASSERT_NE(it, on_second.end());
    EXPECT_NEAR(c.mr, -it->second, 1e-9 * std::fabs(it->second) + 1e-15);
    swapped += std::fabs(it->second) > 0.0 ? 1 : 0;
  }
  EXPECT_GT(swapped, 3);
}

TEST(Rolling, OffComputesHashesAndSavesAsBefore) {
  World::Settings s;
  s.threads = 1;
  World a(s), b(s), c(s);
  for (World* w : {&a, &b, &c}) dragged_column(*w, false);
  a.set_rolling_friction(0.0);  // the default, set explicitly
  c.set_rolling_friction(0.4);  // on, then off again: the history is dropped
  c.step(10);
  c.set_rolling_friction(0.0);
  EXPECT_FALSE(c.rolling());
  for (World* w : {&a, &b}) w->step(10);
  EXPECT_FALSE(a.rolling());
  EXPECT_EQ(a.state_hash(), b.state_hash());
  EXPECT_EQ(save(a), save(b));
  EXPECT_EQ(std::memcmp(save(a).data(), "CRW2", 4), 0);
  World d(s);
  load(d, save(c));
  EXPECT_FALSE(d.rolling());
  EXPECT_THROW(a.set_rolling_friction(-0.1), std::invalid_argument);
  EXPECT_THROW(a.set_wall_rolling_friction(0, std::nan("")), std::invalid_argument);
}

namespace {

double unit(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// 600 disks of three radii dropped into a box at 40 g, with rolling friction on the disks
// and the walls.
std::string rolling_pack() {
  World::Settings s;
  s.g_level = 40.0;
  s.threads = 1;
  s.serial_below = 0;
  World w(s);
  const double radii[3] = {1.49e-3, 1.05e-3, 0.74e-3};
  const double width = 0.06, spacing = 3.0e-3;
  for (const Wall& wl : {wall(0.0, 0.0, width, 0.0, 0.3), wall(width, 0.0, width, 0.3, 0.3),
                         wall(0.0, 0.3, 0.0, 0.0, 0.3)}) {
    Wall r = wl;
    r.mu_r = 0.1;
    w.add_wall(r);
  }
  std::mt19937_64 rng(424242ull);
  const int cols = static_cast<int>(width / spacing) - 1;
  for (int placed = 0, row = 0; placed < 600; ++row)
    for (int col = 0; col < cols && placed < 600; ++col, ++placed) {
      const double u = unit(rng);
      const double r = radii[u < 0.766 ? 0 : (u < 0.844 ? 1 : 2)];
      const double jx = (unit(rng) - 0.5) * (spacing - 2.0 * r);
      const double jy = (unit(rng) - 0.5) * (spacing - 2.0 * r);
      const std::size_t i = w.add_ball(spacing * (col + 1) + jx, spacing * (row + 0.5) + jy, r,
                                       material(1e7, 0.5, 0.7));
      w.set_ball_velocity(i, 0.2 * (unit(rng) - 0.5), 0.2 * (unit(rng) - 0.5), 50.0 * (unit(rng) - 0.5));
    }
  w.set_rolling_friction(0.3);
  w.step(800);
  return save(w);
}

}  // namespace

TEST(Rolling, SameHashForEveryThreadCountLaneSplitAndKernel) {
  static const std::string start = rolling_pack();
  struct Case {
    int threads;
    std::vector<double> shares;
    kernel::Kind kind;
  };
  const Case cases[] = {{1, {}, kernel::best_kind()},
                        {2, {}, kernel::best_kind()},
                        {3, {1.0, 2.0, 7.0}, kernel::best_kind()},
                        {2, {6.0, 1.0}, kernel::best_kind()},
                        {1, {}, kernel::Kind::scalar},
                        {2, {1.0, 3.0}, kernel::Kind::scalar}};
  std::uint64_t first = 0;
  for (const Case& c : cases) {
    World w;
    load(w, start);
    w.set_serial_below(0);
    w.set_threads(c.threads);
    w.set_lane_shares(c.shares);
    w.set_kernel_kind(c.kind);
    w.set_adaptive_threads(false);
    w.step(400);
    long rolling = 0;
    for (const auto& ct : w.contacts()) rolling += ct.mr != 0.0 ? 1 : 0;
    const std::uint64_t h = w.state_hash();
    std::printf("  %d threads, %s kernel: %016llx (%ld contacts with a rolling moment)\n",
                c.threads, kernel::name(c.kind), static_cast<unsigned long long>(h), rolling);
    EXPECT_GT(rolling, 100);
    if (&c == &cases[0]) first = h;
    EXPECT_EQ(h, first) << c.threads << " threads, " << kernel::name(c.kind);
  }
}
