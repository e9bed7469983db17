// The automatic time step's kernels (pair_kernel.h: pair_stiffness_*, min_step_squared_*):
// constructed answers, and the AVX2 versions bit-equal to the scalar references on random pairs
// and balls (with the non-touching, massless, fixed and NaN cases among them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "engine/contact_law.h"
#include "engine/pair_kernel.h"

using namespace scarp;
using kernel::Hot;

namespace {

Hot ball(double x, double y, double r, double kn, double ks) { return Hot{x, y, 0, 0, 0, r, kn, ks}; }

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST(StepKernel, PairStiffnessOfTouchingPairsOnly) {
  if (kernel::best_kind() != kernel::Kind::avx2) GTEST_SKIP() << "no AVX2 on this CPU (or SCARP_KERNEL=scalar)";
  // 0-1 overlap, 1-2 touch at exactly r1 + r2 (not touching: distance² >= (r1 + r2)²), 0-2 apart
  const std::vector<Hot> hot = {ball(0, 0, 1.0, 2e6, 1e6), ball(1.5, 0, 1.0, 6e6, 3e6),
                                ball(3.5, 0, 1.0, 4e6, 2e6)};
  const int pi[] = {0, 1, 0}, pj[] = {1, 2, 2};
  for (auto f : {kernel::pair_stiffness_scalar, kernel::pair_stiffness_avx2}) {
    double kn[3], ks[3], kr[3];
    f(hot.data(), pi, pj, nullptr, 0, 3, kn, ks, kr);
    EXPECT_EQ(kn[0], 2e6 * 6e6 / 8e6);  // in series
    EXPECT_EQ(ks[0], 1e6 * 3e6 / 4e6);
    EXPECT_EQ(kr[0], ks[0] * 0.25);     // R̄ = 1/2: ks R̄²
    for (int q = 1; q < 3; ++q) EXPECT_TRUE(kn[q] == 0 && ks[q] == 0 && kr[q] == 0) << q;
    // through a list, from an offset pair index, without the rolling part
    const unsigned list[] = {2, 0};
    f(hot.data(), pi, pj, list, 0, 2, kn, ks, nullptr);
    EXPECT_EQ(kn[0], 0.0);
    EXPECT_EQ(kn[1], 1.5e6);
  }
}

TEST(StepKernel, Avx2MatchesScalarBitForBit) {
  if (kernel::best_kind() != kernel::Kind::avx2) GTEST_SKIP() << "no AVX2 on this CPU (or SCARP_KERNEL=scalar)";
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const std::size_t n = 403;
  std::vector<Hot> hot(n);
  for (auto& h : hot) h = ball(u(rng) * 0.05, u(rng) * 0.05, 1e-3 + 1e-3 * u(rng), 1e6 * (1 + u(rng)), 3e5 * u(rng));
  hot[5].kn = hot[5].ks = 0.0;  // no stiffness: series gives 0
  hot[9].x = NAN;              // a NaN distance counts as touching
  std::vector<int> pi, pj;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; j += 1 + rng() % 17) pi.push_back(int(i)), pj.push_back(int(j));
  std::vector<unsigned> list;
  for (std::size_t k = 0; k < pi.size(); k += 1 + rng() % 3) list.push_back(unsigned(k));
  const std::size_t m = pi.size();
  std::vector<double> a(3 * m), b(3 * m);
  long touching = 0;
  const unsigned* const lists[] = {nullptr, list.data()};
  for (const unsigned* l : lists) {
    const std::size_t cnt = l ? list.size() - 1 : m - 3;  // counts that are not multiples of 4
    kernel::pair_stiffness_scalar(hot.data(), pi.data(), pj.data(), l, l ? 0 : 3, cnt, a.data(), a.data() + m, a.data() + 2 * m);
    kernel::pair_stiffness_avx2(hot.data(), pi.data(), pj.data(), l, l ? 0 : 3, cnt, b.data(), b.data() + m, b.data() + 2 * m);
    for (std::size_t q = 0; q < cnt; ++q)
      for (int c = 0; c < 3; ++c) {
        ASSERT_TRUE(same_bits(a[c * m + q], b[c * m + q])) << q << " " << c;
        touching += c == 0 && a[q] > 0;
      }
  }
  EXPECT_GT(touching, 100);  // the random pairs exercise both branches
  EXPECT_LT(touching, long(m));

  // the balls' part: random sums, some balls touching nothing (kt = 0), some fixed (inv_m = 0)
  std::vector<double> mass(n), inv_m(n), inv_i(n), r(n), kn(n), ks(n), kt(n), kr(n), km(n);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = hot[i].r, kn[i] = hot[i].kn, ks[i] = hot[i].ks;
    mass[i] = 1e-3 * (1 + u(rng)), inv_m[i] = i % 29 == 3 ? 0.0 : 1.0 / mass[i];
    inv_i[i] = 2.0 / (mass[i] * r[i] * r[i]);
    kt[i] = i % 7 == 0 ? 0.0 : 1e7 * u(rng), kr[i] = kt[i] / 3, km[i] = 1e-2 * u(rng);
  }
  // the rotational step (m / (2 kr) here) wins for about half the balls: kr from kt / 20 to 5 kt
  for (std::size_t i = 0; i < n; ++i) kr[i] = kt[i] * std::pow(10.0, 2.0 * u(rng) - 1.3);
  const double* const kms[] = {nullptr, km.data()};
  long rotational = 0;
  for (const double* kmp : kms) {
    const kernel::BallSteps bs{mass.data(), inv_m.data(), inv_i.data(), r.data(), kn.data(),
                               ks.data(),   kt.data(),    kr.data(),    kmp};
    for (std::size_t b0 : {0, 1, 2, 3})
      for (std::size_t b1 : {n, n - 1, n - 2, std::size_t{4}, b0})
        ASSERT_TRUE(same_bits(kernel::min_step_squared_scalar(bs, b0, b1),
                              kernel::min_step_squared_avx2(bs, b0, b1)))
            << b0 << " " << b1;
    // every 4-wide block and every 8-wide window alone: each ball's own step goes through the
    // vector path (the fallback to kn, ks, the fixed-ball mask, k_rot with and without km)
    for (std::size_t i = 0; i + 8 <= n; ++i) {
      ASSERT_TRUE(same_bits(kernel::min_step_squared_scalar(bs, i, i + 4),
                            kernel::min_step_squared_avx2(bs, i, i + 4))) << i;
      ASSERT_TRUE(same_bits(kernel::min_step_squared_scalar(bs, i, i + 8),
                            kernel::min_step_squared_avx2(bs, i, i + 8))) << i;
      const bool none = kt[i] == 0.0;
      const double k_rot = (none ? ks[i] : kr[i]) * r[i] * r[i] + (kmp ? km[i] : 0.0);
      rotational += inv_m[i] != 0.0 && law::critical_step_squared(1.0 / inv_i[i], k_rot) <
                                           law::critical_step_squared(mass[i], none ? kn[i] : kt[i]);
    }
    EXPECT_EQ(kernel::min_step_squared_avx2(bs, 5, 5), INFINITY);  // no ball
  }
  EXPECT_GT(rotational, 100);  // both parts of the step win often
  EXPECT_LT(rotational, 2 * long(n) - 100);
  kt[1] = 1e12, kr[1] = 0.0;  // this ball's translational step is now the smallest by far (no rotation)
  const kernel::BallSteps bs{mass.data(), inv_m.data(), inv_i.data(), r.data(), kn.data(),
                             ks.data(),   kt.data(),    kr.data(),    nullptr};
  EXPECT_EQ(kernel::min_step_squared_scalar(bs, 0, n), law::critical_step_squared(mass[1], kt[1]));
  EXPECT_EQ(kernel::min_step_squared_avx2(bs, 0, n), law::critical_step_squared(mass[1], kt[1]));
  // a ball that touches nothing takes its own kn, ks: m / kn
  const double m1 = 2.0, inv1 = 0.5, ii = 1.0, r1 = 1.0, kn1 = 8.0, ks1 = 1.0, zero = 0.0;
  const kernel::BallSteps one{&m1, &inv1, &ii, &r1, &kn1, &ks1, &zero, &zero, nullptr};
  EXPECT_EQ(kernel::min_step_squared_scalar(one, 0, 1), 0.25);
  EXPECT_EQ(kernel::min_step_squared_avx2(one, 0, 1), 0.25);
}
