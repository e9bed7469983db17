// Stress-dependent contact stiffness (the paper's Eq. 13, MODEL.md section 4):
//
//   kn = Kn0 (sigma_v' / sigma_v0')^m,   ks = kn / (kn/ks ratio),
//   sigma_v' = rho_bulk N g D,  sigma_v0' = rho_bulk g D_ref  =>  kn = Kn0 (N D / D_ref)^m,
//
// D the ball's depth below the free surface above it (D >= the floor, D50 by default), N the
// g-level.  The free surface is found in vertical columns: the top of the highest disk whose
// centre lies in the column, interpolated linearly between column centres.
#pragma once

#include <vector>

namespace scarp {

class World;

struct DepthStiffness {
  double kn0 = 0.5e7;              // N/m
  double exponent = 0.4;           // m
  double kn_over_ks = 3.0;
  double reference_depth = 0.010;  // m (sigma_v0' at this depth at 1 g)
  double depth_floor = 2.98e-3;    // m
  double column_width = 0.0;       // m; 0 = the largest disk diameter
  bool stress_dependent = true;    // false: kn = Kn0 for every ball
};

// Ball stiffness for a depth (m) and g-level.
double depth_kn(const DepthStiffness& law, double depth, double g_level);

// The factor on every stiffness that makes the dimensionless stiffness kappa = Kn / (p t) at
// `depth` the same at g-level g as the law gives at g_ref.  The mean stress p at a depth is
// proportional to the g-level, so the factor is (kn(g_ref) / g_ref) / (kn(g) / g):
// (g / g_ref)^(1 - m) under Eq. 13 above its depth floor, g / g_ref for a constant Kn, and
// exactly 1 at g = g_ref.
double kappa_holding_scale(const DepthStiffness& law, double depth, double g_ref, double g);

// Free-surface elevation (m) above each ball of the world.
std::vector<double> surface_above_balls(const World& w, double column_width);

// Sets every ball's kn, ks from its depth and the world's g-level.
void apply_depth_stiffness(World& w, const DepthStiffness& law);

}  // namespace scarp
