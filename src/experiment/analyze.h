// Analysis of saved fault runs (MODEL.md sections 8, 9; the paper's Secs. 2.3 and 4): the
// surface profiles, the marker layers' distortion zone (shear band) by the paper's method, the
// throw at which the rupture reaches the surface, surface metrics for setback distances, every
// length at model scale and at prototype scale (x N), and figures like the paper's.
//
// A run folder (<output.dir>/fault-<N>g) is read back from its files only: initial.scarp,
// specimen.scarp, profiles.csv, reaction.csv.  Outputs go to <run>/analysis/ (summary.json,
// keys in docs/outputs.md, and the figures); the study-level comparison of the g-levels to
// <output.dir>/analyze/.
//
// Windows and smoothing scale with the configured bed [decisions]:
//   smoothing half width h = 3.36 x the largest disk diameter (10 mm for the paper's disks);
//   hanging-wall plateau window [box_left + 0.1 H, -0.45 H] (-130..-90 mm for H = 200 mm);
//   footwall far field [min(2 H, box_right / 2), box_right - H / 4] (400..800 mm);
//   hinges searched on a 1 mm grid from the moved end wall + h to box_right - h;
//   rupture outcrop: increments of equivalent width <= H / 4 (outcrop_throw in
//   distortion_zone.h); shear strain (Falk-Langer) with a neighbour cutoff of 2 largest
//   diameters.
#pragma once

#include <string>
#include <vector>

#include "analysis/band.h"
#include "analysis/band_slip.h"
#include "analysis/distortion_zone.h"
#include "analysis/surface_metrics.h"
#include "analysis/windows.h"
#include "config/experiment.h"
#include "experiment/stage.h"
#include "io/measured_data.h"  // MeasuredProfile, read_measured_profiles

namespace scarp {

// A run's captured profiles (profiles.csv + the throws reached from reaction.csv).
struct ProfileSet {
  std::vector<double> x_m;
  std::vector<double> target_m;  // from the column names
  std::vector<double> throw_m;   // reached
  std::vector<std::string> labels;
  std::vector<std::vector<double>> dy_m;  // [capture][sample]
};
ProfileSet read_profiles(const std::string& run_dir);

struct AnalysisWindows {
  analysis::FaultGeometry geometry;  // what the plateau and far-field windows are placed from
  analysis::Windows placed;          // ... and where (analysis/windows.h)
  analysis::SurfaceMetricsOptions metrics;
  analysis::HingeOptions hinges;
  analysis::OutcropOptions outcrop;
  double hinge_grid_m = 0.001;
  double strain_cutoff_m = 0.006;
  // inside the bed, clear of the walls (the moved hanging-wall wall's side too) by the smoothing
  double interior_x_min_m = -analysis::kInf, interior_x_max_m = analysis::kInf;
};
AnalysisWindows analysis_windows(const ExperimentConfig& c, double max_diameter_m);
analysis::FaultGeometry fault_geometry(const ExperimentConfig& c);

// Before running: whether the box leaves room for the analysis windows of this dip, sense,
// height and throw (analysis/windows.h); "" when it does, else one line naming the keys and the
// values that would do.
std::string box_shortfall(const ExperimentConfig& c);

struct MeasuredComparison {
  double throw_m = 0;
  double rms_m = 0;         // RMS of (simulated - measured) at the measured x
  double max_abs_m = 0;
  std::size_t points = 0;
};

// The difference between two runs' profiles at the throws both captured (b interpolated onto
// a's samples), e.g. a run and one at half the speed: the check that the faulting is
// quasi-static (MODEL.md section 5).  [decision] The runs agree when every RMS difference is at
// most kSpeedTolerance x the throw.
inline constexpr double kSpeedTolerance = 0.05;
struct ProfileDifference {
  double throw_m = 0;
  double rms_m = 0, max_abs_m = 0;
  std::size_t points = 0;
  bool within = false;  // rms <= kSpeedTolerance x throw
};
// half_width_m > 0: both profiles smoothed first (as the metrics smooth them), so that the
// grain-scale surface detail, which differs between any two runs of a granular bed, does not
// count.
std::vector<ProfileDifference> compare_profiles(const ProfileSet& a, const ProfileSet& b,
                                                double half_width_m = 0.0);

// What `scarp analyze` may set for one run instead of the run's own values (0: the run's).
struct AnalysisOverrides {
  double grain_m = 0;              // --grain-m: every analysis length from this grain, not the largest disk
  double slip_half_window_m = 0;   // --slip-half-window-m: band_from_slip's window (else half the bed's height)
  double slip_end_fraction = 0;    // --slip-end-fraction: its outer strips, a fraction of the window (else 0.25)
};

struct RunAnalysis {
  std::string dir;
  double g_level = 0;
  double height_m = 0.2;
  double dip_deg = 60;
  double final_throw_m = 0;
  // The grain every analysis length is set from (smoothing 3.36 grains, hinge grid a third,
  // strain neighbourhood two): the run's largest disk diameter, or the one given.
  double grain_m = 0;
  bool grain_given = false;
  AnalysisOverrides overrides;  // as given to analyze_fault_run
  AnalysisWindows windows;
  ProfileSet profiles;
  std::vector<double> reaction_throw_m, reaction_fx, reaction_fy;
  std::vector<analysis::SurfaceMetrics> metrics;  // one per capture (NaN where not measured)
  std::vector<analysis::Windows> checked;         // the windows checked on each capture
  analysis::SurfaceMetrics final_metrics;
  analysis::Windows final_windows;
  std::string not_measured;  // why the final surface metrics are missing ("" when measured)
  analysis::OutcropResult outcrop;
  double slope_outcrop_throw_m = analysis::kNaN;  // first throw with a surface slope > 30 deg
  std::vector<analysis::LayerHinges> hinges;
  analysis::DistortionZone zone;
  analysis::BandFromStrain band;      // the band's thickness from the shear strain (band.h)
  analysis::BandFromSlip band_slip;   // and from the slip across it, no smoothing (band_slip.h)
  bool curves_over_footwall = false;  // near-surface dip below the fault dip
  double max_extension = analysis::kNaN, x_max_extension_m = analysis::kNaN;
  double max_shortening = analysis::kNaN, x_max_shortening_m = analysis::kNaN;
  double max_shear_strain = analysis::kNaN;
  std::vector<MeasuredComparison> measured;
  std::vector<MeasuredProfile> measured_profiles;  // of this g-level
  std::vector<std::string> figures;  // stems (without .png/.svg) relative to dir
};

// Analyses one saved run and writes <run>/analysis/summary.json (and the figures when
// `figures`).  Throws InputError when the folder does not hold a finished run.  The overrides
// measure a run another way: at another grain's resolution (runs of other disk sizes at one
// resolution), or the slip across the band over another window (how much a result owes to it).
RunAnalysis analyze_fault_run(const ExperimentConfig& c, const std::string& run_dir,
                              bool figures, const StageContext* ctx = nullptr,
                              const AnalysisOverrides& o = {});

struct StudyAnalysis {
  std::vector<RunAnalysis> runs;     // ascending g-level
  std::vector<std::string> figures;  // stems relative to <output.dir>
  // The paper's trends (MODEL.md section 9), judged on the runs present (false with < 2).
  bool widest_band_at_lowest_g = false;
  bool narrowest_band_at_highest_g = false;
  bool steepest_slope_at_lowest_g = false;
};

// Every finished fault-<N>g run under output.dir for N in fault.g_levels (and any other
// fault-*g folder found), plus the comparison between them in <output.dir>/analyze/.
StudyAnalysis analyze_study(const ExperimentConfig& c, const StageContext& ctx);

// The configuration a run folder was made with: <run>/../experiment.toml when present, else
// the defaults with output.dir set to the run's parent.
ExperimentConfig config_for_run(const std::string& run_dir);

}  // namespace scarp
