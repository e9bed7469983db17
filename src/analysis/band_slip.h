// The band's thickness from the slip across it, with no smoothing length (issue 15).
//
// The strain field (band.h) cannot resolve a band thinner than its own neighbourhood (two of
// the run's largest disks), and the hinge method smooths the marker layers over 3.36 of them,
// so both measures widen with the disks even where the band does not (docs/fidelity.md,
// factor 7).  Here every disk is one sample.  Across the band the displacement along it (since
// the start of faulting) falls from the hanging wall's to the footwall's, often in more than one
// strand with a ramp between them; how wide the zone is that carries the slip is read off that
// profile directly:
//   - per slab (disks whose current centre lies within slab_m / 2 of the elevation), each
//     disk's distance s perpendicular to the strain field's centreline (its centre and dip,
//     band.h) and its displacement u along the centreline;
//   - the two sides' levels: the medians of u over the disks in the window's outer strips,
//     s in [-W, -(1 - f) W] and [(1 - f) W, W] (W = half_window_m, the same fixed length for
//     every disk size; f = end_fraction), and the slip D between them;
//   - the profile made monotone by isotonic regression (pool adjacent violators: no length, no
//     parameter), and the positions where it crosses each fraction q of the way from one level
//     to the other (linear between the two disks that straddle it);
//   - the zone's thickness is the distance between the 10 % and 90 % crossings, its core's
//     between 25 % and 75 %.  For a single band whose strain across it is Gaussian (standard
//     deviation sigma, full width at half maximum 2.355 sigma), these are 2.563 sigma and
//     1.349 sigma; for two sharp strands carrying the slip in parts, the distance between the
//     strands where each fraction falls.
// The measure cannot resolve less than the disks' own spacing across the band: its floor is the
// grain itself, not a length of the analysis (the x range, which the caller may keep clear of
// the walls, decides only which disks are sampled).  A slab is not measured (NaN, with the
// reason) without a centreline from the strain field (a centre and a dip in (0, 90)), when
// either outer strip holds fewer than min_end_disks disks (the window leaves the bed, the block
// or the x range), when the slip is not larger than min_slip_to_spread times the strips' own
// spread (median absolute deviation about their levels, summed) and than min_slip_m, when the
// monotone profile does not reach the 10 % and 90 % levels inside the window, or when the zone
// reaches the outer strips (a crossing inside one, or the monotone fit changing by more than
// max_strip_drift of the slip across one: its levels would be its own tail).
// Disks with a non-finite displacement are skipped.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "analysis/band.h"
#include "analysis/profile.h"

namespace scarp::analysis {

// Isotonic (pool adjacent violators) fit of u at increasing s: the non-increasing sequence
// closest to u in least squares when decreasing, else the non-decreasing one.  u in the order
// of the samples (sorted by s by the caller).
std::vector<double> isotonic_fit(Values u, bool decreasing);

// Where a monotone sequence f (sampled at increasing s; falling or rising) first crosses level,
// walking from its first sample: s linear between the two samples that straddle it; NaN when it
// never does, or when its first sample is already past the level (the crossing lies before it).
double monotone_crossing(Values s, Values f, double level, bool falling);

struct SlipZoneOptions {
  double slab_m = 0.010;
  double half_window_m = 0.100;   // W: the profile across the band spans s in [-W, W]
  double end_fraction = 0.25;     // f: the outer strips that give the two sides' levels
  std::size_t min_end_disks = 5;   // >= 1
  double min_slip_to_spread = 5.0;
  double min_slip_m = 1e-6;        // and an absolute floor (a rigid field's rounding is no slip)
  double max_strip_drift = 0.05;   // the fit's change across an outer strip, as a fraction of the slip
  double x_min_m = -kInf, x_max_m = kInf;
};

struct SlipZoneSlice {
  double elevation_m = kNaN;
  std::size_t disks = 0;           // in the window
  double dip_deg = kNaN;           // of the centreline (the strain field's)
  double slip_m = kNaN;            // D, hanging wall's level minus footwall's (signed)
  double thickness_m = kNaN;       // between the 10 % and 90 % crossings, perpendicular
  double core_thickness_m = kNaN;  // between the 25 % and 75 % crossings
  double centre_x_m = kNaN;        // where the 50 % crossing meets the slab's elevation
  double hanging_wall_level_m = kNaN, footwall_level_m = kNaN;  // the two sides' levels of u
  double s10_m = kNaN, s90_m = kNaN;  // the 10 % and 90 % crossings
  std::string not_measured;        // "" when measured
  // the profile (cold: for the figure): the window's disks sorted by s, their u, the monotone fit
  std::vector<double> profile_s_m, profile_u_m, profile_fit_m;
};

struct BandFromSlip {
  std::vector<SlipZoneSlice> slices;  // one per slice of the strain field's band, same order
  double mean_thickness_m = kNaN;     // over the slices with a thickness
  double mean_core_thickness_m = kNaN;
  double half_window_m = kNaN;        // W, as used
  double end_fraction = kNaN;         // f, as used
  std::size_t measured = 0;
};

// x0/y0 the disks' centres at the start of faulting, x1/y1 now; the centreline is the strain
// field's.  Throws std::invalid_argument on a size mismatch or bad options.
BandFromSlip band_from_slip(Values x0_m, Values y0_m, Values x1_m, Values y1_m,
                            const BandFromStrain& centreline, const SlipZoneOptions& o = {});

}  // namespace scarp::analysis
