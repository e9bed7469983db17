// The major faulting-induced distortion zone (shear band), the paper's method (MODEL.md
// section 8, paper Sec. 2.3 / Fig. 12): on every marker layer find the two hinges of the
// flexure (points of minimum radius of curvature, curvature.h); connect the hanging-wall-side
// hinges across the layers into the UPPER bound and the footwall-side hinges into the LOWER
// bound; the zone between them is the distortion zone.
//
// Per layer (ZoneLevel): width = x_lower - x_upper, the horizontal distance between the layer's
// two hinges (>= 0 by construction: the footwall-side hinge lies at larger x); centre = the
// midpoint of the two hinges.  Between layers, the bounds are the polylines through the hinges
// ordered by elevation and bound_x_at / zone_width_at interpolate them linearly in y.
// The two hinges of one layer are at different elevations (the hanging-wall one is uplifted,
// by up to the throw), so besides the layer's hinge-to-hinge width each level also reports
// band_width = zone_width_at(centre_y), the horizontal distance between the two bound
// polylines at one elevation; for straight parallel bounds of dip theta whose hinges on a layer
// are W apart horizontally and u apart vertically, band_width = W + u / tan(theta).
//
// Near-surface dip of the rupture [decision]: the straight line x = a + b y fitted by least
// squares through the zone centres of the top k layers (default 3; k = 2 is the line through
// two centres) at or below dip_max_elevation_m; its angle from horizontal in degrees, measured from the +x (footwall) side, as
// the fault dip beta is: 90 vertical, < 90 rising toward the footwall (the rupture "curving out
// over the footwall" gives a smaller angle than 60 near the surface).  A line leaning back over
// the hanging wall (an angle of 90 or more, e.g. centres that jump between two strands from one
// layer to the next) is not a dip of the rupture: the dip is then not found (NaN, with the
// reason in dip_not_found), never a number outside (0, 90).
//
// Continuity of the bounds [decision; issue 15]: a bound is a continuous line through the
// layers, so a hinge that jumps away from its neighbours and back (a secondary bend picked on
// one layer) is not part of it.  For each bound separately, a level's residual is how far its
// hinge's x lies outside the interval spanned by the hinges of the levels just below and just
// above it (0 when it lies between them, as on any bound that runs steadily one way, however
// fast it flattens); the lowest and highest levels have one neighbour, and their interval runs
// from it to the straight continuation (in elevation) of the two nearest levels.  A residual
// is an outlier when it exceeds max(min_jump_m, 3 x 1.4826 x the median absolute residual of
// that bound).  A level next to a true outlier looks out of line too, so of the levels with an
// outlier the one set aside is the one whose removal leaves the least total excess (residual
// beyond tolerance, both bounds); of two that leave the same, the lower.  The residuals are
// recomputed without it, and so on while an outlier is left and more than three levels
// remain.  A level set aside keeps neither hinge:
// it is listed in `set_aside` with its residual, and widths, bounds and the dip use the others.
//
// Throw at which the rupture reaches the surface [decision, the paper is silent]: a buried
// fault spreads each increment of uplift over a surface width of the order of the bed
// thickness H or more; once the shear band outcrops, each further increment is taken up across
// the band (tens of mm).  So for every throw increment k (profile k minus profile k-1; the first
// minus zero) the increment's equivalent width W_k = |P_k| / max|d(delta)/dx| is computed
// (P_k the increment's hanging-wall plateau minus its footwall level, as in surface_metrics.h,
// slopes by the smoothing of curvature.h).  The rupture has reached the surface at the first
// throw k with W_k <= max_width_m (default 50 mm = H/4) and (persist, default) W stays <=
// max_width_m for every later increment.  An alternative criterion is offered too: the first
// throw at which the total profile's max |slope| exceeds a slope angle.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include <string>

#include "analysis/curvature.h"
#include "analysis/markers.h"
#include "analysis/profile.h"
#include "analysis/surface_metrics.h"

namespace scarp::analysis {

struct LayerHinges {
  int tag = 0;
  double elevation_m = kNaN;  // the layer's nominal (initial) elevation
  HingePair hinges;
};

struct ZoneLevel {
  int tag = 0;
  double elevation_m = kNaN;
  double upper_x_m = kNaN, upper_y_m = kNaN;  // hanging-wall-side hinge
  double lower_x_m = kNaN, lower_y_m = kNaN;  // footwall-side hinge
  double width_m = kNaN;                      // lower_x - upper_x (hinge to hinge)
  double centre_x_m = kNaN, centre_y_m = kNaN;
  double band_width_m = kNaN;                 // zone_width_at(centre_y) (NaN outside)
};

struct SetAsideLevel {
  int tag = 0;
  double elevation_m = kNaN;
  bool upper = true;                  // which bound's hinge jumped
  double residual_m = kNaN;           // its distance (x) from the line through its neighbours
  double tolerance_m = kNaN;          // the outlier threshold it exceeded
};

struct ContinuityOptions {
  bool enabled = true;
  double min_jump_m = 0.015;          // never call a residual below this an outlier (5 largest
                                      // disk diameters: grain-scale scatter of a hinge is less)
};

struct DistortionZone {
  std::vector<ZoneLevel> levels;      // layers with both hinges, ascending elevation
  std::vector<SetAsideLevel> set_aside;  // levels whose hinge broke the bound's continuity
  double near_surface_dip_deg = kNaN; // see the header comment; NaN when not found
  std::string dip_not_found;          // why it is NaN ("" when found)
  LineXofY near_surface_line;         // the fitted line x = a + b y
  double mean_width_m = kNaN;         // mean of the levels' width_m
  double max_width_m = kNaN;
  double mean_band_width_m = kNaN;    // mean of the finite band_width_m
};

// The hinges of every layer: each current shape's gaps of up to max_gap_m are filled (linear
// interpolation, profile.h), then find_hinges.  The elevation of a layer is the mean_y_m of the
// initial shape with the same tag (initial may be empty: then the current mean_y_m).
std::vector<LayerHinges> layer_hinges(std::span<const LayerShape> now,
                                      std::span<const LayerShape> initial,
                                      const HingeOptions& opt = {}, double max_gap_m = 0.010);

// The hinges of every marker layer from the disks themselves (recommended): layer_points
// (markers.h: deformed shape with the layer's initial roughness removed) and find_hinges on
// the evaluation grid xe_m.  x0, y0 initial and x1, y1 current centres, tag per disk.  The
// elevation of a layer is its initial mean centre elevation.
std::vector<LayerHinges> layer_hinges_from_disks(Values x0_m, Values y0_m, Values x1_m,
                                                 Values y1_m, std::span<const int> tag,
                                                 Values xe_m, const HingeOptions& opt = {});

// dip_max_elevation_m: only layers whose nominal elevation is at most this enter the dip fit
// (the study leaves out the marker layer at the free surface: its hanging-wall hinge is the
// broad bend where the surface starts to fall, not the rupture).
DistortionZone distortion_zone(std::span<const LayerHinges> layers,
                               std::size_t top_layers_for_dip = 3,
                               double dip_max_elevation_m = kInf,
                               const ContinuityOptions& continuity = {});

// x of the upper (hanging-wall-side) or lower (footwall-side) bound at elevation y (linear in y
// between hinges; NaN outside the bound's elevation range).
double bound_x_at(const DistortionZone& z, bool upper, double y_m);
// lower_x(y) - upper_x(y).
double zone_width_at(const DistortionZone& z, double y_m);

struct OutcropOptions {
  SurfaceMetricsOptions metrics;  // windows and smoothing for each increment
  double max_width_m = 0.050;
  bool persist = true;
};

struct OutcropResult {
  bool reached = false;
  double throw_m = kNaN;                  // throw at which the rupture reached the surface
  std::size_t index = 0;                  // its index in the sequence
  std::vector<double> increment_width_m;  // W_k of every increment (NaN: no uplift)
};

// throws_m ascending; profiles[k] is dy(x) at throws_m[k] on the samples x_m.
OutcropResult rupture_outcrop_throw(Values throws_m, Values x_m,
                                    std::span<const std::vector<double>> profiles_dy_m,
                                    const OutcropOptions& opt = {});

// The first throw at which max |d(dy)/dx| (smoothed as in surface_metrics) exceeds
// tan(slope_deg); NaN if never.
double first_throw_slope_exceeds(Values throws_m, Values x_m,
                                 std::span<const std::vector<double>> profiles_dy_m,
                                 double slope_deg, const SurfaceMetricsOptions& opt = {});

}  // namespace scarp::analysis
