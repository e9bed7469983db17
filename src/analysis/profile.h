// Sampled profiles y(x) and small helpers shared by the analysis layer (namespace
// scarp::analysis).  Every function here is pure: plain data in, plain data out, no I/O, no
// threads, so results are deterministic and bit-identical between runs.
//
// Conventions of the whole analysis layer (MODEL.md section 2):
//   * SI units: lengths in m, forces in N (per metre of thickness: 2D disks are unit-thickness
//     cylinders), stresses in Pa unless a name says _kPa; every parameter and field name
//     carries its unit (x_m, sigma_v_kPa, gamma_kN_m3).
//   * x horizontal, y up; x = 0 at the fault tip, y = 0 at the base of the sand; hanging wall
//     on x < 0, footwall on x > 0.
//   * A NaN value in a sampled profile marks a gap: no data there (no disk under a scan
//     sample, an empty bin).  Functions skip NaN inputs unless documented otherwise.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <vector>

namespace scarp::analysis {

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr double kPi = 3.14159265358979323846;

using Values = std::span<const double>;

inline double deg_to_rad(double deg) { return deg * kPi / 180.0; }
inline double rad_to_deg(double rad) { return rad * 180.0 / kPi; }

// A polyline y(x) sampled at strictly increasing x; y may hold NaN gaps.
struct Profile {
  std::vector<double> x_m;
  std::vector<double> y_m;
};

// Sample positions x_min, x_min + spacing, ... up to x_max (included when it falls on the
// grid within 1e-9 of a spacing).  x_k = x_min + k * spacing exactly (no accumulated sum).
// Throws std::invalid_argument for spacing <= 0 or x_max < x_min.
std::vector<double> uniform_samples(double x_min_m, double x_max_m, double spacing_m);

// Fills NaN gaps in y (sampled at increasing x) in place by linear interpolation between the
// valid samples either side, when those are at most max_gap_m apart; gaps at the ends take the
// nearest valid value when extend_ends (and it lies within max_gap_m).  A profile with no
// valid sample is left as it is.  Returns the number of samples filled.
std::size_t fill_gaps(Values x_m, std::vector<double>& y_m, double max_gap_m = kInf,
                      bool extend_ends = true);

// a - b element by element (NaN where either is NaN).  Throws on a size mismatch.
std::vector<double> difference(Values a, Values b);

// Linear interpolation of (x, y) at xq, x increasing; NaN samples are skipped (interpolation
// spans them).  NaN outside [first valid x, last valid x].
double interpolate(Values x_m, Values y, double xq_m);

// How far profile a lies from profile b: b interpolated (linearly, `interpolate`) at each of
// a's samples, over the samples where a and the interpolated b are both finite (b's range);
// the RMS and the largest absolute difference, NaN and 0 with no such sample.  A run against
// a run at another speed, or a simulated profile against a measured one.
struct ProfileMisfit {
  double rms_m = kNaN;
  double max_abs_m = 0;
  std::size_t points = 0;
};
ProfileMisfit profile_misfit(Values xa_m, Values ya_m, Values xb_m, Values yb_m);

// Median of the finite values (mean of the two middle ones for an even count); NaN if none.
double median(Values v);
// Mean of the finite values; NaN if none.
double mean(Values v);

// Median of the finite y whose x lies in [x_lo, x_hi]; NaN if none.
double median_in_window(Values x_m, Values y, double x_lo_m, double x_hi_m);

// Least-squares straight line x = a + b y through the points (x_k, y_k) (x as a function of
// y, because rupture paths are steep).  NaN points are skipped; a, b NaN with < 2 points or
// all y equal.
struct LineXofY {
  double a_m = kNaN;  // x at y = 0
  double b = kNaN;    // dx/dy
};
LineXofY fit_line_x_of_y(Values x_m, Values y_m);

// Angle in degrees of the rising direction of the line x = a + b y, measured from the +x axis
// (the footwall side), in (0, 180): 90 = vertical, < 90 = the line rises toward +x (toward the
// footwall, like the fault plane y = x tan(beta), whose angle is beta), > 90 = it leans over
// the hanging wall.
double rising_angle_deg(double dx_dy);

}  // namespace scarp::analysis
