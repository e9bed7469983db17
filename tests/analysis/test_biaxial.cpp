// The biaxial test's measures on constructed curves with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "analysis/biaxial.h"

using namespace scarp::analysis;

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;

// sigma3 = 100 kPa.  Deviator E eps_1 (E = 10 MPa) to a peak at eps_1 = 0.02, then down
// linearly to 100 kPa at 0.05 and constant to 0.15.  Lateral strain -nu eps_1 (nu = 0.3) to
// 0.012, then slope -1.2 (d eps_v / d eps_1 = -0.2: dilating) to the end.
std::vector<BiaxialPoint> constructed_curve(double end = 0.15) {
  const double E = 10e6, nu = 0.3, s3 = 100e3;
  std::vector<BiaxialPoint> c;
  for (int k = 0; k * 1e-3 <= end + 1e-12; ++k) {
    const double e1 = k * 1e-3;
    const double q = e1 <= 0.02 ? E * e1 : (e1 <= 0.05 ? 200e3 - 100e3 * (e1 - 0.02) / 0.03 : 100e3);
    const double e3 = e1 <= 0.012 ? -nu * e1 : -nu * 0.012 - 1.2 * (e1 - 0.012);
    c.push_back({e1, e3, s3 + q, s3});
  }
  return c;
}
}  // namespace

TEST(Biaxial, MobilisedFrictionAndDilationAngles) {
  EXPECT_NEAR(mobilised_friction_deg(300e3, 100e3), 30.0, 1e-12);
  EXPECT_NEAR(mobilised_friction_deg(1.0, 1.0), 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(mobilised_friction_deg(0.0, 0.0)));
  EXPECT_NEAR(dilation_angle_deg(0.0), 0.0, 1e-12);
  EXPECT_NEAR(dilation_angle_deg(-0.2), std::asin(0.2 / 2.2) * kDeg, 1e-12);  // dilating: > 0
  EXPECT_LT(dilation_angle_deg(0.1), 0.0);                                     // contracting
  EXPECT_TRUE(std::isnan(dilation_angle_deg(2.0)));
}

TEST(Biaxial, StrengthOfAConstructedCurve) {
  const auto c = constructed_curve();
  const BiaxialStrength s = biaxial_strength(c);
  EXPECT_TRUE(s.missing.empty());
  EXPECT_NEAR(s.peak_friction_deg, 30.0, 1e-9);  // (300 - 100) / (300 + 100) = 1/2
  EXPECT_NEAR(s.peak_axial_strain, 0.02, 1e-12);
  EXPECT_NEAR(s.critical_friction_deg, std::asin(100.0 / 300.0) * kDeg, 1e-9);
  EXPECT_NEAR(s.dvol_daxial_at_peak, -0.2, 1e-9);
  EXPECT_NEAR(s.dilation_deg_at_peak, std::asin(0.2 / 2.2) * kDeg, 1e-7);
  EXPECT_NEAR(s.E50_Pa, 10e6, 1e-3);
  EXPECT_NEAR(s.poisson, 0.3, 1e-9);
}

TEST(Biaxial, WhatACurveCannotGiveIsMissingWithItsReason) {
  const BiaxialStrength s = biaxial_strength(constructed_curve(0.03));
  EXPECT_TRUE(std::isnan(s.critical_friction_deg));
  ASSERT_EQ(s.missing.size(), 1u);
  EXPECT_NE(s.missing[0].find("critical_friction_deg"), std::string::npos);
  EXPECT_NEAR(s.peak_friction_deg, 30.0, 1e-9);  // the rest is still measured
  const std::vector<BiaxialPoint> two = {{0, 0, 1, 1}, {0.01, 0, 2, 1}};
  const BiaxialStrength t = biaxial_strength(two);
  EXPECT_TRUE(std::isnan(t.peak_friction_deg));
  EXPECT_EQ(t.missing.size(), 5u);
  // a flat deviator: no E50
  const std::vector<BiaxialPoint> flat = {{0, 0, 1e5, 1e5}, {0.01, 0, 1e5, 1e5}, {0.02, 0, 1e5, 1e5}};
  EXPECT_TRUE(std::isnan(biaxial_strength(flat).E50_Pa));
}

TEST(Biaxial, MohrCoulombEnvelopeThroughConstructedCircles) {
  const double phi = 35.0 / kDeg, c = 10e3;
  const double Kp = (1.0 + std::sin(phi)) / (1.0 - std::sin(phi));
  std::vector<double> s1, s3 = {25e3, 50e3, 100e3, 200e3};
  for (const double v : s3) s1.push_back(v * Kp + 2.0 * c * std::sqrt(Kp));
  const MohrCoulomb m = mohr_coulomb_fit(s1, s3);
  EXPECT_EQ(m.tests, 4);
  EXPECT_TRUE(m.missing.empty());
  EXPECT_NEAR(m.friction_deg, 35.0, 1e-9);
  EXPECT_NEAR(m.cohesion_Pa, c, 1e-6);
  const std::vector<double> one1 = {3e5}, one3 = {1e5};
  const MohrCoulomb n = mohr_coulomb_fit(one1, one3);
  EXPECT_TRUE(std::isnan(n.friction_deg));
  EXPECT_FALSE(n.missing.empty());
}
