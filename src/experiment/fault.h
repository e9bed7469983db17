// Reverse (or normal) faulting of the sand bed at one g-level (MODEL.md sections 3, 5, 8; the
// paper's Secs. 2.3 and 3.3): the hanging-wall block (walls 1, 4, 5 = kBlockGroup) moves along
// the fault plane at a constant speed to the configured vertical throw while the surface is
// scanned and the marker layers are recorded.
//
// The bed: <output.dir>/consolidate/specimen_<N>g.scarp when the consolidation stage saved one,
// else the 1 g bed of `scarp generate` (<output.dir>/generate/specimen.scarp) brought to N g here:
// the g-level raised through the consolidation.g_levels below N and then N, the Eq. 13 stiffness
// refreshed, each level settled to specimen.settle_ratio (as the centrifuge spins up in steps).
// An explicit --specimen is used as it is when it is at N g, else brought to N g the same way.
//
// Speed: fault.speed_m_s, or automatic (0): the largest speed whose inertial number
//     I = gamma_dot d sqrt(rho / p),  gamma_dot = v / (10 d)  (a shear band about 10 mean
//     diameters wide), p = (1 + K0)/2 * rho_bulk N g H/2  (the 2D mean stress at mid-depth,
//     K0 = 0.95 - sin(calibration.phi_deg))
// stays at or below fault.max_inertial_number, rounded down to two significant digits and capped
// at kMaxAutoSpeed and at a block motion of kMaxStepFraction x the smallest diameter per step.
//
// Determinism: the block moves from the first step of faulting; every check (stiffness refresh,
// guards, progress, checkpoints) happens at absolute multiples of the check interval; a capture
// happens at the first step whose throw reaches its target (the number of steps to it computed
// from the current time step, so the overshoot is below one step's motion of the block).  The
// checkpoint payload holds the World state and the stage's progress (phase, ramp level, next
// capture, the captured profiles and reactions), so a killed run resumes bit-identically.
//
// Files in <output.dir>/fault-<N>g/ (keys and columns in docs/outputs.md):
//   initial.scarp                 the bed at N g just before faulting
//   specimen.scarp                the faulted bed at the final throw
//   profiles.csv                  x_mm, dy_mm_at_<throw> for every capture (scan probe of
//                                 kScanProbeRadii largest radii)
//   reaction.csv                  throw_mm, fx_N_per_m, fy_N_per_m (force of the sand on the block)
//   markers_<throw>.csv           the marker disks at every capture (and markers_0mm.csv)
//   particles_<throw>.{vtp,csv}   at the snapshot throws (and particles_0mm), particles.pvd
//   summary.json, stage.done      what was done (stage.done: the done-manifest, experiment/done.h)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "analysis/surface.h"
#include "config/experiment.h"
#include "experiment/layout.h"
#include "experiment/stage.h"

namespace scarp {

class World;

inline constexpr double kMaxAutoSpeed = 0.1;       // m/s, cap of the automatic speed
inline constexpr double kMaxStepFraction = 1e-3;   // block motion per step / smallest diameter
inline constexpr double kBandWidthDiameters = 10;  // shear band width for the inertial number
// The surface scan's probe radius, in largest disk radii (analysis/surface.h): [decision] the
// centrifuge's laser sees a surface of grains 20 times smaller than the disks, i.e. a smooth
// one; a probe one disk radius wide bridges the dips between the surface disks (it halves the
// grain-scale noise of the profiles) without smoothing the scarp, which is wider.
inline constexpr double kScanProbeRadii = 1.0;

struct FaultOptions {
  double g_level = 80;
  std::string specimen;    // explicit bed; empty = the consolidated one, else generate's
  long check_every = 0;    // steps between checks; 0 = from contact.stiffness_refresh_s (200)
};

// One capture: a surface profile (and markers; particles at the snapshot throws).
struct FaultCapture {
  double target_m = 0;      // the planned throw
  double throw_m = 0;       // the throw reached (>= target, by less than a step's motion)
  long step = 0;            // absolute step count of the world
  bool snapshot = false;    // a snapshot throw (particle files)
  double fx_N_per_m = 0, fy_N_per_m = 0;  // force of the sand on the block
  std::vector<double> dy_m;  // surface change at the scan samples (NaN = gap)
};

struct SpeedChoice {
  double speed_m_s = 0;
  double inertial_number = 0;   // at that speed
  double mean_stress_Pa = 0;    // p at mid-depth
  double shear_rate_1_s = 0;
  double mean_diameter_m = 0;
  double band_width_m = 0;
  bool automatic = true;
  std::string limit;            // what set the speed: "inertial number", "speed cap", ...
};

struct FaultResult {
  double g_level = 0;
  std::string dir;
  std::string bed;              // the bed it started from
  bool skipped = false;         // finished before: nothing was run
  bool resumed = false;         // continued from a checkpoint
  SpeedChoice speed;
  double dip_deg = 60;
  std::string sense = "reverse";
  double final_throw_m = 0;
  double block_dx_m = 0, block_dy_m = 0;
  long disks = 0;
  long steps_settle = 0;        // steps to bring the bed to N g (0 with a consolidated bed)
  long steps_fault = 0;         // steps of block motion
  long start_step = 0, end_step = 0;  // absolute step counts of the world
  double simulated_time_s = 0;  // of the block motion
  double seconds = 0;           // wall time of this call
  long check_every = 200;
  std::uint64_t state_hash = 0; // World::state_hash() at the end (determinism)
  std::string fingerprint;      // of the experiment that made it
  std::vector<double> scan_x_m;
  std::vector<FaultCapture> captures;
};


// The capture plan: every fault.profile_every_m up to fault.throw_m, the snapshot throws and
// the final throw, ascending, duplicates (within 1 nm) merged.
struct CapturePlan {
  double throw_m = 0;
  bool snapshot = false;
};
std::vector<CapturePlan> capture_plan(const FaultConfig& f);

// The scan options of the surface profiles for a bed (the probe of kScanProbeRadii).
analysis::ScanOptions scan_options(const World& w);

// The automatic (or configured) speed for a bed in the world at g-level N.
SpeedChoice choose_fault_speed(const ExperimentConfig& c, const World& w, double g_level);

// The bed faulting at N g starts from (see the header comment); InputError when none exists.
std::string find_fault_bed(const std::string& root, double g_level);

FaultResult run_fault(const ExperimentConfig& c, const FaultOptions& o, const StageContext& ctx);

// The result of a finished run read back from its done-manifest (skipped = true; the
// fingerprint is the manifest's); InputError if the folder holds no finished run.
FaultResult read_fault_result(const std::string& dir);
// The folder holds a finished run (its done-manifest, readable by this scarp) made by the
// experiment with this stage fingerprint (by any, when empty).
// `why` gets the reason a manifest there is not reused (experiment/done.h, finished_result).
bool fault_finished(const std::string& dir, const std::string& fingerprint = "",
                    std::string* why = nullptr);

}  // namespace scarp
