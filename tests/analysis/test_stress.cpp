#include <gtest/gtest.h>

#include "analysis/bulk.h"
#include "analysis/stress.h"

using namespace scarp;
using namespace scarp::analysis;

namespace {

// A square packing of n x n disks of radius a (diameter d = 2a), centre (i d, j d).  Vertical
// contacts carry normal force fv(j) (between rows j and j+1) and shear fsv, horizontal ones
// normal fh(j) (in row j) and shear fsh.
struct Lattice {
  int n = 0;
  double a = 0, d = 0;
  std::vector<double> x, y, r;
  std::vector<ContactRecord> c;
  int id(int i, int j) const { return j * n + i; }
};

template <class FV, class FH>
Lattice lattice(int n, double a, FV fv, FH fh, double fsv = 0, double fsh = 0) {
  Lattice L;
  L.n = n;
  L.a = a;
  L.d = 2 * a;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      L.x.push_back(i * L.d);
      L.y.push_back(j * L.d);
      L.r.push_back(a);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (j + 1 < n) {  // vertical: i below, j above
        ContactRecord k;
        k.i = L.id(i, j);
        k.j = L.id(i, j + 1);
        k.nx = 0;
        k.ny = 1;
        k.lx = 0;
        k.ly = L.d;
        k.cx = i * L.d;
        k.cy = j * L.d + a;
        k.fn = fv(j);
        k.fs = fsv;
        L.c.push_back(k);
      }
      if (i + 1 < n) {  // horizontal
        ContactRecord k;
        k.i = L.id(i, j);
        k.j = L.id(i + 1, j);
        k.nx = 1;
        k.ny = 0;
        k.lx = L.d;
        k.ly = 0;
        k.cx = i * L.d + a;
        k.cy = j * L.d;
        k.fn = fh(j);
        k.fs = fsh;
        L.c.push_back(k);
      }
    }
  return L;
}

}  // namespace

TEST(Stress, SquarePackingUnderUniformLoadIsForceOverDiameter) {
  const double a = 0.0015, Fv = 30.0, Fh = 9.0;
  const Lattice L = lattice(40, a, [&](int) { return Fv; }, [&](int) { return Fh; });
  const double d = L.d;
  // a square of 10 x 10 cells holding exactly 100 contacts of each orientation
  const Rect box{(10 - 0.25) * d, (20 - 0.25) * d, (10 - 0.25) * d, (20 - 0.25) * d};
  const StressTensor s = contact_stress(L.c, box);
  EXPECT_EQ(s.contacts, 200u);
  EXPECT_NEAR(s.yy_Pa, Fv / d, 1e-9 * Fv / d);
  EXPECT_NEAR(s.xx_Pa, Fh / d, 1e-9 * Fv / d);
  EXPECT_NEAR(s.xy_Pa, 0.0, 1e-9);
  EXPECT_NEAR(s.yx_Pa, 0.0, 1e-9);
  EXPECT_NEAR(s.mean_Pa(), 0.5 * (Fv + Fh) / d, 1e-6);
  EXPECT_NEAR(s.max_shear_Pa(), 0.5 * (Fv - Fh) / d, 1e-6);
  EXPECT_NEAR(s.major_angle_deg(), 90.0, 1e-9);
  // the contact-point circle and the PFC measurement circle, well inside the packing
  const Circle c{20 * d + 0.3 * a, 20 * d - 0.2 * a, 8 * d};
  const StressTensor sc = contact_stress(L.c, c);
  EXPECT_NEAR(sc.yy_Pa, Fv / d, 0.03 * Fv / d);
  EXPECT_NEAR(sc.xx_Pa, Fh / d, 0.03 * Fh / d);
  const StressTensor sp = pfc_circle_stress(L.c, L.x, L.y, L.r, c);
  EXPECT_NEAR(sp.yy_Pa, Fv / d, 0.03 * Fv / d);
  EXPECT_NEAR(sp.xx_Pa, Fh / d, 0.03 * Fh / d);
}

TEST(Stress, ShearForcesGiveTheShearStressWithTheDocumentedSigns) {
  // vertical contacts: t = (-1, 0), F on the upper ball = (-fs, fn): sigma_xy = -fs / d;
  // horizontal contacts: t = (0, 1), F on the right ball = (fn, fs): sigma_yx = fs / d.
  const double a = 0.001, tau = 5000.0;
  const double d = 2 * a;
  const Lattice L = lattice(30, a, [](int) { return 10.0; }, [](int) { return 10.0; },
                            -tau * d, tau * d);
  const Rect box{(5 - 0.25) * d, (25 - 0.25) * d, (5 - 0.25) * d, (25 - 0.25) * d};
  const StressTensor s = contact_stress(L.c, box);
  EXPECT_NEAR(s.xy_Pa, tau, 1e-9 * tau);
  EXPECT_NEAR(s.yx_Pa, tau, 1e-9 * tau);
  EXPECT_NEAR(s.shear_sym_Pa(), tau, 1e-9 * tau);
  EXPECT_NEAR(s.major_angle_deg(), 45.0, 1e-6);  // equal normal stresses, positive shear
  const Circle c{15 * d, 15 * d, 6 * d};
  EXPECT_NEAR(pfc_circle_stress(L.c, L.x, L.y, L.r, c).shear_sym_Pa(), tau, 0.04 * tau);
}

TEST(Stress, WallContactsCountWithTheirHalfBranch) {
  // k x k disks filling a box exactly, walls on all four sides carrying the same forces as the
  // interior contacts: the box average is F/d exactly (the wall contacts' half branches make up
  // for the missing neighbours).
  const int k = 8;
  const double a = 0.002, d = 2 * a, Fv = 12.0, Fh = 4.0;
  Lattice L = lattice(k, a, [&](int) { return Fv; }, [&](int) { return Fh; });
  auto wall = [&](int ball, double nx, double ny, double f) {
    ContactRecord w;
    w.i = ball;
    w.j = -1;
    w.nx = nx;  // from the wall to the ball
    w.ny = ny;
    w.cx = L.x[static_cast<std::size_t>(ball)] - nx * a;
    w.cy = L.y[static_cast<std::size_t>(ball)] - ny * a;
    w.lx = w.cx - L.x[static_cast<std::size_t>(ball)];
    w.ly = w.cy - L.y[static_cast<std::size_t>(ball)];
    w.fn = f;
    L.c.push_back(w);
  };
  for (int i = 0; i < k; ++i) {
    wall(L.id(i, 0), 0, 1, Fv);       // floor
    wall(L.id(i, k - 1), 0, -1, Fv);  // lid
    wall(L.id(0, i), 1, 0, Fh);       // left wall
    wall(L.id(k - 1, i), -1, 0, Fh);  // right wall
  }
  const Rect box{-a, (k - 1) * d + a, -a, (k - 1) * d + a};
  const StressTensor s = contact_stress(L.c, box);
  EXPECT_NEAR(s.yy_Pa, Fv / d, 1e-9 * Fv / d);
  EXPECT_NEAR(s.xx_Pa, Fh / d, 1e-9 * Fv / d);
  // a single ball pressed on the floor by W: compression, W a / A
  std::vector<ContactRecord> one(1);
  one[0].i = 0;
  one[0].j = -1;
  one[0].ny = 1;
  one[0].cy = 0;
  one[0].ly = -a;
  one[0].fn = 2.0;
  const Circle c{0, 0, 0.01};
  EXPECT_NEAR(contact_stress(one, c).yy_Pa, 2.0 * a / c.area_m2(), 1e-9);
  std::vector<double> bx = {0}, by = {a}, br = {a};
  const StressTensor p = pfc_circle_stress(one, bx, by, br, c);
  EXPECT_NEAR(p.yy_Pa, solid_fraction(bx, by, br, c) / (kPi * a * a) * 2.0 * a, 1e-9);
  EXPECT_GT(p.yy_Pa, 0.0);
}

TEST(Stress, VerticalProfileMatchesGeostaticAndK0) {
  // a square packing under self weight at N g: the contact between rows j and j+1 carries the
  // weight of the (n-1-j) balls above; horizontal contacts carry K0 sigma_v d.
  const int n = 60;
  const double a = 0.0015, d = 2 * a, rho = 1850.0, N = 40.0, K0 = 0.4;
  const double w = rho * kPi * a * a * kStandardGravity * N;  // weight of one ball
  const Lattice L = lattice(
      n, a, [&](int j) { return (n - 1 - j) * w; },
      [&](int j) { return K0 * ((n - 1 - j) * d + a) * w / d; });
  const double gamma = unit_weight_kN_m3(rho, kPi / 4.0);  // solid fraction of the packing
  const double surface = (n - 1) * d + a;
  const std::vector<double> ys = {0.03, 0.06, 0.09, 0.12, 0.15};
  const std::vector<double> one = {30 * d}, three = {14 * d, 30 * d, 46 * d};
  for (StressMethod m : {StressMethod::PfcCircle, StressMethod::ContactPoint}) {
    for (const auto* cols : {&one, &three}) {
      const auto prof = vertical_stress_profile(L.c, L.x, L.y, L.r, *cols, ys, 8 * d, surface,
                                                gamma, N, m);
      ASSERT_EQ(prof.size(), ys.size());
      for (const StressSample& s : prof) {
        EXPECT_NEAR(s.depth_m, surface - s.y_m, 1e-15);
        EXPECT_NEAR(s.geostatic_kPa, gamma * N * s.depth_m, 1e-12);
        EXPECT_NEAR(s.sigma_v_kPa, s.geostatic_kPa, 0.04 * s.geostatic_kPa);
        EXPECT_NEAR(s.K0, K0, 0.04);
        EXPECT_NEAR(s.tau_kPa, 0.0, 1e-9);
      }
    }
    // several columns: the mean of the single-column tensors, contacts summed
    const auto all = vertical_stress_profile(L.c, L.x, L.y, L.r, three, ys, 8 * d, surface,
                                             gamma, N, m);
    for (std::size_t k = 0; k < ys.size(); ++k) {
      double sv = 0, sh = 0;
      std::size_t nc = 0;
      for (double xc : three) {
        const std::vector<double> c1 = {xc};
        const auto p = vertical_stress_profile(L.c, L.x, L.y, L.r, c1, ys, 8 * d, surface,
                                               gamma, N, m);
        sv += p[k].sigma_v_kPa / 3;
        sh += p[k].sigma_h_kPa / 3;
        nc += p[k].contacts;
      }
      EXPECT_NEAR(all[k].sigma_v_kPa, sv, 1e-9 * sv);
      EXPECT_NEAR(all[k].sigma_h_kPa, sh, 1e-9 * sh);
      EXPECT_NEAR(all[k].K0, sh / sv, 1e-9);
      EXPECT_EQ(all[k].contacts, nc);
    }
  }
  EXPECT_THROW(vertical_stress_profile(L.c, L.x, L.y, L.r, {}, ys, 8 * d, surface, gamma, N),
               std::invalid_argument);
}

TEST(StressProfile, ElevationsFromBelowTheSurfaceToAboveTheBase) {
  // surface 0.2 m, circles of 0.01 m: centres 0.19 .. 0.01, top first, evenly spaced
  const std::vector<double> y = profile_elevations(0.2, 0.01, 5);
  ASSERT_EQ(y.size(), 5u);
  EXPECT_DOUBLE_EQ(y.front(), 0.19);
  EXPECT_NEAR(y.back(), 0.01, 1e-15);
  for (std::size_t k = 1; k < y.size(); ++k) EXPECT_NEAR(y[k - 1] - y[k], 0.045, 1e-15);
  EXPECT_EQ(profile_elevations(0.2, 0.01, 1), std::vector<double>{0.1});  // one: the middle
  // a bed thinner than two radii: every circle at one radius
  for (double v : profile_elevations(0.015, 0.01, 3)) EXPECT_DOUBLE_EQ(v, 0.01);
}

TEST(StressProfile, SummaryUsesTheDeepSamplesOnly) {
  auto sample = [](double depth, double sv, double geo, double k0) {
    StressSample s;
    s.depth_m = depth, s.sigma_v_kPa = sv, s.geostatic_kPa = geo, s.K0 = k0;
    return s;
  };
  const std::vector<StressSample> s = {
      sample(0.005, 100.0, 1.0, 9.0),   // too shallow: left out
      sample(0.02, 11.0, 10.0, 0.4),    // +10 %, +1 kPa
      sample(0.05, 18.0, 20.0, 0.6),    // -10 %, -2 kPa
      sample(0.08, kNaN, 30.0, 0.5),    // no sigma_v: left out
      sample(0.09, 30.0, 0.0, 0.5),     // no geostatic stress: left out
  };
  const ProfileSummary p = summarize_profile(s, 0.02);
  EXPECT_EQ(p.samples, 2u);
  EXPECT_DOUBLE_EQ(p.K0, 0.5);
  EXPECT_NEAR(p.error_rel, 0.1, 1e-12);
  EXPECT_NEAR(p.error_kPa, std::sqrt((1.0 + 4.0) / 2.0), 1e-12);
  const ProfileSummary none = summarize_profile(s, 1.0);
  EXPECT_EQ(none.samples, 0u);
  EXPECT_TRUE(std::isnan(none.K0) && std::isnan(none.error_rel) && std::isnan(none.error_kPa));
}
