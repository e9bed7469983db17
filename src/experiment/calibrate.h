// Stiffness calibration (MODEL.md section 7; the paper's Sec. 3.3, Figs. 6, 7, 15, 16).
//
// Analytic part (Eqs. 5-10, analysis/calibration.h): phi' -> K0 (Eq. 8) -> nu (Eq. 9-b) ->
// Kn/Ks (Eq. 7), and what the ratio in use (contact.kn_over_ks) implies back; for scale, the
// Yimsiri-Soga moduli (Eqs. 5, 6, 1, 10) of the bed at the contact stiffness Kn0 (two equal
// balls in series: Kn0 / 2) with the bed's mean radius, coordination and area per disk.
//
// Numerical part: the consolidation (consolidate.h) of a copy of the 1 g bed for every
// (Kn0, m) pair of the two sweeps -- Kn0 over calibration.kn0_grid_N_m at m =
// calibration.m_for_kn0_sweep (Fig. 15) and m over calibration.m_grid at Kn0 =
// calibration.kn0_for_m_sweep (Fig. 16); a pair in both sweeps runs once -- and the RMS error
// of its settlement curve against the measured one over the g-levels after the first:
//   * Eq. 2 with calibration.B_kPa, calibration.m (gamma and H measured on the 1 g bed); or
//   * calibration.measured_csv (columns g_level, settlement_mm, relative to the first g-level):
//     the DEM curve is interpolated linearly in g at the measured g-levels inside its range;
//     B and m of Eq. 2 are fitted to the data (analysis::fit_eq2) and reported.
// The best pair has the smallest RMS error of its surface settlements (the first in sweep
// order on a tie); the error of the top marker layer's settlements (less noisy on small beds)
// is reported beside it, with the pair it would pick.
//
// Folder <stage>/ (docs/outputs.md): analytic.txt, measured.csv, sweep.csv, summary.json,
// settlement_kn0.png/.svg (Fig. 15), settlement_m.png/.svg (Fig. 16), measured_fit.png/.svg (with a
// measured CSV: Figs. 6-7), and pairs/kn0_<Kn0 in MN/m>MN_m_<m>/ for each pair: that
// consolidation's consolidation.csv, stress profiles, summary.json and pair_result.csv.
//
// Resumable per pair: a pair whose pair_result.csv exists (for the same g-levels) is read back,
// not rerun; an interrupted pair resumes from its own consolidation checkpoint.
//
// calibration.column_width_m > 0: every pair consolidates a column of that width cut from the
// middle of the bed, between two walls (consolidate.h cut_column); the summary says so.
//
// Strength part (calibrate_strength.h): with calibration.strength_rolling_friction_grid set,
// biaxial tests of the disk material over the (friction, rolling friction) grid, in
// <stage>/strength/, and the point nearest the sand's phi' and psi picked.  Either part can run
// alone (CalibrateOptions; `scarp calibrate --part`).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/consolidation.h"
#include "config/experiment.h"
#include "experiment/calibrate_strength.h"
#include "experiment/stage.h"

namespace scarp {

struct AnalyticCalibration {
  double phi_deg = 0;
  double K0_eq8 = 0, nu_eq9 = 0, kn_over_ks_eq7 = 0;
  double kn_over_ks_used = 0, nu_used = 0, K0_used = 0;  // from contact.kn_over_ks
  // Eqs. 5, 6, 1, 10 at contact stiffness Kn0 / 2 (NaN without a bed)
  double mean_radius_m = 0, coordination = 0, area_per_disk_m2 = 0, contact_kn_N_m = 0;
  double E_kPa = 0, G_kPa = 0, M_eq1_kPa = 0, M_eq10_kPa = 0;
  double sigma_ref_kPa = 0, M_eq2_ref_kPa = 0;  // Eq. 2 at the reference depth at 1 g
  std::vector<std::string> lines;  // the printed explanation
};

AnalyticCalibration analytic_calibration(const ExperimentConfig& c, double mean_radius_m,
                                         double coordination, double area_per_disk_m2,
                                         double gamma_kN_m3);

struct CalibrationPair {
  double kn0_N_m = 0, m = 0;
  bool kn0_sweep = false, m_sweep = false;  // which sweeps it belongs to
  std::string dir;                          // its folder, relative to the stage folder
  std::vector<double> g_levels, settlement_m;
  std::vector<double> settlement_marker_m;  // top marker layer (consolidate.h); empty if none
  long steps = 0;
  double seconds = 0;
  bool reused = false;  // read back from an earlier run
  analysis::CurveError error;         // surface settlement vs measured: what picks the best
  analysis::CurveError marker_error;  // top marker layer vs measured (information)
};

struct CalibrateResult {
  bool stiffness = false;       // the stiffness part ran (the fields down to best_by_marker)
  AnalyticCalibration analytic;
  std::string measured_source;  // "eq2" or the CSV path
  std::vector<double> measured_g, measured_settlement_m;
  analysis::Eq2Fit fit;         // with a measured CSV
  double gamma_kN_m3 = 0, height_m = 0;
  double column_width_m = 0;
  std::vector<CalibrationPair> pairs;
  std::size_t best = 0;
  std::size_t best_by_marker = 0;  // by the marker-layer error (== best without markers)
  StrengthCalibration strength;     // the strength part (strength.ran)
  double seconds = 0;
};

struct CalibrateOptions {
  std::string specimen_path;  // the 1 g bed; empty = <output.dir>/generate/specimen.scarp
  bool figures = true;        // (and output.figures)
  bool stiffness = true;      // run the stiffness part
  bool strength = true;       // run the strength part (when its grid is set)
};

CalibrateResult run_calibrate(const ExperimentConfig& c, const StageContext& ctx,
                              const CalibrateOptions& o = {});

// What a finished calibration was made from: stage_fingerprint(c, Stage::Calibrate) (the bed,
// its consolidation, the calibration's settings and, with a strength grid, [biaxial]) and the
// parts run when not both.
std::string calibrate_fingerprint(const ExperimentConfig& c, const CalibrateOptions& o = {});

// The result of the finished calibration in `dir` (its done-manifest) when made by
// `fingerprint` (calibrate_fingerprint; any when empty), else nullopt.
std::optional<CalibrateResult> finished_calibrate(const std::string& dir,
                                                  const std::string& fingerprint,
                                                  std::string* why = nullptr);

// The sweeps' pairs in order (Kn0 sweep, then m sweep), each pair once.
std::vector<CalibrationPair> calibration_pairs(const CalibrationConfig& cal);

}  // namespace scarp
