// The shear band's thickness from the strain field (issue 15), beside the paper's hinge method
// (distortion_zone.h).
//
// The band is where the disks' shear strain (strain.h, since the start of faulting) is high.
// In horizontal slabs at given elevations (disks whose current centre lies within slab_m / 2
// of the elevation), the strain profile across x is the mean strain of the disks within
// smooth_m of points bin_m apart (a moving average over a few disk diameters).  Per slab:
//   - the band's centre is the midpoint of its half-height edges (below; the peak's x when an
//     edge is not found);
//   - its horizontal width is the full width at half height above the slab's background (the
//     median of the profile): walking out from the peak to where the profile falls below
//     background + (peak - background) / 2, linearly interpolated between bins.  A second strand
//     separated by a dip below half height is not part of it;
//   - the centreline's dip at the slab is the angle (rising_angle_deg, profile.h) of the line
//     fitted through the centres of the slab and its neighbours below and above (two at the
//     ends);
//   - its thickness is measured perpendicular to the centreline: width x sin(dip).  A band of
//     thickness t dipping at theta is t / sin(theta) wide horizontally (40 mm at 25 deg is 95 mm
//     wide), which is what the paper's hinge widths at one elevation measure.
// A slab is not measured (NaN, with the reason) when it holds too few disks, when its peak is
// less than min_peak_ratio times its background, or when the half-height crossing lies
// outside [x_min, x_max].  A dip outside (0, 90) gives no thickness (the centres of that slab's
// neighbours lean back over the hanging wall: two strands, not one band).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "analysis/profile.h"

namespace scarp::analysis {

struct BandOptions {
  std::vector<double> elevations_m;  // slab centres
  double slab_m = 0.010;
  double bin_m = 0.002;
  double smooth_m = 0.003;           // half-width of the moving average (one largest diameter)
  double x_min_m = -kInf, x_max_m = kInf;
  double min_peak_ratio = 2.0;
  std::size_t min_disks = 20;
};

struct BandSlice {
  double elevation_m = kNaN;
  std::size_t disks = 0;
  double peak_strain = kNaN, background_strain = kNaN;
  double centre_x_m = kNaN;
  double width_m = kNaN;       // horizontal, at half height
  double dip_deg = kNaN;       // of the centreline, from +x (the fault dip's convention)
  double thickness_m = kNaN;   // perpendicular to the centreline
  std::string not_measured;    // why the width or the thickness is NaN ("" when measured)
};

struct BandFromStrain {
  std::vector<BandSlice> slices;    // ascending elevation
  double mean_thickness_m = kNaN;   // over the slices with a thickness
  double mean_width_m = kNaN;       // over the slices with a width
  std::size_t measured = 0;         // slices with a thickness
};

// x_m, y_m: the disks' current centres; shear: their shear strain (NaN = not known, skipped).
// Two passes: horizontal slabs give the centres, then each slab is profiled again along the
// centreline through its neighbours' centres (x - (dx/dy)(y - y_slab)), so that the slab's
// thickness does not smear an inclined band.
BandFromStrain band_from_strain(Values x_m, Values y_m, Values shear, const BandOptions& o);

}  // namespace scarp::analysis
