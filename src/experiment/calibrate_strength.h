// The calibration's strength part (scarp calibrate, issue 11): which disk friction and rolling
// friction give the sand's strength, measured by biaxial tests.
//
// For every point of calibration.strength_friction_grid (empty: contact.friction alone) x
// calibration.strength_rolling_friction_grid, the biaxial stage (biaxial.h) runs with
// contact.friction and contact.rolling_friction set to the point's values and
// biaxial.confining_kPa = calibration.strength_confining_kPa; every other setting is the
// experiment's, [biaxial] included.  So each point's specimen is prepared as the study's bed is
// with that material (deposition, then settling with the working friction and rolling
// friction), and a point is exactly what `scarp biaxial` gives for those keys: its folder is a
// biaxial stage folder, reused test by test through the tests' done-manifests.
//
// A point's peak friction angle, critical-state angle and dilation angle are the means over its
// tests (each the secant angle of one test, no cohesion: the sand's phi' = 41 deg is one); a
// test that could not measure one makes that mean NaN, with the reason.  The Mohr-Coulomb
// envelope of the point's tests is reported beside them.  The pick is
// analysis::pick_strength (target: calibration.phi_deg and calibration.target_dilation_deg,
// tolerance calibration.strength_tolerance_deg), and for each friction the rolling friction
// that reaches phi_deg is interpolated on the measured curve.
//
// Folder <calibrate>/strength/: strength.csv, strength.png/.svg (the angles against mu_r, one
// line per friction, the targets), and mu_<mu>_mur_<mu_r>/ per point (a biaxial stage folder).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "config/experiment.h"
#include "experiment/stage.h"
#include "io/record.h"

namespace scarp {

struct BiaxialResult;  // biaxial.h

struct StrengthPointResult {
  double friction = 0, rolling_friction = 0;
  std::string dir;  // relative to the calibrate folder
  long disks = 0;
  double solid_fraction = 0;  // the generated specimen's
  std::vector<double> confining_kPa, peak_friction_deg, critical_friction_deg, dilation_deg;
  double mean_peak_friction_deg = 0, mean_critical_friction_deg = 0, mean_dilation_deg = 0;
  double envelope_friction_deg = 0, envelope_cohesion_kPa = 0;  // peak envelope
  double seconds = 0;
  bool reused = false;  // every test (and the specimen) read back from an earlier run
  std::vector<std::string> missing;  // "measure: why"
};

struct StrengthCalibration {
  bool ran = false;  // false: the grid is empty, or the part was not asked for
  double target_peak_deg = 0, target_dilation_deg = 0, tolerance_deg = 0;
  std::vector<double> confining_kPa;
  std::vector<StrengthPointResult> points;
  bool found = false;  // a point was picked
  std::size_t best = 0;
  bool within_tolerance = false;
  std::string why;  // the pick's rule, in words
  // per friction of the grid: the rolling friction that gives target_peak_deg (NaN: missing)
  std::vector<double> interpolated_friction, interpolated_rolling_friction;
  std::vector<std::string> interpolated_missing;
  double seconds = 0;
};

// The grid's points in order (friction outer, rolling friction inner), not yet measured.
std::vector<StrengthPointResult> strength_points(const ExperimentConfig& c);

// A point's measures from its biaxial stage: the means over the tests (NaN, with the reason,
// when a test lacks one) and the peak envelope; friction, rolling friction and dir untouched.
void fill_strength_point(const BiaxialResult& b, StrengthPointResult& p);

// The experiment a point's biaxial tests run.
ExperimentConfig strength_point_config(const ExperimentConfig& c, double friction,
                                       double rolling_friction);

// Runs (or reads back) every point in ctx.dir/strength and picks; writes strength.csv and the
// figure (and each point's figures) when `figures` and output.figures.  A point whose tests
// fail to run (a RunError: a specimen that does not reach equilibrium) is reported missing with
// the message and never picked; the others go on.  Throws InputError when the rolling-friction
// grid is empty.
StrengthCalibration run_strength_calibration(const ExperimentConfig& c, const StageContext& ctx,
                                             bool figures = true);

}  // namespace scarp

template <>
struct scarp::record::Fields<scarp::StrengthPointResult> {
  static constexpr const char* name = "strength-point";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("friction", r.friction);
    f("rolling_friction", r.rolling_friction);
    f("dir", r.dir);
    f("disks", r.disks);
    f("solid_fraction", r.solid_fraction);
    f("confining_kPa", r.confining_kPa);
    f("peak_friction_deg", r.peak_friction_deg);
    f("critical_friction_deg", r.critical_friction_deg);
    f("dilation_deg", r.dilation_deg);
    f("mean_peak_friction_deg", r.mean_peak_friction_deg);
    f("mean_critical_friction_deg", r.mean_critical_friction_deg);
    f("mean_dilation_deg", r.mean_dilation_deg);
    f("envelope_friction_deg", r.envelope_friction_deg);
    f("envelope_cohesion_kPa", r.envelope_cohesion_kPa);
    f("seconds", r.seconds);
    f("reused", r.reused);
    f("missing", r.missing);
  }
};

template <>
struct scarp::record::Fields<scarp::StrengthCalibration> {
  static constexpr const char* name = "strength-calibration";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("ran", r.ran);
    f("target_peak_deg", r.target_peak_deg);
    f("target_dilation_deg", r.target_dilation_deg);
    f("tolerance_deg", r.tolerance_deg);
    f("confining_kPa", r.confining_kPa);
    f("points", r.points);
    f("found", r.found);
    f("best", r.best);
    f("within_tolerance", r.within_tolerance);
    f("why", r.why);
    f("interpolated_friction", r.interpolated_friction);
    f("interpolated_rolling_friction", r.interpolated_rolling_friction);
    f("interpolated_missing", r.interpolated_missing);
    f("seconds", r.seconds);
  }
};
