// Eq. 13's depth stiffness and the scale that holds kappa = Kn / (p t) at another g-level's
// value (fault.kappa_as_at_g), against their closed forms.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/stiffness.h"

using namespace scarp;

TEST(Stiffness, Eq13AtADepthAndGLevel) {
  DepthStiffness law;  // Kn0 = 0.5e7 N/m, m = 0.4, D_ref = 10 mm, floor 2.98 mm
  EXPECT_DOUBLE_EQ(depth_kn(law, 0.010, 1.0), 0.5e7);
  EXPECT_NEAR(depth_kn(law, 0.100, 80.0), 0.5e7 * std::pow(800.0, 0.4), 1e-6);
  EXPECT_DOUBLE_EQ(depth_kn(law, 0.001, 1.0), depth_kn(law, law.depth_floor, 1.0));  // the floor
  law.stress_dependent = false;
  EXPECT_EQ(depth_kn(law, 0.100, 80.0), law.kn0);
}

TEST(Stiffness, KappaHoldingScale) {
  DepthStiffness law;
  // kn ~ (N D)^m and p ~ N: kappa ~ N^(m - 1), so the scale is (N / g_ref)^(1 - m)
  EXPECT_NEAR(kappa_holding_scale(law, 0.1, 1.0, 80.0), std::pow(80.0, 0.6), 1e-12 * std::pow(80.0, 0.6));
  EXPECT_NEAR(kappa_holding_scale(law, 0.1, 40.0, 80.0), std::pow(2.0, 0.6), 1e-12);
  EXPECT_NEAR(kappa_holding_scale(law, 0.1, 80.0, 1.0), std::pow(80.0, -0.6), 1e-12);
  EXPECT_EQ(kappa_holding_scale(law, 0.1, 40.0, 40.0), 1.0);  // exactly: the plain run
  // the scale makes kappa(N) = kappa(g_ref): kn_scaled(N) / N = kn(g_ref) / g_ref
  const double s = kappa_holding_scale(law, 0.1, 1.0, 80.0);
  EXPECT_NEAR(s * depth_kn(law, 0.1, 80.0) / 80.0, depth_kn(law, 0.1, 1.0), 1e-9 * depth_kn(law, 0.1, 1.0));
  law.exponent = 0.0;  // no stress dependence in the law: the scale is N / g_ref
  EXPECT_NEAR(kappa_holding_scale(law, 0.1, 1.0, 80.0), 80.0, 1e-12);
  law.exponent = 0.4;
  law.stress_dependent = false;
  EXPECT_NEAR(kappa_holding_scale(law, 0.1, 2.0, 80.0), 40.0, 1e-12);
}
