// The surface scan (the centrifuge's in-flight laser scanner) and the surface profile.
//
// The elevation of the top of the material at a sample position x is
//     s(x) = max over disks with |x - xc| <= r  of  yc + sqrt(r^2 - (x - xc)^2),
// the highest point of any disk above x.  Optionally the scan is made with a probe of radius
// rho > 0 (a disk lowered from above until it touches the material, its lowest point reported):
//     s(x) = max over disks with |x - xc| <= r + rho of yc + sqrt((r + rho)^2 - (x - xc)^2) - rho,
// which bridges the narrow dips between surface grains as a laser spot of finite size does;
// rho = 0 is the exact top.  A sample with no disk within reach is a gap: NaN (fill_gaps in
// profile.h closes gaps by interpolation).  Each disk visits only the samples under it (the
// samples sorted once, located by binary search), so 80 000 disks x 500 samples costs about
// 80 000 x (a few samples) operations.  Ties go to the lower disk index (deterministic).
//
// The surface profile (the paper's "surface deformation profile") is
//     dy(x) = s(x) - s0(x),
// s0 the scan of the initial (pre-faulting) state at the same sample positions.
#pragma once

#include <cstddef>
#include <vector>

#include "analysis/profile.h"

namespace scarp::analysis {

struct ScanOptions {
  double probe_radius_m = 0.0;  // 0: the exact top of the disks
};

struct SurfaceScan {
  std::vector<double> x_m;    // the sample positions, as given
  std::vector<double> y_m;    // surface elevation; NaN = gap (no disk under x)
  std::vector<long> top_disk; // index of the disk that sets y_m, -1 for a gap
};

// Scans the disks (centres x, y, radii r, m) at the sample positions sample_x_m (any order).
// Throws std::invalid_argument on size mismatches or a negative probe radius.
SurfaceScan scan_surface(Values x_m, Values y_m, Values r_m, Values sample_x_m,
                         const ScanOptions& opt = {});

// dy(x) = now - initial, sample by sample (NaN where either is a gap).  Throws if the two
// scans were not made at the same sample positions.
std::vector<double> surface_change(const SurfaceScan& now, const SurfaceScan& initial);

// The distinct disks that set the surface somewhere (the disks the scanner sees), ascending.
std::vector<std::size_t> surface_disks(const SurfaceScan& scan);

// Model length -> prototype length at N g (centrifuge scaling: lengths scale by N).
inline double to_prototype_m(double model_m, double g_level) { return model_m * g_level; }
inline double to_model_m(double prototype_m, double g_level) { return prototype_m / g_level; }

}  // namespace scarp::analysis
