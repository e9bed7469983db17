// What a biaxial compression test measures of a granular material (2D, unit thickness; stresses
// and strains compression-positive, as in soil mechanics):
//
//   mobilised friction angle  sin(phi) = (sigma1 - sigma3) / (sigma1 + sigma3)
//   volumetric (area) strain  eps_v = eps_1 + eps_3           (> 0: contraction)
//   dilation angle            sin(psi) = -(d eps_v / d eps_1) / (2 - d eps_v / d eps_1)
//                             (= -d eps_v / d gamma, gamma = eps_1 - eps_3: > 0 when dilating)
//   E50                       secant modulus to half the peak deviator, from the start of
//                             shearing; nu the lateral over axial strain on the same segment
//   Mohr-Coulomb envelope     t = c cos(phi) + s sin(phi) over the tests' Mohr circles
//                             (s = (sigma1 + sigma3) / 2, t = (sigma1 - sigma3) / 2)
//
// E50 and nu are the 2D (plane) constants of a disk assembly.  A measure that a curve cannot
// give (no peak inside the curve, too few points for a slope, one test for an envelope) is NaN
// with its reason, never a number.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace scarp::analysis {

// One state of the shearing phase: strains from its start (axial > 0 when shortening,
// lateral > 0 when narrowing) and the principal stresses, Pa.
struct BiaxialPoint {
  double axial_strain = 0, lateral_strain = 0;
  double sigma1_Pa = 0, sigma3_Pa = 0;
};

inline double volumetric_strain(const BiaxialPoint& p) { return p.axial_strain + p.lateral_strain; }
// degrees; NaN unless sigma1 + sigma3 > 0
double mobilised_friction_deg(double sigma1_Pa, double sigma3_Pa);
// degrees, from d eps_v / d eps_1; NaN where the ratio gives no angle (|sin| > 1)
double dilation_angle_deg(double dvol_daxial);

struct BiaxialStrength {
  double peak_friction_deg = 0;      // the largest mobilised friction angle ...
  double peak_axial_strain = 0;      // ... at this axial strain
  double peak_sigma1_Pa = 0, peak_sigma3_Pa = 0;
  double critical_friction_deg = 0;  // mean over the last critical_window of axial strain
  double critical_sigma1_Pa = 0, critical_sigma3_Pa = 0;
  double dvol_daxial_at_peak = 0;    // least-squares slope over slope_window about the peak
  double dilation_deg_at_peak = 0;
  double E50_Pa = 0, poisson = 0;    // 2D constants of the first loading
  std::vector<std::string> missing;  // "key: why" for each NaN above
};

// The curve in order of increasing axial strain, its first point the start of shearing.
// critical_window and slope_window are axial strains (0.05 and 0.01 by default).
BiaxialStrength biaxial_strength(std::span<const BiaxialPoint> curve,
                                 double critical_window = 0.05, double slope_window = 0.01);

struct MohrCoulomb {
  double friction_deg = 0, cohesion_Pa = 0;
  int tests = 0;
  std::string missing;  // why friction and cohesion are NaN (fewer than two distinct circles)
};
// Least-squares envelope of t against s over the circles (sigma1[k], sigma3[k]).
MohrCoulomb mohr_coulomb_fit(std::span<const double> sigma1_Pa, std::span<const double> sigma3_Pa);

}  // namespace scarp::analysis
