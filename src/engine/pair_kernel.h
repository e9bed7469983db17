// The ball-ball contact kernel: the hottest loop of the engine.
//
// It reads, for both balls of every candidate pair, a 64-byte "hot" record (position,
// velocity, spin, radius and the ball's normal and shear stiffness: one cache line, laid out
// for this loop; the contact stiffness, the two balls' in series, is computed here rather than
// cached per pair, which saves 16 of the 40 bytes a pair costs per step) and adds each pair's force
// and moments into 32-byte per-ball accumulators, pair after pair in list order.  Two
// implementations compute the same IEEE operations in the same order, so they agree bit for
// bit: a plain scalar one (the reference, and the one a CUDA port follows) and an AVX2 one
// that does four pairs at a time.  Which one runs is chosen once from the CPU (scalar can be
// forced with SCARP_KERNEL=scalar); tests run both and compare.
#pragma once

#include <cstddef>

namespace scarp::kernel {

struct alignas(64) Hot {
  double x, y, vx, vy, w, r, kn, ks;
};
struct alignas(32) Acc {
  double fx, fy, tq, pad;
};

struct PairList {
  const int* i;          // first ball (i < j)
  const int* j;
  const double* mu;      // contact friction (the smaller of the two balls')
  double* fs;            // shear force history, N (updated)
  double* fn;            // out: normal force of this step, N (0 when not touching)
  double* nx;            // out: the unit normal (i to j) this step used
  double* ny;
};

// Internal pairs [k0, k1): computes each contact and adds its force into acc (minus on i,
// plus on j), in pair order.  h is the time step.
void accumulate_pairs_scalar(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                             std::size_t k1, double h);
void accumulate_pairs_avx2(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                           std::size_t k1, double h);

// Cross pairs [k0, k1): computes each contact and stores its force on j and the moments on
// i (ti) and j (tj) instead of adding them.
void store_pairs_scalar(const Hot* hot, const PairList& p, std::size_t k0, std::size_t k1,
                        double h, double* fx, double* fy, double* ti, double* tj);

enum class Kind { scalar, avx2 };
Kind best_kind();            // AVX2 if the CPU has it and SCARP_KERNEL != "scalar"
const char* name(Kind k);

}  // namespace scarp::kernel
