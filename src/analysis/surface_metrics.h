// Surface metrics an engineer uses for setback distances, from a surface profile dy(x) (the
// change of surface elevation since the start of faulting, surface.h).  All lengths in m
// (model scale; to_prototype_m in surface.h multiplies by N).
//
// Definitions [decisions: the paper reports these only qualitatively]:
//   * Smoothing: dy is smoothed and differentiated by the local quadratic fit of curvature.h
//     with half width smoothing_half_width_m (default 10 mm, about 3 D50): slopes of raw
//     granular surfaces are dominated by grain-scale bumps.
//   * Footwall level: the median of dy over the far-field window on the footwall (default
//     0.40..0.80 m, away from the scarp and from the end wall at 0.85 m).
//   * Uplift plateau: the median of dy over the plateau window on the hanging wall (default
//     -0.13..-0.09 m: between the moving end wall at -0.15 m and the paper's start of the
//     deformation at about -0.06 m), minus the footwall level.
//   * Scarp: the x of the largest |d(dy)/dx| between the two windows; max slope = that slope
//     (signed: negative when the surface falls toward the footwall, the reverse-fault case),
//     max_slope_deg = atan(|slope|) in degrees; angular distortion = max |d(dy)/dx|
//     (dimensionless; the initial surface is flat, so this is also the surface's max slope).
//   * Deformation zone at the surface: tol = max(edge_fraction * |uplift|, edge_tolerance_m)
//     (default 2 %: the zone is where dy is between 2 % and 98 % of the plateau).  Its
//     hanging-wall edge ("where the deformation begins", the paper's x ~ -60 mm) is found
//     walking from the scarp toward -x: the first x where the smoothed dy is back within tol of
//     the plateau level; its footwall edge walking from the scarp toward +x, the first x where
//     dy is back within tol of the footwall level (both interpolated linearly between samples;
//     NaN if the walk leaves the plateau or far-field window first).  Walking out from the
//     scarp, not in from the windows, keeps grain-scale bumps of the hanging wall and the
//     footwall (about 1 mm on these beds, as large as tol) from ending the walk early; the
//     price is that a bulge beyond the first return to the footwall level is left outside.
//   * Slope zone: the outermost x where |d(dy)/dx| exceeds slope_threshold (default 0.01).
//   * Equivalent width = |uplift| / max|d(dy)/dx| (exactly the width of a linear ramp; tends
//     to 0 for a sharp step; 2w for the profile (P/2)(1 - tanh(x/w))).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "analysis/curvature.h"
#include "analysis/profile.h"

namespace scarp::analysis {

struct SurfaceMetricsOptions {
  double smoothing_half_width_m = 0.010;
  Weighting weighting = Weighting::Tricube;
  double plateau_x_min_m = -0.130, plateau_x_max_m = -0.090;
  double far_field_x_min_m = 0.400, far_field_x_max_m = 0.800;
  double edge_fraction = 0.02;
  double edge_tolerance_m = 0.0;  // absolute floor on tol (e.g. the scan noise)
  double slope_threshold = 0.01;
};

struct SurfaceMetrics {
  double footwall_level_m = kNaN;
  double plateau_uplift_m = kNaN;     // hanging-wall plateau minus footwall level
  double scarp_x_m = kNaN;            // x of the max |slope|
  double max_slope = kNaN;            // signed d(dy)/dx at the scarp
  double max_slope_deg = kNaN;        // atan(|max_slope|), degrees
  double angular_distortion = kNaN;   // max |d(dy)/dx|
  double zone_start_x_m = kNaN;       // hanging-wall edge: where the deformation begins
  double zone_end_x_m = kNaN;         // footwall edge
  double zone_width_m = kNaN;         // end - start
  double slope_zone_start_x_m = kNaN; // outermost x with |slope| > slope_threshold
  double slope_zone_end_x_m = kNaN;
  double equivalent_width_m = kNaN;   // |uplift| / max|slope|
};

// x sorted ascending, dy may hold NaN gaps.
SurfaceMetrics surface_metrics(Values x_m, Values dy_m, const SurfaceMetricsOptions& opt = {});

// Horizontal strain of the surface, Lagrangian: ux = x1 - x0 of the surface disks (x0 their
// initial, x1 their displaced x), smoothed by the local quadratic fit over x0 and evaluated at
// the (initial) sample positions: ux(x0) and strain = d(ux)/dx0 (> 0 extension, < 0
// shortening).  disks selects which entries of x0/x1 to use (e.g. surface_disks() of the
// initial scan); empty = all.
struct HorizontalStrain {
  std::vector<double> x_m;     // the sample positions (initial coordinates)
  std::vector<double> ux_m;    // smoothed horizontal displacement
  std::vector<double> strain;  // d(ux)/dx, dimensionless
};
HorizontalStrain horizontal_strain(Values x0_m, Values x1_m, Values sample_x_m,
                                   double half_width_m,
                                   std::span<const std::size_t> disks = {},
                                   Weighting w = Weighting::Tricube);

// The extremes of the horizontal strain between x_min_m and x_max_m (inclusive): the largest
// extension (max strain) and the largest shortening (min strain) with their x; NaN when no
// finite strain lies there.  The first sample wins a tie.
struct StrainExtremes {
  double max_extension = kNaN, x_max_extension_m = kNaN;
  double max_shortening = kNaN, x_max_shortening_m = kNaN;
};
StrainExtremes strain_extremes(const HorizontalStrain& hs, double x_min_m, double x_max_m);

}  // namespace scarp::analysis
