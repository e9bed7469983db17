#include <gtest/gtest.h>

#include "analysis/consolidation.h"

using namespace scarp::analysis;

namespace {
constexpr double kGamma = 15.35, kH = 0.2, kB = 4631, kM = 0.4;
const std::vector<double> kG = {1, 10, 20, 30, 40, 50, 60, 70, 80};
}  // namespace

TEST(Consolidation, Eq2ReproducesTheMeasuredTable) {
  // MODEL.md section 7: settlement relative to 1 g, mm (10 g is 0.16649: the table's 0.167 is
  // a double rounding, hence 6e-4 mm rather than 5e-4)
  const std::vector<double> table = {0.0, 0.167, 0.281, 0.374, 0.455, 0.528, 0.596, 0.659, 0.718};
  for (std::size_t k = 0; k < kG.size(); ++k)
    EXPECT_NEAR(1e3 * eq2_settlement_relative_m(kG[k], kGamma, kH, kB, kM), table[k], 6e-4)
        << kG[k] << " g";
  // Eq. 2 itself at mid-depth, 80 g: sigma = 15.35 * 80 * 0.1 = 122.8 kPa
  EXPECT_NEAR(overburden_kPa(kGamma, 80, 0.1), 122.8, 1e-12);
  EXPECT_NEAR(eq2_modulus_kPa(122.8, kB, kM), kB * std::pow(122.8, 0.4), 1e-9);
  // s = H sigma / M
  EXPECT_NEAR(eq2_settlement_m(80, kGamma, kH, kB, kM),
              kH * 122.8 / eq2_modulus_kPa(122.8, kB, kM), 1e-15);
}

TEST(Consolidation, FitRecoversKnownBAndM) {
  for (auto [B, m] : {std::pair{4631.0, 0.4}, std::pair{2500.0, 0.55}, std::pair{8000.0, 0.25}}) {
    std::vector<double> s;
    for (double N : kG) s.push_back(eq2_settlement_relative_m(N, kGamma, kH, B, m));
    const Eq2Fit f = fit_eq2(kG, s, kGamma, kH);
    ASSERT_TRUE(f.ok);
    EXPECT_NEAR(f.m, m, 1e-6);
    EXPECT_NEAR(f.B_kPa, B, 1e-4 * B);
    EXPECT_LT(f.rms_m, 1e-9);
    // absolute settlements (reference_g <= 0)
    std::vector<double> sa;
    for (double N : kG) sa.push_back(eq2_settlement_m(N, kGamma, kH, B, m));
    const Eq2Fit fa = fit_eq2(kG, sa, kGamma, kH, 0.0);
    EXPECT_NEAR(fa.m, m, 1e-6);
    EXPECT_NEAR(fa.B_kPa, B, 1e-4 * B);
  }
  // with a gap and too few points
  std::vector<double> s;
  for (double N : kG) s.push_back(eq2_settlement_relative_m(N, kGamma, kH, kB, kM));
  s[3] = kNaN;
  EXPECT_NEAR(fit_eq2(kG, s, kGamma, kH).m, kM, 1e-6);
  std::vector<double> g2 = {1, 10}, s2 = {0, 1e-4};
  EXPECT_FALSE(fit_eq2(g2, s2, kGamma, kH).ok);
}

TEST(Consolidation, ModulusPowerLawFit) {
  std::vector<double> sig, M;
  for (double v : {10.0, 20.0, 50.0, 100.0, 150.0}) {
    sig.push_back(v);
    M.push_back(eq2_modulus_kPa(v, kB, kM));
  }
  const PowerLawFit f = fit_modulus_power_law(sig, M);
  ASSERT_TRUE(f.ok);
  EXPECT_NEAR(f.B_kPa, kB, 1e-8 * kB);
  EXPECT_NEAR(f.m, kM, 1e-12);
  EXPECT_LT(f.rms_kPa, 1e-6);
}

TEST(Consolidation, SettlementErrorMetric) {
  const std::vector<double> meas = {0.0, 3e-4, 4e-4};
  const std::vector<double> num = {0.0, 4e-4, 4e-4};
  const CurveError e = settlement_error(num, meas);
  EXPECT_EQ(e.points, 3u);
  EXPECT_NEAR(e.rms_m, 1e-4 / std::sqrt(3.0), 1e-18);
  EXPECT_NEAR(e.rms_mm, 0.1 / std::sqrt(3.0), 1e-15);
  EXPECT_NEAR(e.relative, (1e-4 / std::sqrt(3.0)) / std::sqrt((9e-8 + 16e-8) / 3.0), 1e-12);
  EXPECT_DOUBLE_EQ(e.max_abs_m, 1e-4);
  EXPECT_NEAR(settlement_error(meas, meas).rms_m, 0.0, 0.0);
}

TEST(Consolidation, SettlementsFromSurfacesOverTheCentralPart) {
  // bed from -0.15 to 0.85: the central 60 % is [0.05, 0.65]; wall effects outside it
  const auto x = uniform_samples(-0.15, 0.85, 0.01);
  std::vector<std::vector<double>> surf;
  for (double drop : {0.0, 1e-4, 3e-4}) {
    std::vector<double> y;
    for (double v : x) y.push_back(v < 0.04 || v > 0.66 ? 0.2 + 0.01 : 0.2 - drop);
    surf.push_back(y);
  }
  surf[2][40] = kNaN;  // a gap is skipped
  EXPECT_NEAR(mean_surface_elevation_m(x, surf[1], -0.15, 0.85, 0.6), 0.2 - 1e-4, 1e-15);
  const auto s = settlements_m(x, surf, 0, -0.15, 0.85, 0.6);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_NEAR(s[0], 0.0, 0.0);
  EXPECT_NEAR(s[1], 1e-4, 1e-15);
  EXPECT_NEAR(s[2], 3e-4, 1e-15);
  EXPECT_THROW(mean_surface_elevation_m(x, surf[0], -0.15, 0.85, 0.0), std::invalid_argument);
  EXPECT_THROW(settlements_m(x, surf, 3, -0.15, 0.85), std::invalid_argument);
}

TEST(Consolidation, ConstrainedModulusFromSettlement) {
  // the measured bed at 80 g: eps = s / H with s from Eq. 2 gives back M = B sigma^m
  const double s = eq2_settlement_m(80, kGamma, kH, kB, kM);
  const double eps = vertical_strain(kH, kH - s);
  EXPECT_NEAR(eps, s / kH, 1e-15);
  const double sigma = overburden_kPa(kGamma, 80, kH / 2);
  EXPECT_NEAR(constrained_modulus_kPa(sigma, eps), eq2_modulus_kPa(sigma, kB, kM), 1e-6);
  EXPECT_NEAR(slab_modulus_kPa(sigma, s, kH), eq2_modulus_kPa(sigma, kB, kM), 1e-6);
  // tangent moduli of a linear material are its modulus
  const std::vector<double> sg = {10, 20, 40}, ep = {0.001, 0.002, 0.004};
  const auto t = tangent_moduli(sg, ep);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[0].M_kPa, 10000, 1e-9);
  EXPECT_NEAR(t[1].sigma_kPa, 30, 1e-12);
  EXPECT_NEAR(t[1].M_kPa, 10000, 1e-9);
}

TEST(Consolidation, SlabModuliOfALinearBed) {
  // linear material M under self weight from 1 g to 40 g: a point at height y settles by
  // u(y) = gamma dN / M (H y - y^2 / 2); every slab's secant modulus is M
  const double M = 12000.0, dN = 39.0;
  auto u = [&](double y) { return kGamma * dN / M * (kH * y - 0.5 * y * y); };
  std::vector<double> y0, y1;
  for (int k = 1; k <= 9; ++k) {
    y0.push_back(0.02 * k);
    y1.push_back(0.02 * k - u(0.02 * k));
  }
  const auto s = slab_moduli(y0, y1, kH, kH - u(kH), kGamma, 40.0);
  ASSERT_EQ(s.size(), 10u);  // base..layer 1, ..., layer 9..surface
  for (const SlabModulus& m : s) EXPECT_NEAR(m.M_kPa, M, 1e-6 * M);
  EXPECT_NEAR(s[0].mid_depth_m, 0.19, 1e-15);
  EXPECT_NEAR(s.back().delta_sigma_kPa, kGamma * dN * 0.01, 1e-12);
  std::vector<double> bad = {0.1, 0.05};
  EXPECT_THROW(slab_moduli(bad, bad, kH, kH, kGamma, 40), std::invalid_argument);
}

// H = 0.2 m; from 10 to 20 kPa the surface settles 1 mm more (M = 10 / (0.001 / 0.2) = 2000
// kPa), Eq. 2 0.5 mm (4000), the marker 2 mm (1000); from the first level (5 kPa, settlement
// 0 by definition) the surface's 3 mm give a secant 15 / 0.015 = 1000 kPa.
TEST(Consolidation, LevelModuliAreEquationOneBetweenLevels) {
  const LevelState first{5, 0, 0, 0}, prev{10, 0.002, 0.001, 0.001}, now{20, 0.003, 0.0015, 0.003};
  const LevelModuli m = level_moduli(first, prev, now, 0.2);
  EXPECT_DOUBLE_EQ(m.sigma_kPa, 15);
  EXPECT_NEAR(m.M_kPa, 2000, 1e-9);
  EXPECT_NEAR(m.M_eq2_kPa, 4000, 1e-9);
  EXPECT_NEAR(m.M_marker_kPa, 1000, 1e-9);
  EXPECT_NEAR(m.M_secant_kPa, 1000, 1e-9);
}
