// Self-weight consolidation: settlements at increasing g-levels, the measured curve of Eq. 2,
// fitting it, comparing curves, and constrained moduli (MODEL.md section 7; paper Sec. 2.3).
//
// Units: lengths m, unit weights kN/m^3, stresses and moduli kPa (so gamma * depth is kPa).
//
// Measured curve [paper Eqs. 1-2]: the constrained modulus M = sigma_v / eps_v (Eq. 1) is
// M = B sigma^m kPa (Eq. 2, B = 4631, m = 0.4) with sigma the overburden at mid-depth H/2, so
// the bed's vertical strain is eps = sigma / M = sigma^(1-m) / B and the surface settlement
//     s(N) = H (gamma N H/2)^(1-m) / B.
// Settlements are reported relative to the 1 g state (the scanner's reference, and what the
// DEM measures): s_rel(N) = s(N) - s(1); for gamma 15.35 kN/m^3, H 0.2 m: 10 g 0.167 mm ...
// 80 g 0.718 mm.
//
// Numerical settlement [decision]: the mean over the central part of the bed of the surface
// elevation drop from the reference (1 g) state; central part = the central_fraction of the
// bed width [left, right] about its middle (default 0.6, as ConsolidationConfig), keeping away
// from the end walls.  Positive = downward.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "analysis/profile.h"

namespace scarp::analysis {

// Overburden (total = effective: dry sand) at depth D under N g: gamma N D, kPa (Eq. 4).
inline double overburden_kPa(double gamma_kN_m3, double g_level, double depth_m) {
  return gamma_kN_m3 * g_level * depth_m;
}

// Eq. 2: M = B sigma^m, kPa.
double eq2_modulus_kPa(double sigma_kPa, double B_kPa, double m);
// Eq. 2 integrated as above: the absolute settlement s(N), m.
double eq2_settlement_m(double g_level, double gamma_kN_m3, double H_m, double B_kPa, double m);
// s(N) - s(reference_g), m (reference_g = 1: relative to 1 g).
double eq2_settlement_relative_m(double g_level, double gamma_kN_m3, double H_m, double B_kPa,
                                 double m, double reference_g = 1.0);

// Mean of the finite surface elevations whose x lies in the central part of [left, right].
double mean_surface_elevation_m(Values x_m, Values surface_y_m, double bed_left_m,
                                double bed_right_m, double central_fraction = 0.6);
// Settlement of every scanned surface relative to surfaces[reference]: mean elevation of the
// reference minus mean elevation of each (central part), m, positive downward.
std::vector<double> settlements_m(Values x_m, std::span<const std::vector<double>> surfaces_y_m,
                                  std::size_t reference, double bed_left_m, double bed_right_m,
                                  double central_fraction = 0.6);

// Least-squares fit of Eq. 2's B and m to settlements s_k at g-levels N_k (relative to
// reference_g when reference_g > 0, absolute when reference_g <= 0): minimises
// sum (s_model(N_k; B, m) - s_k)^2.  For fixed m the best 1/B is linear least squares (closed
// form); m is found by a scan of [m_min, m_max] in 200 steps and a golden-section refinement.
struct Eq2Fit {
  bool ok = false;
  double B_kPa = kNaN;
  double m = kNaN;
  double rms_m = kNaN;  // residual RMS settlement
};
Eq2Fit fit_eq2(Values g_levels, Values settlement_m, double gamma_kN_m3, double H_m,
               double reference_g = 1.0, double m_min = 0.0, double m_max = 0.95);

// Constrained moduli from one consolidation level to the next (Eq. 1, M = d sigma / d eps with
// eps = settlement / H): the tangent modulus between the previous level and this one, from
// the surface's settlement, from Eq. 2's and from the top marker's, at the mid-point stress,
// and the secant modulus from the first level.  Settlements relative to the first level.
struct LevelState {
  double sigma_mid_kPa = 0;        // overburden at mid-depth
  double settlement_m = 0;         // the surface's
  double measured_m = 0;           // Eq. 2's
  double settlement_marker_m = 0;  // the top marker layer's
};
struct LevelModuli {
  double sigma_kPa;   // (sigma_prev + sigma) / 2: where the tangent moduli apply
  double M_kPa;       // surface settlement
  double M_eq2_kPa;   // Eq. 2
  double M_marker_kPa;
  double M_secant_kPa;
};
LevelModuli level_moduli(const LevelState& first, const LevelState& prev, const LevelState& now,
                         double H_m);

// Fit of M = B sigma^m to (sigma, M) pairs by least squares on log M = log B + m log sigma
// (positive values only).
struct PowerLawFit {
  bool ok = false;
  double B_kPa = kNaN;
  double m = kNaN;
  double rms_kPa = kNaN;  // RMS of M - B sigma^m over the points used
};
PowerLawFit fit_modulus_power_law(Values sigma_kPa, Values M_kPa);

// Error between a numerical and the measured settlement curve (same g-levels, m):
//   rms = sqrt(mean (num - meas)^2), reported in m and mm; relative = rms / sqrt(mean meas^2)
//   (a curve's RMS error as a fraction of the measured curve's RMS; no division by the zero
//   settlement at 1 g); max_abs = max |num - meas|.  NaN pairs are skipped.
struct CurveError {
  std::size_t points = 0;
  double rms_m = kNaN;
  double rms_mm = kNaN;
  double relative = kNaN;
  double max_abs_m = kNaN;
};
CurveError settlement_error(Values numerical_m, Values measured_m);

// Eq. 1: M = sigma_v / eps_v, kPa.
inline double constrained_modulus_kPa(double sigma_v_kPa, double eps_v) {
  return sigma_v_kPa / eps_v;
}
// Vertical strain of a slab (compression positive) from its thickness before and after.
inline double vertical_strain(double thickness_before_m, double thickness_after_m) {
  return (thickness_before_m - thickness_after_m) / thickness_before_m;
}

// Constrained modulus of the bed (or of a slab between two marker layers) from settlements:
// eps_v = settlement / thickness, sigma = the overburden at the slab's mid-depth at N g,
// M = sigma / eps (Eq. 1, secant from zero stress like Eq. 2).  For settlements measured from
// 1 g, pass the stress change sigma(N) - sigma(1) instead (secant from 1 g): use
// slab_modulus_kPa with the differences.
inline double slab_modulus_kPa(double delta_sigma_kPa, double settlement_m,
                               double thickness_m) {
  return delta_sigma_kPa / (settlement_m / thickness_m);
}

// Constrained modulus of every slab between consecutive marker layers (and between the base
// y = 0 and the lowest layer, and the top layer and the surface when surface_y_m > the top
// layer) from the layers' mean elevations in a reference state (g-level N_ref, e.g. 1 g) and a
// loaded state (N): eps = (t_ref - t) / t_ref, delta_sigma = gamma (N - N_ref) D_mid, D_mid the
// slab's mid-depth below the reference surface, M = delta_sigma / eps (secant from N_ref).
// Elevations ascending, m; the base does not move.  For a linear material of modulus M under
// self weight this returns M for every slab exactly (the strain is linear in depth).
struct SlabModulus {
  double y_bottom_m = kNaN, y_top_m = kNaN;  // reference elevations
  double mid_depth_m = kNaN;
  double eps_v = kNaN;
  double delta_sigma_kPa = kNaN;
  double M_kPa = kNaN;
};
std::vector<SlabModulus> slab_moduli(Values layer_y_ref_m, Values layer_y_m,
                                     double surface_y_ref_m, double surface_y_m,
                                     double gamma_kN_m3, double g_level, double g_ref = 1.0);

// Tangent constrained moduli between consecutive states: (sigma_k - sigma_{k-1}) /
// (eps_k - eps_{k-1}), reported at the mean stress of the two; result size n-1.
struct ModulusPoint {
  double sigma_kPa = kNaN;
  double M_kPa = kNaN;
};
std::vector<ModulusPoint> tangent_moduli(Values sigma_kPa, Values eps_v);

}  // namespace scarp::analysis
