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
  // Rolling resistance (contact_law.h): the pairs' rolling friction, and their rolling moment
  // history (the moment on j, N m; updated).  With mu_r = 0 the kernels skip the rolling part
  // and never touch mr, so a world without rolling resistance computes what it always did.
  double mu_r = 0.0;
  double* mr = nullptr;
};

// Internal pairs [k0, k1): computes each contact and adds its force into acc (minus on i,
// plus on j), in pair order.  h is the time step.
void accumulate_pairs_scalar(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                             std::size_t k1, double h);
void accumulate_pairs_avx2(const Hot* hot, Acc* acc, const PairList& p, std::size_t k0,
                           std::size_t k1, double h);

// A lane's view (see world.h): the lane owns the balls [lo, hi) and adds a pair's force only
// into the accumulators of the ends it owns.  A pair whose two ends belong to two lanes is
// computed by both, from the same inputs with the same operations, so both get the same force
// bit for bit.  The i side reads and writes the pair's shear history in p.fs and records fn,
// nx, ny; the j side keeps its own copy in fs_j.  A lane reads a foreign ball's record from the
// halo (halo[halo_slot[b]], the copy its owner published at the end of the last step) instead
// of from hot, which the owner is rewriting meanwhile: so lanes need no barrier between the
// force and motion passes.
struct Owned {
  const Hot* hot;
  const Hot* halo;
  const int* halo_slot;  // per ball: its halo record (read for foreign balls only)
  Acc* acc;
  std::size_t lo, hi;    // the balls this lane owns
};

// Pairs of p in order: list[q] for q < count, or k0 + q when list is null (then every i must
// be owned).  fs_j[q] is the j side's history copy of the q-th pair, used where i is foreign,
// and mr_j[q] its rolling-moment copy (read only when p.mu_r > 0).  p.fn may be null (nothing
// recorded).
void accumulate_owned_scalar(const Owned& o, const PairList& p, const unsigned* list,
                             std::size_t k0, std::size_t count, double* fs_j, double* mr_j,
                             double h);
void accumulate_owned_avx2(const Owned& o, const PairList& p, const unsigned* list,
                           std::size_t k0, std::size_t count, double* fs_j, double* mr_j,
                           double h);

// The automatic time step's part of the pairs (world.cpp, lane_dt_min): for pairs of p in
// order (list[q] for q < count, or k0 + q when list is null), the contact's normal and shear
// stiffness, the two balls' in series (law::series), when their centres are closer than the
// sum of their radii (distance² < (r_i + r_j)², a NaN counting as touching), and 0 otherwise;
// with kr non-null also the rolling stiffness ks R̄² (law::rolling_stiffness, law::
// effective_radius), 0 when not touching.  Branch-free, so an unpredictable touching test
// costs nothing; the AVX2 version computes the same IEEE operations four pairs at a time, bit
// for bit.  Adding a 0 for a pair that does not touch leaves a non-negative sum unchanged, so
// the caller's per-ball sums equal those that skip it.
void pair_stiffness_scalar(const Hot* hot, const int* pi, const int* pj, const unsigned* list,
                           std::size_t k0, std::size_t count, double* kn, double* ks, double* kr);
void pair_stiffness_avx2(const Hot* hot, const int* pi, const int* pj, const unsigned* list,
                         std::size_t k0, std::size_t count, double* kn, double* ks, double* kr);

// The automatic time step's part of the balls (lane_dt_min): the smallest squared critical
// step over the balls [b0, b1) that move (inv_m != 0), min(m / kt, I / k_rot) with I = 1 /
// inv_i and k_rot = kr r r (+ km with rolling resistance), law::critical_step_squared; kt, kr
// are the ball's summed contact stiffnesses, its own kn, ks where kt is 0 (it touches nothing).
// Infinity when no ball moves.  min is exact, so the AVX2 version's order of comparison gives
// the same minimum bit for bit for every state without NaN (masses > 0, stiffnesses >= 0 and
// finite give no NaN step); on a NaN the two may pick differently, and the guards stop the run.
struct BallSteps {
  const double *m, *inv_m, *inv_i, *r, *kn, *ks;
  const double *kt, *kr;
  const double* km = nullptr;  // rolling stiffness sums; null without rolling resistance
};
double min_step_squared_scalar(const BallSteps& b, std::size_t b0, std::size_t b1);
double min_step_squared_avx2(const BallSteps& b, std::size_t b0, std::size_t b1);

enum class Kind { scalar, avx2 };
Kind best_kind();            // AVX2 if the CPU has it and SCARP_KERNEL != "scalar"
const char* name(Kind k);

}  // namespace scarp::kernel
