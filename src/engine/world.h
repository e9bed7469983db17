// The 2D DEM world: disks, line-segment walls, contacts, and the PFC step loop.
//
// Layout (see ARCHITECTURE.md): every per-ball quantity is its own flat array (structure of
// arrays), plus one 64-byte hot record per ball for the pair kernel, so the two hot loops
// each stream only what they read:
//   * the pair loop reads the hot records of both balls plus the pair's own friction and shear
//     history, and adds the pair's force into per-ball accumulators;
//   * the ball loop adds walls and gravity, applies local damping and integrates.
// Threads work in lanes (contiguous runs of balls that only they write); every ball sums its
// forces in one canonical order whatever the lanes, so the state after N steps is
// bit-identical for any number of OpenMP threads.
#pragma once

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <utility>
#include <vector>

#include "engine/pair_kernel.h"
#include "engine/profile.h"
#include "engine/threads.h"
#include "engine/wall.h"

namespace scarp {

inline constexpr double kStandardGravity = 9.81;  // m/s^2, the paper's 1 g

// Per-ball contact properties (PFC "ball" properties).
struct BallMaterial {
  double density = 1850.0;  // kg/m^3 (unit-thickness disk: m = rho pi r^2 * 1 m)
  double kn = 0.5e7;        // ball normal stiffness, N/m
  double ks = 0.5e7 / 3.0;  // ball shear stiffness, N/m
  double mu = 0.73;         // friction coefficient
  double alpha = 0.7;       // PFC local damping coefficient
};

// Headline diagnostics of the current state (PFC conventions, MODEL.md section 5).
struct Diagnostics {
  std::size_t balls = 0;
  std::size_t contacts_ball_ball = 0;  // touching ball-ball pairs
  std::size_t contacts_ball_wall = 0;
  double unbalanced_ratio = 0;      // mean |net force on balls| / mean |contact force|
  double mean_unbalanced_N = 0;     // mean |net force on a ball| (gravity included), N
  double mean_contact_force_N = 0;  // mean |contact force| over touching contacts, N
  double max_contact_force_N = 0;
  double std_contact_force_N = 0;
  double kinetic_energy_J = 0;      // translational + rotational, per metre of thickness
  double coordination = 0;          // mean contacts per ball (wall contacts count once)
};

// One touching contact, for stress measurement and output.  For a ball-wall contact j < 0 and
// the wall index is -j-1.  The force is the one on body j (or the ball i, for walls: see
// force_on_i); n points from i to j (from the wall to the ball for walls).
struct ContactRecord {
  int i = 0, j = 0;
  double cx = 0, cy = 0;   // contact point, m
  double nx = 0, ny = 0;   // unit normal
  double fn = 0, fs = 0;   // normal (>= 0) and shear force, N (shear along t = (-ny, nx))
  double mr = 0;           // rolling moment on j (on the ball, for walls), N m
  double lx = 0, ly = 0;   // branch vector from centre i to centre j (or to the contact point), m
};

class World {
 public:
  // Index ranges that class the pairs as internal or cross (see the pair arrays below).  Fixed,
  // not the thread count: it is part of the summation order, so results do not depend on
  // threads.
  static constexpr std::size_t kPartitions = 8;

  struct Settings {
    double g_level = 1.0;        // N: gravity is N * g0 downward
    double g0 = kStandardGravity;
    double dt_safety = 0.8;      // factor on the critical time step
    double fixed_dt = 0.0;       // > 0: use this time step instead of the automatic one
    int dt_refresh_steps = 20;   // automatic step refreshed at this interval (and on changes)
    double skin = 0.3e-3;        // Verlet-list skin, m
    int threads = 0;             // OpenMP threads; 0 = the OpenMP default
    std::size_t serial_below = 3000;  // fewer balls than this run on one thread
  };

  World() = default;
  explicit World(const Settings& s) : settings_(s) {}

  // ----- building the world -----
  // Adds a disk at rest; returns its index.  id is a persistent identity (defaults to a
  // running counter), tag a user label (the marker layer).
  std::size_t add_ball(double x, double y, double r, const BallMaterial& mat, int tag = 0,
                       long id = -1);
  std::size_t add_wall(const Wall& w);  // throws std::invalid_argument for a zero length
  // Replaces wall k (its contact history is dropped at once; the lists are rebuilt).
  void set_wall(std::size_t k, const Wall& w);
  // Removes every ball with remove[i] != 0; contact history of the remaining ones is kept.
  void remove_balls(const std::vector<char>& remove);
  // Renumbers the balls: new index k is the ball that had index order[k] (a ball left out is
  // removed; one listed twice is an error).  Every per-ball quantity, the persistent id and
  // the contact history go with their ball.  The balls' order is the order in which each one
  // sums its contact forces, so a renumbered world follows the same physics with other
  // rounding: results after it are not bit-identical to the unrenumbered world's.
  void reorder(const std::vector<std::size_t>& order);
  // The balls in cell order (rows of square cells of side `cell` from the bottom, each left to
  // right; 0: the largest diameter), ties by index: as reorder()'s argument it puts spatial
  // neighbours near each other in memory, which is what the pair loop's speed depends on (in
  // the order a deposit is placed, the full bed's pair forces cost 1.5x).
  std::vector<std::size_t> spatial_order(double cell = 0.0) const;
  void set_group_velocity(int group, double vx, double vy);
  void set_g_level(double n) { settings_.g_level = n; }
  void set_threads(int n) { settings_.threads = n; }
  void set_fixed_dt(double dt) { settings_.fixed_dt = dt; dt_dirty_ = true; }
  // Per-ball stiffness (N/m); contact stiffnesses (computed in series at each contact) and
  // the time step follow.
  void set_ball_stiffness(std::size_t i, double kn, double ks);
  void set_ball_friction(std::size_t i, double mu);
  void set_ball_velocity(std::size_t i, double vx, double vy, double w);
  void set_ball_damping(std::size_t i, double alpha);
  void set_ball_density(std::size_t i, double rho);  // mass and inertia follow
  void set_wall_friction(std::size_t w, double mu);
  // Rolling resistance (contact_law.h: rolling_moment): the rolling friction of every
  // ball-ball contact, and of one wall's contacts.  Both 0 (the default): no rolling moment,
  // and the world computes, hashes and saves exactly what it did before rolling resistance
  // existed.  Setting a value keeps the rolling history; with every coefficient 0 it is dropped.
  void set_rolling_friction(double mu_r);
  void set_wall_rolling_friction(std::size_t w, double mu_r);
  double rolling_friction() const { return mu_r_; }
  bool rolling() const { return rolling_; }  // some contact has rolling resistance

  // ----- stepping -----
  void step(long n = 1);
  double dt();                     // the time step the next step will use, s
  double time() const { return time_; }
  long step_count() const { return steps_; }
  const Settings& settings() const { return settings_; }

  // ----- reading the state -----
  std::size_t size() const { return x_.size(); }
  const std::vector<double>& x() const { return x_; }
  const std::vector<double>& y() const { return y_; }
  const std::vector<double>& theta() const { return th_; }
  const std::vector<double>& vx() const { return vx_; }
  const std::vector<double>& vy() const { return vy_; }
  const std::vector<double>& spin() const { return w_; }
  const std::vector<double>& radius() const { return r_; }
  const std::vector<double>& mass() const { return m_; }
  const std::vector<double>& kn() const { return kn_; }
  const std::vector<double>& ks() const { return ks_; }
  const std::vector<double>& friction() const { return mu_; }
  const std::vector<double>& damping() const { return alpha_; }
  const std::vector<double>& density() const { return rho_; }
  const std::vector<int>& tag() const { return tag_; }
  const std::vector<long>& id() const { return id_; }
  // Unbalanced force and moment on each ball at the last step (contacts + gravity), N and N m.
  const std::vector<double>& force_x() const { return fx_; }
  const std::vector<double>& force_y() const { return fy_; }
  const std::vector<double>& moment() const { return tq_; }
  const std::vector<Wall>& walls() const { return walls_; }
  // Total force that the balls exert on the walls of a group, N (per metre of thickness).
  void group_reaction(int group, double& fx, double& fy) const;
  void group_displacement(int group, double& dx, double& dy) const;
  void set_tag(std::size_t i, int tag) { tag_[i] = tag; }

  Diagnostics diagnostics() const;
  std::vector<ContactRecord> contacts() const;
  // 64-bit FNV-1a hash of the dynamic state (positions, rotations, velocities, spins and
  // contact history), for determinism tests.
  std::uint64_t state_hash() const;

  // Binary snapshot of everything needed to continue bit-identically (no framing: the
  // checkpoint layer adds version, checksum and atomic writes).
  void save_state(std::ostream& out) const;
  void load_state(std::istream& in);  // throws std::runtime_error on malformed data

  // The contact kernel in use (AVX2 when the CPU has it); both give identical results.
  kernel::Kind kernel_kind() const { return kind_; }
  void set_kernel_kind(kernel::Kind k) { kind_ = k; }

  // Fixes the lanes' shares of the work (one positive number per lane; as many lanes as
  // numbers, capped by the thread count) instead of following the threads' measured speed;
  // empty restores that.  It changes who computes what, never a result: the determinism tests
  // use it to force uneven splits.
  void set_lane_shares(std::vector<double> shares);
  // The balls of each lane as last built (for reports and tests).
  std::vector<std::size_t> lane_sizes() const;
  void set_serial_below(std::size_t n) { settings_.serial_below = n; }
  // The thread governor (engine/threads.h): on (the default), a run uses fewer of its threads
  // while that is faster (a busy machine); off, always Settings::threads.  Never a result.
  void set_adaptive_threads(bool on) { govern_threads_ = on; }
  int threads_in_use() const { return nthreads(); }
  const ThreadGovernor& thread_governor() const { return governor_; }
  // Replaces the governor (tests: probes every few steps); one for another thread count is
  // replaced by a default one at the next step.
  void set_thread_governor(const ThreadGovernor& g) { governor_ = g; }

  std::size_t pair_capacity() const { return pj_.size() + cj_.size(); }  // candidate pairs
  // The lists as last built (tests hold them to a brute-force oracle): each candidate pair
  // (i, j), i < j, internal rows then cross rows; each (ball, wall) candidate.
  std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs() const;
  std::vector<std::pair<std::size_t, std::size_t>> wall_candidates() const;
  std::vector<double> candidate_frictions() const;  // each candidate pair's, in that order
  std::size_t cross_pairs() const { return cj_.size(); }
  long rebuild_count() const { return rebuilds_; }
  // Reports where the steps' time goes to `p` (null: off, the default).  The world does not
  // own it; timing never changes a result.
  void set_profile(Profile* p) { profile_ = p; }

 private:
  void add_group_of(const Wall& w);
  void ensure_lists();
  void rebuild_lists();
  void reset_cross_outputs();
  void refresh_pair_params();
  void refresh_dt();
  int max_threads() const;  // the threads the settings ask for
  int nthreads() const;      // the threads the governor uses now (at most max_threads())
  bool governed() const { return govern_threads_ && lane_shares_.empty() && governor_.max_threads() > 1; }
  struct Group { double vx = 0, vy = 0, dx = 0, dy = 0; };
  void ensure_lanes(int lanes);
  double lane_dt_min(std::size_t lane, const Wall* walls);
  double lane_step(std::size_t lane, double h, double gy, bool record, int parity,
                   const Wall* walls, const Group* groups, double* pairs_done_at);
  long advance(long nsteps, double h);
  template <class F>
  void for_each_touching_pair(F&& f) const;
  void update_rolling();  // rolling_ from the coefficients; sizes or drops the rolling history

  Settings settings_;
  Profile* profile_ = nullptr;
  double time_ = 0;
  long steps_ = 0;
  long rebuilds_ = 0;
  long next_id_ = 0;
  double dt_ = 0;
  bool dt_dirty_ = true;
  long dt_age_ = 0;
  bool lists_dirty_ = true;
  bool params_dirty_ = true;
  double mu_r_ = 0;       // ball-ball rolling friction
  bool rolling_ = false;  // mu_r_ > 0 or a wall's mu_r > 0: the rolling arrays below are sized

  // hot kinematics
  std::vector<double> x_, y_, th_, vx_, vy_, w_;
  // unbalanced force of the last step
  std::vector<double> fx_, fy_, tq_;
  // ball properties
  std::vector<double> r_, m_, inv_m_, inv_i_, kn_, ks_, mu_, alpha_, rho_;
  // Mirror of the kinematics in one 64-byte record per ball, laid out for the pair kernel
  // (it reads both balls of a pair); the integrator writes it with the flat arrays, and any
  // outside change to the state marks it stale.  acc_: per-ball force accumulators.
  std::vector<kernel::Hot> hot_;
  std::vector<kernel::Acc> acc_;
  bool hot_dirty_ = true;
  kernel::Kind kind_ = kernel::best_kind();
  void refresh_hot();
  void ensure_hot();  // refresh_hot() when stale
  // cold
  std::vector<int> tag_;
  std::vector<long> id_;
  // Verlet reference positions and the largest squared displacement since the last build
  std::vector<double> xref_, yref_;
  double max_disp2_ = 0;
  std::vector<double> wall_disp_;  // |displacement| of each wall since the last build

  // Candidate ball-ball pairs (i < j) in rows by first ball, sorted by j.  The balls are cut
  // into kPartitions contiguous index ranges, fixed by the ball count alone.  A pair with both
  // balls in one range is "internal", a pair across ranges "cross".  Every ball sums its forces
  // in one canonical order - internal pairs by pair index, then cross pairs by pair index, then
  // walls, then gravity - whatever the thread count and the lanes.
  std::vector<std::size_t> part_;        // part_[p]..part_[p+1]: balls of range p
  std::vector<std::size_t> prow_;        // internal rows
  std::vector<int> pi_, pj_;
  std::vector<double> pfs_;              // shear force history
  std::vector<double> pmu_;  // contact friction (the smaller), cached
  std::vector<double> pfn_, pnx_, pny_;  // normal force and normal of the last step
  std::vector<std::size_t> crow_;        // cross rows
  std::vector<int> ci_, cj_;
  std::vector<double> cfs_;              // shear history (the i side's copy; lanes hold the j side's)
  std::vector<double> cmu_;
  std::vector<double> cfn_, cnx_, cny_;
  // rolling moment history (on j), beside pfs_ and cfs_; empty unless rolling_
  std::vector<double> pmr_, cmr_;

  // Lanes: the unit of parallel work, one per thread.  A lane owns a contiguous run of balls
  // and computes, for them alone, every pair force and the motion (see step()); the split
  // follows the threads' measured speed, so a slower core gets less work.  Which lane computes
  // what never changes a result: each ball still sums its pairs in the canonical order.
  struct Lane {
    std::size_t b0 = 0, b1 = 0;        // the balls it owns
    std::size_t simd_end = 0;          // rows [b0, simd_end): both balls of every pair here
    std::vector<std::uint32_t> in;     // internal pairs of lower lanes' rows with j here
    std::vector<double> in_fs;         // ... and this side's copy of their shear history
    std::vector<std::uint32_t> cross;  // cross pairs with a ball here, ascending
    std::vector<double> cross_fs;      // ... and this side's history copy (where i is foreign)
    std::vector<double> in_mr, cross_mr;  // the same copies of the rolling history (rolling_)
    std::vector<std::uint32_t> exports;  // its balls that other lanes read
    double weight = 0;                 // estimated cost (pairs + kBallWeight per ball)
    double seconds = 0;                // measured work time since the lanes were built
    long steps = 0;
  };
  // Published copies of the exported balls' records: halo_[parity * halo_n_ + halo_slot_[b]],
  // written by the owner at the end of a step and read by other lanes during the next one
  // (parity alternates with the steps, so the copy being read is never the one being written).
  std::vector<Lane> lanes_;
  bool lanes_stale_ = true;
  std::vector<double> lane_speed_;  // per lane index: smoothed weight per second
  struct LaneClock { double work = 0, seconds = 0; long steps = 0; };  // not yet in lane_speed_
  std::vector<LaneClock> lane_clock_;
  std::vector<double> lane_shares_;  // set_lane_shares
  std::vector<std::vector<double>> lane_speed_saved_;  // lane_speed_ by lane count
  ThreadGovernor governor_;          // how many threads the next steps use (engine/threads.h)
  bool govern_threads_ = true;
  bool built_once_ = false;          // step() has run on this object (its first build is untimed)
  std::vector<int> halo_slot_;
  std::vector<kernel::Hot> halo_;
  std::size_t halo_n_ = 0;
  struct alignas(64) Slot { double v = 0; };  // one per lane and cache line (no false sharing)
  std::vector<Slot> slots_;
  static double dt_from_lanes(double safety, const Slot* minima, std::size_t lanes);
  std::vector<double> kt_, kr_, km_;     // refresh_dt's per-ball stiffness sums (km_: rolling)

  // rebuild_lists' working memory, kept from build to build so that a rebuild reuses its
  // pages instead of faulting fresh ones in (the peak memory is the same: a build needs the old
  // and the new lists at once anyway)
  struct ListScratch {
    std::vector<int> pj, cj, ww;                 // the old lists (history transfer)
    std::vector<double> pfs, cfs, wfs;
    std::vector<double> pmr, cmr, wmr;
    std::vector<std::size_t> prow, crow, wrow;
    std::vector<std::uint32_t> cell;             // the cell grid (counting sort); a row of
    std::vector<std::uint32_t> cstart;           // three neighbouring cells is one run of items
    std::vector<int> items;
    std::vector<std::vector<int>> cand;          // per thread: the row being found (its first m)
    struct Box { double x0, x1, y0, y1; };
    std::vector<Box> wbox;                       // each wall's box, widened (ball-wall search)
    std::vector<std::uint32_t> nint, ncross, nwall;  // per row
    std::vector<std::vector<int>> rows, walls;   // per thread: its rows' candidates, in order
  };
  ListScratch ls_;

  // candidate ball-wall pairs, CSR by ball
  std::vector<std::size_t> wrow_;
  std::vector<int> wwall_;
  std::vector<double> wfs_, wfn_, wfx_, wfy_;
  std::vector<double> wmr_;  // rolling history (on the ball); empty unless rolling_

  std::vector<Wall> walls_;
  std::vector<Group> groups_;
};

}  // namespace scarp
