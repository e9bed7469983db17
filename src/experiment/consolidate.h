// Self-weight consolidation (MODEL.md section 7, the paper's Sec. 3.3): the 1 g bed is taken
// through the g-levels of [consolidation] g_levels (1, 10, ..., 80 g); at each level gravity is
// set to N g, the Eq. 13 stiffness is refreshed for the new g-level (and kept up to date at
// every ratio check) and the bed is settled to specimen.settle_ratio.  Per level it records:
//
//   * the surface settlement relative to the first level (mean surface over the central
//     consolidation.central_fraction of the bed, bed_measure.h), and the measured curve of
//     Eq. 2 relative to the same level (analysis/consolidation.h; B, m from [calibration]);
//     beside it the settlement of the top marker layer (the mean elevation of its disks in the
//     same window): on small beds the surface scan jumps when a surface grain moves, the
//     marker layer averages over the same disks at every level;
//   * the vertical stress profile from the contacts: consolidation.profile_points PFC
//     measurement circles of radius consolidation.measure_radius_m in the central column, from
//     one radius above the base to one radius below the surface, against gamma N D (gamma the
//     unit weight measured at that level, D the depth below the mean surface); K0 = sigma_h /
//     sigma_v at those depths;
//   * the constrained modulus at mid-depth (Eq. 1) from the settlement increment since the
//     previous level: M = (sigma_k - sigma_{k-1}) / (eps_k - eps_{k-1}), eps = settlement / H,
//     sigma = gamma N H/2, reported at the mean stress of the two levels; the same measure of
//     the Eq. 2 curve beside it (an incremental modulus of Eq. 2 is B sigma^m / (1 - m), not
//     B sigma^m, so the two are compared like for like), and the secant modulus since level 1;
//   * steps and wall time.
//
// The stage writes into its folder (docs/outputs.md):
//   specimen_<N>g.scarp       the bed in equilibrium at each level (the fault stage starts there)
//   consolidation.csv         one row per level
//   stress_profile_<N>g.csv   one row per measurement circle
//   summary.json              headline numbers
//   settlement.png/.svg       settlement vs g-level with Eq. 2 (as the paper's Figs. 15-16)
//   modulus.png/.svg          modulus vs stress on log axes with Eq. 2 (Fig. 7)
//   stress_profile.png/.svg   sigma_v and K0 vs depth, with gamma N D
//   particles_<N>g.csv/.vtp   the particles at the last level and at the fault g-levels
//   bed_<N>g.png/.svg         the bed at the last level
//
// Resumable: a checkpoint (payload: the level index, whether the level has started, the
// finished levels' records, World state) is written at ratio checks and after each level, so a
// killed run resumes at the level it was on and ends bit-identical to an uninterrupted one.
//
// Narrow column [calibration.column_width_m]: with ConsolidateOptions::column_width_m > 0 the
// disks that reach outside a column of that width about the middle of the bed are deleted and
// two vertical walls (friction contact.wall_friction) put at its edges before the first level.
// Deleting the disks that cross the edges leaves gaps along the walls, into which the column
// would spread, losing its lateral stress (K0 falls from the bed's ~0.45 to ~0.33 at 80 g and
// the column settles about twice as much as the bed).  So the walls are then servo-controlled
// [decision] until each carries the horizontal force that the removed material exerted across
// its line before the cut (the contact forces crossing the line: sigma_h integrated over the
// bed height), and fixed there for the whole consolidation (the K0 condition of the bed).
// Measured on small beds (docs/outputs.md, calibrate section): a column 100 mm wide of a bed
// 40 mm thick settles as the full bed does (within 5 % at 20-80 g), but one 100 mm wide of a
// bed 80 mm thick settles 1.2-1.6 times as much, and narrower columns more: the disks along
// the cut lose their interlock with the removed ones.  So use a column of at least ~2.5 H, or
// the full bed, and check it against the full bed (a periodic side boundary in the engine
// would remove the edge effect).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analysis/consolidation.h"
#include "analysis/stress.h"
#include "config/experiment.h"
#include "engine/stiffness.h"
#include "experiment/layout.h"
#include "experiment/stage.h"

namespace scarp {

class World;

// Stress-profile samples shallower than this are left out of the headline K0 and stress error
// (the loose top layer and a circle that reaches above the surface): "below 20 mm depth".
inline constexpr double kStressProfileMinDepth_m = 0.020;

struct ConsolidateOptions {
  std::string specimen_path;  // the 1 g bed; empty = <output.dir>/generate/specimen.scarp
  std::optional<DepthStiffness> stiffness;  // default: depth_stiffness_from(contact)
  double column_width_m = 0.0;  // > 0: consolidate a column this wide cut from the middle
  // The Eq. 2 curve's unit weight and bed height; <= 0: measured on the loaded 1 g bed.
  double eq2_gamma_kN_m3 = 0.0;
  double eq2_height_m = 0.0;
  bool save_specimens = true;  // specimen_<N>g.scarp at every level
  bool figures = true;         // (and output.figures)
  bool particles = true;       // particle files and the bed picture (and output.vtk)
  std::string stage = "consolidate";  // name in messages and the progress line
};

// One g-level.  NaN where a quantity is undefined (the moduli at the first level).
struct LevelResult {
  double g_level = 1.0;
  double surface_m = 0;         // mean surface elevation over the central window
  double settlement_m = 0;      // relative to the first level, positive downward
  double measured_m = 0;        // Eq. 2, relative to the first level
  // The same from the disks of the top marker layer (mean centre elevation of its disks in the
  // central window, tracked: no grain swaps at the surface); NaN without marker layers.
  double marker_y_m = 0;
  double settlement_marker_m = 0;
  double sigma_mid_kPa = 0;     // gamma N H/2, the overburden at mid-depth
  double M_kPa = 0;             // incremental constrained modulus since the previous level
  double M_sigma_kPa = 0;       // the stress M_kPa belongs to (mean of the two levels)
  double M_eq2_kPa = 0;         // the same measure of the Eq. 2 curve
  double M_secant_kPa = 0;      // (sigma - sigma_1) / eps since the first level
  double M_marker_kPa = 0;      // M_kPa from the top marker layer's settlements
  double K0 = 0;                // mean sigma_h / sigma_v below kStressProfileMinDepth_m
  double stress_error_rel = 0;  // RMS of sigma_v / (gamma N D) - 1 below that depth
  double stress_error_kPa = 0;  // RMS of sigma_v - gamma N D below that depth
  double unit_weight_kN_m3 = 0; // measured at this level (rho g0 solid fraction)
  double solid_fraction = 0;
  double ratio = 0;             // unbalanced-force ratio at the end
  long steps = 0;               // steps this level took
  double seconds = 0;           // wall time of this level
  // How far the central surface moved over the last rest window (consolidation.rest_window_s;
  // NaN when that criterion is off).
  double rest_change_m = 0;
};

struct ConsolidateResult {
  std::vector<LevelResult> levels;
  std::vector<std::vector<analysis::StressSample>> profiles;  // per level
  long disks = 0;
  double gamma_kN_m3 = 0;   // the loaded 1 g bed's unit weight (Eq. 2 curve, unless given)
  double height_m = 0;      // the loaded bed's mean surface (Eq. 2's H, unless given)
  double eq2_B_kPa = 0, eq2_m = 0;
  analysis::CurveError error;  // settlements vs Eq. 2, levels after the first
  analysis::PowerLawFit modulus_fit;      // M = B sigma^m through the incremental moduli
  analysis::PowerLawFit eq2_modulus_fit;  // the same through Eq. 2's incremental moduli
  double column_width_m = 0;
  double column_x_m = 0;    // the column's (and the stress profile's) centre
  long column_removed = 0;  // disks deleted by the cut
  double column_target_N = 0;   // mean of the two walls' target forces
  long column_servo_steps = 0;
  DepthStiffness stiffness;
  std::vector<std::string> specimens;  // file names in the stage folder
  std::uint64_t final_state_hash = 0;  // World::state_hash() at the last level
  long steps = 0;
  double seconds = 0;       // wall time of this run (a resumed run counts its own part)
};

// The result of the finished consolidation in `dir` (its done-manifest, written by a run as the
// experiment's own consolidation: no stiffness, column or bed of the options') when made by
// `fingerprint` (stage_fingerprint(c, Stage::Consolidate); any when empty), else nullopt.
std::optional<ConsolidateResult> finished_consolidate(const std::string& dir,
                                                      const std::string& fingerprint,
                                                      std::string* why = nullptr);

ConsolidateResult run_consolidate(const ExperimentConfig& c, const StageContext& ctx,
                                  const ConsolidateOptions& o = {});


// Wall groups of the column's walls (the fault block is group 0, container.h).
inline constexpr int kColumnLeftGroup = 1;
inline constexpr int kColumnRightGroup = 2;

// Horizontal force across the vertical line x = x_m carried by the ball-ball contacts whose
// centres lie on opposite sides of it, N per metre of thickness, compression positive.
double force_across_line(const World& w, double x_m);

struct ColumnCut {
  long removed = 0;                           // disks deleted
  std::size_t left_wall = 0, right_wall = 0;  // wall indices (labels 6 and 7)
  double target_left_N = 0, target_right_N = 0;  // force across each edge before the cut
};

// Deletes the disks that reach outside [x_mid - width/2, x_mid + width/2] and adds two
// vertical walls there (labels 6 and 7, groups kColumnLeftGroup / kColumnRightGroup, from the
// base to top_m), at rest, with the given stiffness, friction and rolling friction.  The
// targets are measured before the cut.
ColumnCut cut_column(World& w, double x_mid_m, double width_m, double top_m, double wall_kn_N_m,
                     double wall_ks_N_m, double wall_mu, double wall_mu_r = 0.0);

struct ServoOptions {
  double tolerance = 0.02;    // |F - target| <= tolerance * target on both walls ...
  double ratio_target = 0.01; // ... and the unbalanced-force ratio below this: done
  long update_every = 10;     // steps between velocity updates (absolute multiples)
  double gain = 0.5;          // fraction of the force error corrected per update
  double max_speed_m_s = 0.02;
  long max_steps = 2000000;   // RunError beyond this
};

// Moves the two column walls horizontally (servo) until each carries the mean of the two
// targets (a column on a frictionless base pushes both walls equally), then stops them.  Deterministic (decisions at absolute step counts).  Returns the steps taken.
long servo_column_walls(World& w, const ColumnCut& cut, const ServoOptions& o,
                        const std::string& stage);

}  // namespace scarp
