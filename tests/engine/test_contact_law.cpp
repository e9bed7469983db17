// Unit tests of the PFC linear contact law parts (src/engine/contact_law.h).  Every expected
// value is worked out by hand from the law's definition.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "engine/contact_law.h"

namespace law = scarp::law;

TEST(ContactLaw, SeriesStiffness) {
  // 1/K = 1/a + 1/b
  EXPECT_DOUBLE_EQ(law::series(1e7, 1e7), 0.5e7);
  EXPECT_DOUBLE_EQ(law::series(2e7, 1e7), 2e14 / 3e7);
  EXPECT_DOUBLE_EQ(law::series(3.0, 6.0), 2.0);
  EXPECT_DOUBLE_EQ(law::series(6.0, 3.0), 2.0);  // symmetric
  // A 6e12 N/m wall in series with a 1e7 N/m ball: 1e7 / (1 + 1e7/6e12), ~ the ball's own.
  const double k = law::series(1e7, 6e12);
  EXPECT_NEAR(k, 1e7 / (1.0 + 1e7 / 6e12), 1e-6);
  EXPECT_LT(k, 1e7);
  EXPECT_GT(k, 1e7 * (1.0 - 2e-6));
  // Zero stiffness on either side: no contact stiffness (and no division by zero).
  EXPECT_EQ(law::series(0.0, 1e7), 0.0);
  EXPECT_EQ(law::series(1e7, 0.0), 0.0);
  EXPECT_EQ(law::series(0.0, 0.0), 0.0);
}

TEST(ContactLaw, FrictionIsTheMinimum) {
  EXPECT_EQ(law::pair_friction(0.73, 0.0), 0.0);
  EXPECT_EQ(law::pair_friction(0.0, 0.73), 0.0);
  EXPECT_EQ(law::pair_friction(0.73, 0.5), 0.5);
  EXPECT_EQ(law::pair_friction(0.5, 0.73), 0.5);
  EXPECT_EQ(law::pair_friction(0.73, 0.73), 0.73);
}

TEST(ContactLaw, NormalForceLinearNoTension) {
  EXPECT_DOUBLE_EQ(law::normal_force(1e7, 1e-6), 10.0);
  EXPECT_DOUBLE_EQ(law::normal_force(5e6, 2e-5), 100.0);
  EXPECT_EQ(law::normal_force(1e7, 0.0), 0.0);    // just touching: no force
  EXPECT_EQ(law::normal_force(1e7, -1e-6), 0.0);  // gap: no tension
  EXPECT_EQ(law::normal_force(1e7, -1.0), 0.0);
}

TEST(ContactLaw, ShearForceIncrementAndCoulombCap) {
  const double ks = 1e6, mu = 0.5, fn = 10.0;  // cap 5 N
  // Elastic: dFs = -ks dUs.
  EXPECT_DOUBLE_EQ(law::shear_force(0.0, ks, 1e-6, mu, fn), -1.0);
  EXPECT_DOUBLE_EQ(law::shear_force(2.0, ks, -1e-6, mu, fn), 3.0);
  EXPECT_DOUBLE_EQ(law::shear_force(2.0, ks, 0.0, mu, fn), 2.0);
  // Exactly at the cap stays at the cap.
  EXPECT_DOUBLE_EQ(law::shear_force(0.0, ks, -5e-6, mu, fn), 5.0);
  // Beyond the cap: slip, |Fs| = mu Fn with the sign of the trial force.
  EXPECT_DOUBLE_EQ(law::shear_force(4.0, ks, -1e-5, mu, fn), 5.0);
  EXPECT_DOUBLE_EQ(law::shear_force(-4.0, ks, 1e-5, mu, fn), -5.0);
  // A stored force larger than a reduced cap (Fn dropped) is cut back to the new cap.
  EXPECT_DOUBLE_EQ(law::shear_force(5.0, ks, 0.0, mu, 2.0), 1.0);
  EXPECT_DOUBLE_EQ(law::shear_force(-5.0, ks, 0.0, mu, 2.0), -1.0);
  // No friction or no normal force: no shear force at all.
  EXPECT_EQ(law::shear_force(3.0, ks, 1e-6, 0.0, fn), 0.0);
  EXPECT_EQ(law::shear_force(3.0, ks, 1e-6, mu, 0.0), 0.0);
  // |Fs| <= mu Fn over a sweep of trial forces.
  for (int a = -50; a <= 50; ++a)
    for (int b = -50; b <= 50; ++b) {
      const double fs0 = 0.3 * a, dus = 2e-7 * b, f = 0.37 * (a + 50);
      const double fs = law::shear_force(fs0, ks, dus, mu, f);
      EXPECT_LE(std::fabs(fs), mu * f);
      const double trial = fs0 - ks * dus;
      if (std::fabs(trial) <= mu * f) EXPECT_EQ(fs, trial);
      else EXPECT_EQ(fs, std::copysign(mu * f, trial));
    }
}

TEST(ContactLaw, SignWithZero) {
  EXPECT_EQ(law::sign0(3.5), 1.0);
  EXPECT_EQ(law::sign0(1e-300), 1.0);
  EXPECT_EQ(law::sign0(-2.0), -1.0);
  EXPECT_EQ(law::sign0(-1e-300), -1.0);
  EXPECT_EQ(law::sign0(0.0), 0.0);
  EXPECT_EQ(law::sign0(-0.0), 0.0);
}

TEST(ContactLaw, LocalDamping) {
  // F_d = -alpha |F| sign(v): opposes the motion, proportional to |F| whatever F's direction.
  EXPECT_DOUBLE_EQ(law::locally_damped(10.0, 1.0, 0.7), 3.0);     // F along v: reduced
  EXPECT_DOUBLE_EQ(law::locally_damped(10.0, -1.0, 0.7), 17.0);   // F against v: increased
  EXPECT_DOUBLE_EQ(law::locally_damped(-10.0, 1.0, 0.7), -17.0);
  EXPECT_DOUBLE_EQ(law::locally_damped(-10.0, -1.0, 0.7), -3.0);
  EXPECT_EQ(law::locally_damped(10.0, 0.0, 0.7), 10.0);   // v = 0: sign(0) = 0, no damping
  EXPECT_EQ(law::locally_damped(10.0, 5.0, 0.0), 10.0);   // alpha = 0: undamped, exactly
  EXPECT_EQ(law::locally_damped(0.0, 5.0, 0.7), 0.0);     // no force, no damping force
  // Only the sign of v matters, not its size.
  EXPECT_EQ(law::locally_damped(4.0, 1e-12, 0.25), law::locally_damped(4.0, 1e12, 0.25));
  EXPECT_DOUBLE_EQ(law::locally_damped(4.0, 1e-12, 0.25), 3.0);
}

TEST(ContactLaw, CriticalStep) {
  EXPECT_DOUBLE_EQ(law::critical_step(4.0, 1.0), 2.0);
  EXPECT_DOUBLE_EQ(law::critical_step(1e-2, 1e6), 1e-4);
  EXPECT_TRUE(std::isinf(law::critical_step(1.0, 0.0)));
}

TEST(ContactLaw, ClosestPointOnSegment) {
  double cx = 0, cy = 0;
  // interior projection on a horizontal segment
  law::closest_on_segment(0, 0, 4, 0, 1.5, 2.0, cx, cy);
  EXPECT_DOUBLE_EQ(cx, 1.5);
  EXPECT_DOUBLE_EQ(cy, 0.0);
  // interior projection on a 45 degree segment: (2,0) projects to (1,1)
  law::closest_on_segment(0, 0, 2, 2, 2, 0, cx, cy);
  EXPECT_DOUBLE_EQ(cx, 1.0);
  EXPECT_DOUBLE_EQ(cy, 1.0);
  // beyond the first end: the endpoint a
  law::closest_on_segment(0, 0, 4, 0, -1.0, 3.0, cx, cy);
  EXPECT_EQ(cx, 0.0);
  EXPECT_EQ(cy, 0.0);
  // beyond the second end: the endpoint b
  law::closest_on_segment(0, 0, 4, 0, 7.0, -2.0, cx, cy);
  EXPECT_EQ(cx, 4.0);
  EXPECT_EQ(cy, 0.0);
  // beyond an end of a sloped segment, with the segment given the other way round
  law::closest_on_segment(3, 4, 1, 1, 0, 0, cx, cy);
  EXPECT_EQ(cx, 1.0);
  EXPECT_EQ(cy, 1.0);
  law::closest_on_segment(3, 4, 1, 1, 4, 6, cx, cy);
  EXPECT_EQ(cx, 3.0);
  EXPECT_EQ(cy, 4.0);
  // exactly above an endpoint
  law::closest_on_segment(0, 0, 4, 0, 4.0, 1.0, cx, cy);
  EXPECT_DOUBLE_EQ(cx, 4.0);
  EXPECT_DOUBLE_EQ(cy, 0.0);
  // a point on the segment is its own closest point
  law::closest_on_segment(0, 0, 4, 2, 2, 1, cx, cy);
  EXPECT_DOUBLE_EQ(cx, 2.0);
  EXPECT_DOUBLE_EQ(cy, 1.0);
  // degenerate segment: the single point
  law::closest_on_segment(1, 2, 1, 2, 5, 5, cx, cy);
  EXPECT_EQ(cx, 1.0);
  EXPECT_EQ(cy, 2.0);
}
