// Per-disk local strain between a reference and a current configuration (for particle
// pictures), the Falk & Langer (1998) best-fit deformation gradient as OVITO's "atomic strain"
// in 2D.
//
// For disk i, its neighbours j are the disks whose REFERENCE centre lies within cutoff_m of
// i's reference centre.  With d0 = X_j - X_i (reference) and d = x_j - x_i (current), the
// deformation gradient minimising sum_j |d - F d0|^2 is
//     F = (sum d d0^T) (sum d0 d0^T)^-1,
// the Green-Lagrange strain E = (F^T F - I) / 2 (zero for any rigid motion, rotation included),
// and
//     shear  = sqrt(E_xy^2 + ((E_xx - E_yy)/2)^2)   (OVITO's 2D von Mises invariant: the radius
//                                                    of Mohr's circle of E),
//     areal  = E_xx + E_yy                          (2D volumetric; det(F) - 1 to first order),
//     D2min  = min sum_j |d - F d0|^2 / count        (non-affine residual per neighbour, m^2).
// For the simple shear F = [[1, g], [0, 1]]: E = [[0, g/2], [g/2, g^2/2]], shear =
// (g/2) sqrt(1 + g^2/4).  Needs >= 2 neighbours not all on one line (ok = false and NaN
// otherwise).  Neighbours are found on a uniform cell grid (cell = cutoff) in index order, so
// the result is deterministic.
#pragma once

#include <cstddef>
#include <vector>

#include "analysis/profile.h"

namespace scarp::analysis {

struct DiskStrain {
  bool ok = false;
  std::size_t neighbours = 0;
  double Fxx = kNaN, Fxy = kNaN, Fyx = kNaN, Fyy = kNaN;
  double Exx = kNaN, Exy = kNaN, Eyy = kNaN;
  double shear = kNaN;
  double areal = kNaN;
  double d2min_m2 = kNaN;
};

std::vector<DiskStrain> disk_strain(Values x0_m, Values y0_m, Values x1_m, Values y1_m,
                                    double cutoff_m);

}  // namespace scarp::analysis
