#include "engine/pair_kernel.h"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "engine/contact_law.h"

namespace scarp::kernel {

namespace {

// One contact, branch-free: a candidate that does not touch has a negative overlap, hence
// fn = 0 and a zero shear cap, so its force and history come out exactly 0.  The AVX2 kernel
// below repeats these operations in this order; keep the two in step.
struct Contact {
  double fx, fy, fs, ti, tj;  // force on j; moments on i and j (added as -ti and -tj)
  double fn, nx, ny;
  double mr;  // rolling moment on j (Roll only)
};

// Roll: with rolling resistance (mu_r > 0), which adds the rolling moment to both balls'
// moments: -(arm_i fs + mr) on i, -arm_j fs + mr on j (written so that the j moment is the
// AVX2 kernel's sum, sign of zero included).
template <bool Roll>
inline Contact contact(const Hot& a, const Hot& b, double mu, double fs_old, double h,
                       double mu_r, double mr_old) {
  const double kn = law::series(a.kn, b.kn), ks = law::series(a.ks, b.ks);
  const double dx = b.x - a.x, dy = b.y - a.y, rs = a.r + b.r;
  const double d2 = std::max(dx * dx + dy * dy, 1e-300);
  const double d = std::sqrt(d2), inv = 1.0 / d;
  const double nx = dx * inv, ny = dy * inv, ov = rs - d;
  const double ai = a.r - 0.5 * ov, aj = b.r - 0.5 * ov;
  const double vt = (b.vx - a.vx) * -ny + (b.vy - a.vy) * nx - b.w * aj - a.w * ai;
  const double fn = law::normal_force(kn, ov);
  const double fs = law::shear_force(fs_old, ks, vt * h, mu, fn);
  if constexpr (Roll) {
    const double rb = law::effective_radius(a.r, b.r);
    const double mr = law::rolling_moment(mr_old, law::rolling_stiffness(ks, rb), (b.w - a.w) * h,
                                          mu_r, rb, fn);
    return {fn * nx - fs * ny, fn * ny + fs * nx, fs, ai * fs + mr, -(-(aj * fs) + mr), fn, nx, ny, mr};
  } else {
    return {fn * nx - fs * ny, fn * ny + fs * nx, fs, ai * fs, aj * fs, fn, nx, ny, 0.0};
  }
}

template <bool Roll>
void pairs_scalar(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0, std::size_t k1,
                  double h) {
  for (std::size_t k = k0; k < k1; ++k) {
    const int i = p.i[k], j = p.j[k];
    const Contact c = contact<Roll>(hot[i], hot[j], p.mu[k], p.fs[k], h, p.mu_r, Roll ? p.mr[k] : 0.0);
    p.fs[k] = c.fs;
    if constexpr (Roll) p.mr[k] = c.mr;
    if (p.fn) {
      p.fn[k] = c.fn;
      p.nx[k] = c.nx;
      p.ny[k] = c.ny;
    }
    Acc& a = acc[i];
    a.fx = a.fx - c.fx;
    a.fy = a.fy - c.fy;
    a.tq = a.tq - c.ti;
    Acc& b = acc[j];
    b.fx = b.fx + c.fx;
    b.fy = b.fy + c.fy;
    b.tq = b.tq + -c.tj;
  }
}

}  // namespace

void accumulate_pairs_scalar(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                             std::size_t k1, double h) {
  if (p.mu_r > 0.0)
    pairs_scalar<true>(hot, acc, p, k0, k1, h);
  else
    pairs_scalar<false>(hot, acc, p, k0, k1, h);
}

namespace {

// One pair of a lane kernel: which side the lane owns, and where it reads that side's inputs.
struct OwnedPair {
  std::size_t k, i, j;
  bool own_i, own_j;
  const Hot* a;
  const Hot* b;
  double fs_old, mr_old;
};

template <bool Roll>
inline OwnedPair owned_pair(const Owned& o, const PairList& p, std::size_t k, const double* fs_j_q,
                            const double* mr_j_q) {
  const auto i = static_cast<std::size_t>(p.i[k]), j = static_cast<std::size_t>(p.j[k]);
  const bool own_i = i >= o.lo && i < o.hi, own_j = j >= o.lo && j < o.hi;
  return {k, i, j, own_i, own_j, own_i ? o.hot + i : o.halo + o.halo_slot[i],
          own_j ? o.hot + j : o.halo + o.halo_slot[j], own_i ? p.fs[k] : *fs_j_q,
          Roll ? (own_i ? p.mr[k] : *mr_j_q) : 0.0};
}

// Writes a lane pair's result: history, record and force on the i side if the lane owns it
// (else the j side's history copies), force on the j side if it owns that.
template <bool Roll>
inline void apply_owned(const Owned& o, const PairList& p, const OwnedPair& e, const Contact& c,
                        double* fs_j_q, double* mr_j_q) {
  const std::size_t k = e.k, i = e.i, j = e.j;
  if (e.own_i) {
    p.fs[k] = c.fs;
    if constexpr (Roll) p.mr[k] = c.mr;
    if (p.fn) {
      p.fn[k] = c.fn;
      p.nx[k] = c.nx;
      p.ny[k] = c.ny;
    }
    Acc& ai = o.acc[i];
    ai.fx = ai.fx - c.fx;
    ai.fy = ai.fy - c.fy;
    ai.tq = ai.tq - c.ti;  // (x - y is x + -y bit for bit: the forms agree with the gather)
  } else {
    *fs_j_q = c.fs;
    if constexpr (Roll) *mr_j_q = c.mr;
  }
  if (e.own_j) {
    Acc& aj = o.acc[j];
    aj.fx = aj.fx + c.fx;
    aj.fy = aj.fy + c.fy;
    aj.tq = aj.tq + -c.tj;
  }
}

template <bool Roll>
void owned_scalar(const Owned& o, const PairList& p, const unsigned* list, std::size_t k0,
                  std::size_t count, double* fs_j, double* mr_j, double h) {
  for (std::size_t q = 0; q < count; ++q) {
    double* fs_j_q = fs_j ? fs_j + q : nullptr;  // (read only where i is foreign: lists only)
    double* mr_j_q = Roll && mr_j ? mr_j + q : nullptr;
    const OwnedPair e = owned_pair<Roll>(o, p, list ? list[q] : k0 + q, fs_j_q, mr_j_q);
    apply_owned<Roll>(o, p, e, contact<Roll>(*e.a, *e.b, p.mu[e.k], e.fs_old, h, p.mu_r, e.mr_old),
                      fs_j_q, mr_j_q);
  }
}

}  // namespace

void accumulate_owned_scalar(const Owned& o, const PairList& p, const unsigned* list,
                             std::size_t k0, std::size_t count, double* fs_j, double* mr_j,
                             double h) {
  if (p.mu_r > 0.0)
    owned_scalar<true>(o, p, list, k0, count, fs_j, mr_j, h);
  else
    owned_scalar<false>(o, p, list, k0, count, fs_j, mr_j, h);
}

void pair_stiffness_scalar(const Hot* hot, const int* pi, const int* pj, const unsigned* list,
                           std::size_t k0, std::size_t count, double* kn, double* ks, double* kr) {
  for (std::size_t q = 0; q < count; ++q) {
    const std::size_t k = list ? list[q] : k0 + q;
    const Hot &a = hot[pi[k]], &b = hot[pj[k]];
    const double dx = b.x - a.x, dy = b.y - a.y, rs = a.r + b.r;
    const bool touch = !(dx * dx + dy * dy >= rs * rs);
    const double s = law::series(a.ks, b.ks);
    kn[q] = touch ? law::series(a.kn, b.kn) : 0.0;
    ks[q] = touch ? s : 0.0;
    if (kr) kr[q] = touch ? law::rolling_stiffness(s, law::effective_radius(a.r, b.r)) : 0.0;
  }
}

double min_step_squared_scalar(const BallSteps& b, std::size_t b0, std::size_t b1) {
  double q_min = INFINITY;
  for (std::size_t i = b0; i < b1; ++i) {
    if (b.inv_m[i] == 0.0) continue;
    const bool none = b.kt[i] == 0.0;
    const double kt = none ? b.kn[i] : b.kt[i], kr = none ? b.ks[i] : b.kr[i];
    // the rotational stiffness: the shear springs' at the lever arm r, plus the rolling springs'
    const double k_rot = b.km ? kr * b.r[i] * b.r[i] + b.km[i] : kr * b.r[i] * b.r[i];
    q_min = std::min(q_min, std::min(law::critical_step_squared(b.m[i], kt),
                                     law::critical_step_squared(1.0 / b.inv_i[i], k_rot)));
  }
  return q_min;
}

#if defined(__x86_64__)
namespace {

__attribute__((target("avx2"))) inline void transpose4(__m256d& a, __m256d& b, __m256d& c,
                                                        __m256d& d) {
  const __m256d t0 = _mm256_unpacklo_pd(a, b);  // a0 b0 a2 b2
  const __m256d t1 = _mm256_unpackhi_pd(a, b);  // a1 b1 a3 b3
  const __m256d t2 = _mm256_unpacklo_pd(c, d);
  const __m256d t3 = _mm256_unpackhi_pd(c, d);
  a = _mm256_permute2f128_pd(t0, t2, 0x20);  // a0 b0 c0 d0
  b = _mm256_permute2f128_pd(t1, t3, 0x20);
  c = _mm256_permute2f128_pd(t0, t2, 0x31);
  d = _mm256_permute2f128_pd(t1, t3, 0x31);
}

// Loads the hot records of four balls as eight lane vectors (x, y, vx, vy, w, r, kn, ks).
struct Lanes {
  __m256d x, y, vx, vy, w, r, kn, ks;
};
__attribute__((target("avx2"))) inline Lanes load4(const Hot* h0, const Hot* h1, const Hot* h2,
                                                   const Hot* h3) {
  const double* p0 = &h0->x;
  const double* p1 = &h1->x;
  const double* p2 = &h2->x;
  const double* p3 = &h3->x;
  __m256d a = _mm256_load_pd(p0), b = _mm256_load_pd(p1), c = _mm256_load_pd(p2),
          d = _mm256_load_pd(p3);
  transpose4(a, b, c, d);
  __m256d e = _mm256_load_pd(p0 + 4), f = _mm256_load_pd(p1 + 4), g = _mm256_load_pd(p2 + 4),
          q = _mm256_load_pd(p3 + 4);
  transpose4(e, f, g, q);
  return {a, b, c, d, e, f, g, q};
}

// law::series, four at a time: s > 0 ? a b / s : 0 (a NaN s compares false: 0 too)
__attribute__((target("avx2"))) inline __m256d series4(__m256d a, __m256d b) {
  const __m256d s = _mm256_add_pd(a, b);
  return _mm256_and_pd(_mm256_cmp_pd(s, _mm256_setzero_pd(), _CMP_GT_OQ),
                       _mm256_div_pd(_mm256_mul_pd(a, b), s));
}

// Four contacts at once: contact() above, operation for operation.
struct Contact4 {
  __m256d fn, nx, ny, fs, fx, fy, ti, tj;  // tj is the moment as added to j (minus contact()'s)
  __m256d mr;                              // the rolling moment on j (Roll only)
};
template <bool Roll>
__attribute__((target("avx2"))) inline Contact4 contact4(const Lanes& a, const Lanes& b,
                                                         __m256d mu, __m256d fs_old, double h,
                                                         double mu_r, __m256d mr_old) {
  const __m256d tiny = _mm256_set1_pd(1e-300), half = _mm256_set1_pd(0.5),
                one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd(),
                hv = _mm256_set1_pd(h), sign = _mm256_set1_pd(-0.0);
  const __m256d dx = _mm256_sub_pd(b.x, a.x), dy = _mm256_sub_pd(b.y, a.y);
  const __m256d rs = _mm256_add_pd(a.r, b.r);
  // std::max(d2, tiny) == max_pd(tiny, d2), NaN included
  const __m256d d2 = _mm256_max_pd(tiny, _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)));
  const __m256d d = _mm256_sqrt_pd(d2), inv = _mm256_div_pd(one, d);
  const __m256d nx = _mm256_mul_pd(dx, inv), ny = _mm256_mul_pd(dy, inv);
  const __m256d ov = _mm256_sub_pd(rs, d);
  const __m256d hov = _mm256_mul_pd(half, ov);
  const __m256d ai = _mm256_sub_pd(a.r, hov), aj = _mm256_sub_pd(b.r, hov);
  const __m256d nny = _mm256_xor_pd(ny, sign);
  __m256d vt = _mm256_add_pd(_mm256_mul_pd(_mm256_sub_pd(b.vx, a.vx), nny),
                             _mm256_mul_pd(_mm256_sub_pd(b.vy, a.vy), nx));
  vt = _mm256_sub_pd(vt, _mm256_mul_pd(b.w, aj));
  vt = _mm256_sub_pd(vt, _mm256_mul_pd(a.w, ai));
  const __m256d kn = series4(a.kn, b.kn), ks = series4(a.ks, b.ks);
  const __m256d fn = _mm256_and_pd(_mm256_cmp_pd(ov, zero, _CMP_GT_OQ), _mm256_mul_pd(kn, ov));
  __m256d fs = _mm256_sub_pd(fs_old, _mm256_mul_pd(ks, _mm256_mul_pd(vt, hv)));
  const __m256d cap = _mm256_mul_pd(mu, fn);
  fs = _mm256_blendv_pd(fs, cap, _mm256_cmp_pd(fs, cap, _CMP_GT_OQ));
  const __m256d ncap = _mm256_xor_pd(cap, sign);
  fs = _mm256_blendv_pd(fs, ncap, _mm256_cmp_pd(fs, ncap, _CMP_LT_OQ));
  const __m256d fx = _mm256_sub_pd(_mm256_mul_pd(fn, nx), _mm256_mul_pd(fs, ny));
  const __m256d fy = _mm256_add_pd(_mm256_mul_pd(fn, ny), _mm256_mul_pd(fs, nx));
  const __m256d ti = _mm256_mul_pd(ai, fs);
  const __m256d tj = _mm256_xor_pd(_mm256_mul_pd(aj, fs), sign);
  if constexpr (Roll) {
    // law::effective_radius (series), law::rolling_stiffness, law::rolling_moment
    const __m256d rb = series4(a.r, b.r);
    const __m256d kr = _mm256_mul_pd(ks, _mm256_mul_pd(rb, rb));
    __m256d mr = _mm256_sub_pd(mr_old, _mm256_mul_pd(kr, _mm256_mul_pd(_mm256_sub_pd(b.w, a.w), hv)));
    const __m256d mcap = _mm256_mul_pd(_mm256_mul_pd(_mm256_set1_pd(mu_r), rb), fn);
    mr = _mm256_blendv_pd(mr, mcap, _mm256_cmp_pd(mr, mcap, _CMP_GT_OQ));
    const __m256d nmcap = _mm256_xor_pd(mcap, sign);
    mr = _mm256_blendv_pd(mr, nmcap, _mm256_cmp_pd(mr, nmcap, _CMP_LT_OQ));
    return {fn, nx, ny, fs, fx, fy, _mm256_add_pd(ti, mr), _mm256_add_pd(tj, mr), mr};
  } else {
    return {fn, nx, ny, fs, fx, fy, ti, tj, zero};
  }
}

template <bool Roll>
__attribute__((target("avx2"))) void pairs_avx2(const Hot* hot, Acc* acc, const PairList& p,
                                                std::size_t k0, std::size_t k1, double h) {
  const __m256d zero = _mm256_setzero_pd();
  std::size_t k = k0;
  for (; k + 4 <= k1; k += 4) {
    const int* I = p.i + k;
    const int* J = p.j + k;
    const Lanes a = load4(hot + I[0], hot + I[1], hot + I[2], hot + I[3]);
    const Lanes b = load4(hot + J[0], hot + J[1], hot + J[2], hot + J[3]);
    const Contact4 c = contact4<Roll>(a, b, _mm256_loadu_pd(p.mu + k), _mm256_loadu_pd(p.fs + k), h,
                                      p.mu_r, Roll ? _mm256_loadu_pd(p.mr + k) : zero);
    _mm256_storeu_pd(p.fs + k, c.fs);
    if constexpr (Roll) _mm256_storeu_pd(p.mr + k, c.mr);
    if (p.fn) {
      _mm256_storeu_pd(p.fn + k, c.fn);
      _mm256_storeu_pd(p.nx + k, c.nx);
      _mm256_storeu_pd(p.ny + k, c.ny);
    }
    // per-pair (fx, fy, t, 0) rows for i and j
    __m256d fx = c.fx, fy = c.fy, ti = c.ti, zi = zero;
    __m256d fxj = c.fx, fyj = c.fy, tj = c.tj, zj = zero;
    transpose4(fx, fy, ti, zi);    // fx = pair0 (fx fy ti 0), fy = pair1, ti = pair2, zi = pair3
    transpose4(fxj, fyj, tj, zj);
    const __m256d ri[4] = {fx, fy, ti, zi};
    const __m256d rj[4] = {fxj, fyj, tj, zj};
    for (int q = 0; q < 4; ++q) {
      double* ai_p = &acc[I[q]].fx;
      _mm256_store_pd(ai_p, _mm256_sub_pd(_mm256_load_pd(ai_p), ri[q]));
      double* aj_p = &acc[J[q]].fx;
      _mm256_store_pd(aj_p, _mm256_add_pd(_mm256_load_pd(aj_p), rj[q]));
    }
  }
  pairs_scalar<Roll>(hot, acc, p, k, k1, h);
}

// owned_scalar, four pairs at a time: the forces in vector lanes, the ownership choices
// (which record, which history, which accumulators) per pair, in pair order.
template <bool Roll>
__attribute__((target("avx2"))) void owned_avx2(const Owned& o, const PairList& p,
                                                const unsigned* list, std::size_t k0,
                                                std::size_t count, double* fs_j, double* mr_j,
                                                double h) {
  std::size_t q = 0;
  for (; q + 4 <= count; q += 4) {
    OwnedPair e[4];
    alignas(32) double mu[4], old[4], mold[4];
    for (std::size_t l = 0; l < 4; ++l) {
      e[l] = owned_pair<Roll>(o, p, list ? list[q + l] : k0 + q + l, fs_j ? fs_j + q + l : nullptr,
                              Roll && mr_j ? mr_j + q + l : nullptr);
      mu[l] = p.mu[e[l].k];
      old[l] = e[l].fs_old;
      mold[l] = e[l].mr_old;
    }
    const Contact4 c = contact4<Roll>(load4(e[0].a, e[1].a, e[2].a, e[3].a),
                                      load4(e[0].b, e[1].b, e[2].b, e[3].b), _mm256_load_pd(mu),
                                      _mm256_load_pd(old), h, p.mu_r, _mm256_load_pd(mold));
    alignas(32) double fn[4], nx[4], ny[4], fs[4], fx[4], fy[4], ti[4], tj[4], mr[4];
    _mm256_store_pd(fn, c.fn), _mm256_store_pd(nx, c.nx), _mm256_store_pd(ny, c.ny);
    _mm256_store_pd(fs, c.fs), _mm256_store_pd(fx, c.fx), _mm256_store_pd(fy, c.fy);
    _mm256_store_pd(ti, c.ti), _mm256_store_pd(tj, c.tj), _mm256_store_pd(mr, c.mr);
    for (std::size_t l = 0; l < 4; ++l)  // (contact4's tj is contact()'s negated: -tj is exact)
      apply_owned<Roll>(o, p, e[l],
                        Contact{fx[l], fy[l], fs[l], ti[l], -tj[l], fn[l], nx[l], ny[l], mr[l]},
                        fs_j ? fs_j + q + l : nullptr, Roll && mr_j ? mr_j + q + l : nullptr);
  }
  if (q < count)
    owned_scalar<Roll>(o, p, list ? list + q : nullptr, k0 + q, count - q,
                       fs_j ? fs_j + q : nullptr, Roll && mr_j ? mr_j + q : nullptr, h);
}

// law::critical_step_squared, four at a time: k > 0 ? m / k : infinity
__attribute__((target("avx2"))) inline __m256d step_squared4(__m256d m, __m256d k) {
  return _mm256_blendv_pd(_mm256_set1_pd(INFINITY), _mm256_div_pd(m, k),
                          _mm256_cmp_pd(k, _mm256_setzero_pd(), _CMP_GT_OQ));
}

}  // namespace

__attribute__((target("avx2"))) double min_step_squared_avx2(const BallSteps& b, std::size_t b0,
                                                             std::size_t b1) {
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), inf = _mm256_set1_pd(INFINITY);
  __m256d qv = inf;
  std::size_t i = b0;
  for (; i + 4 <= b1; i += 4) {
    const __m256d kt0 = _mm256_loadu_pd(b.kt + i);
    const __m256d none = _mm256_cmp_pd(kt0, zero, _CMP_EQ_OQ);
    const __m256d kt = _mm256_blendv_pd(kt0, _mm256_loadu_pd(b.kn + i), none);
    const __m256d kr = _mm256_blendv_pd(_mm256_loadu_pd(b.kr + i), _mm256_loadu_pd(b.ks + i), none);
    const __m256d r = _mm256_loadu_pd(b.r + i);
    __m256d k_rot = _mm256_mul_pd(_mm256_mul_pd(kr, r), r);
    if (b.km) k_rot = _mm256_add_pd(k_rot, _mm256_loadu_pd(b.km + i));
    const __m256d moment = _mm256_div_pd(one, _mm256_loadu_pd(b.inv_i + i));
    const __m256d q = _mm256_min_pd(step_squared4(_mm256_loadu_pd(b.m + i), kt), step_squared4(moment, k_rot));
    const __m256d fixed = _mm256_cmp_pd(_mm256_loadu_pd(b.inv_m + i), zero, _CMP_EQ_OQ);
    qv = _mm256_min_pd(qv, _mm256_blendv_pd(q, inf, fixed));
  }
  alignas(32) double l[4];
  _mm256_store_pd(l, qv);
  const double tail = min_step_squared_scalar(b, i, b1);
  return std::min({l[0], l[1], l[2], l[3], tail});
}

__attribute__((target("avx2"))) void pair_stiffness_avx2(const Hot* hot, const int* pi,
                                                         const int* pj, const unsigned* list,
                                                         std::size_t k0, std::size_t count,
                                                         double* kn, double* ks, double* kr) {
  std::size_t q = 0;
  for (; q + 4 <= count; q += 4) {
    std::size_t k[4];
    for (std::size_t l = 0; l < 4; ++l) k[l] = list ? list[q + l] : k0 + q + l;
    const Lanes a = load4(hot + pi[k[0]], hot + pi[k[1]], hot + pi[k[2]], hot + pi[k[3]]);
    const Lanes b = load4(hot + pj[k[0]], hot + pj[k[1]], hot + pj[k[2]], hot + pj[k[3]]);
    const __m256d dx = _mm256_sub_pd(b.x, a.x), dy = _mm256_sub_pd(b.y, a.y);
    const __m256d rs = _mm256_add_pd(a.r, b.r);
    const __m256d d2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
    // !(d2 >= rs²): not-greater-or-equal, unordered true
    const __m256d touch = _mm256_cmp_pd(d2, _mm256_mul_pd(rs, rs), _CMP_NGE_UQ);
    const __m256d s = series4(a.ks, b.ks);
    _mm256_storeu_pd(kn + q, _mm256_and_pd(touch, series4(a.kn, b.kn)));
    _mm256_storeu_pd(ks + q, _mm256_and_pd(touch, s));
    if (kr) {
      const __m256d rb = series4(a.r, b.r);
      _mm256_storeu_pd(kr + q, _mm256_and_pd(touch, _mm256_mul_pd(s, _mm256_mul_pd(rb, rb))));
    }
  }
  if (q < count)
    pair_stiffness_scalar(hot, pi, pj, list ? list + q : nullptr, k0 + q, count - q, kn + q, ks + q,
                          kr ? kr + q : nullptr);
}

void accumulate_pairs_avx2(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                           std::size_t k1, double h) {
  if (p.mu_r > 0.0)
    pairs_avx2<true>(hot, acc, p, k0, k1, h);
  else
    pairs_avx2<false>(hot, acc, p, k0, k1, h);
}

void accumulate_owned_avx2(const Owned& o, const PairList& p, const unsigned* list,
                           std::size_t k0, std::size_t count, double* fs_j, double* mr_j,
                           double h) {
  if (p.mu_r > 0.0)
    owned_avx2<true>(o, p, list, k0, count, fs_j, mr_j, h);
  else
    owned_avx2<false>(o, p, list, k0, count, fs_j, mr_j, h);
}

Kind best_kind() {
  const char* env = std::getenv("SCARP_KERNEL");
  if (env && std::strcmp(env, "scalar") == 0) return Kind::scalar;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") ? Kind::avx2 : Kind::scalar;
}
#else
void accumulate_pairs_avx2(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                           std::size_t k1, double h) {
  accumulate_pairs_scalar(hot, acc, p, k0, k1, h);
}
void accumulate_owned_avx2(const Owned& o, const PairList& p, const unsigned* list,
                           std::size_t k0, std::size_t count, double* fs_j, double* mr_j,
                           double h) {
  accumulate_owned_scalar(o, p, list, k0, count, fs_j, mr_j, h);
}
void pair_stiffness_avx2(const Hot* hot, const int* pi, const int* pj, const unsigned* list,
                         std::size_t k0, std::size_t count, double* kn, double* ks, double* kr) {
  pair_stiffness_scalar(hot, pi, pj, list, k0, count, kn, ks, kr);
}
double min_step_squared_avx2(const BallSteps& b, std::size_t b0, std::size_t b1) {
  return min_step_squared_scalar(b, b0, b1);
}
Kind best_kind() { return Kind::scalar; }
#endif

const char* name(Kind k) { return k == Kind::avx2 ? "avx2" : "scalar"; }

}  // namespace scarp::kernel
