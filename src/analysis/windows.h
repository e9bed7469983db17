// The surface analysis windows from the fault's geometry, and whether a profile reached them.
//
// The surface metrics (surface_metrics.h) read two levels off a profile: the far-field
// footwall (the reference) and the hanging wall's plateau.  A window placed by fixed
// coordinates lies inside the deformed zone as soon as the dip, the thickness or the box
// changes (a 45 degree fault emerges 200 mm from the tip of a 200 mm bed, where a 60 degree
// one leaves the footwall flat).  So the windows are placed from the geometry, and each one is
// checked on the measured profile before any metric that depends on it is reported.
//
// Placement [decisions; x = 0 at the fault tip, the footwall at x > 0, H the bed height]:
//   * emergence distance E = H / tan(dip): where the fault plane, projected, meets the surface.
//     A reverse rupture bends over the footwall beyond it; a normal one steepens short of it.
//   * far-field window: from E + kFarFieldMargin H (the footwall's bulge and drag beyond the
//     emergence: measured on the study's beds, the footwall at 60 degrees still rises 2.8 mm at
//     E + 0.9 H in a 500 mm box and 0.5 mm beyond E + 0.9 H in the paper's 1000 mm box) to
//     kEndClearance H short of wall 3 (the end wall's own boundary layer).
//   * plateau window: from a clearance past wall 4 at its innermost position over the throw (a
//     reverse block moves it in by slip cos(dip)) to the hanging-wall edge of the deformation.
//     Reverse: clearance kWallClearance H (wall 4 pushes the sand, which rises with the block:
//     the plateau is flat to within 1 mm 20 mm from it); edge at x = -kHangingWallEdge H (the
//     paper's -60 mm for H = 200 mm).  Normal: wall 4 moves away from the sand, whose active
//     wedge slumps after it over H tan(45 - phi/2), about 0.6 H for the disks' phi of about 30
//     degrees: clearance kNormalWallClearance H; the hanging wall's graben reaches further from
//     the tip (x = -76 mm at 80 g on the default bed): edge at x = -kNormalHangingWallEdge H.
//   * a window shorter than kMinWindow H does not fit: the box is too short for this geometry.
// Check [decision], on the profile dy(x) (the surface change since faulting began) smoothed as
// the metrics smooth it, with tol = max(f x throw, kLevelDiameters x dmax) (the raw profile's
// grain-scale bumps reach half the largest diameter: +-3 mm with the default example's 6 mm
// disks, and a window is only two or three smoothing widths long):
//   * reached: the window fits, holds samples, its smoothed profile is flat (the medians of its
//     two halves differ by at most the far field's tol: a trend across the window, not the
//     grain-scale bumps) and its median is where it should be: within tol of 0 for the far
//     field (f = kFarFieldLevelFraction: every level is read against it), of +throw for a
//     reverse plateau and of -throw for a normal one (f = kPlateauLevelFraction: a hanging wall
//     thickens or thins as the block's end wall pushes or pulls it - measured at 45 degrees, the
//     whole hanging wall stood 2-4 mm above a 50 mm throw -, while a window inside the deformed
//     zone sits far below the throw or leans).
#pragma once

#include <string>
#include <vector>

#include "analysis/profile.h"
#include "analysis/surface_metrics.h"

namespace scarp::analysis {

inline constexpr double kFarFieldMargin = 1.0;    // x H beyond the emergence distance
inline constexpr double kEndClearance = 0.25;     // x H from wall 3
inline constexpr double kWallClearance = 0.1;     // x H from wall 4 (reverse)
inline constexpr double kHangingWallEdge = 0.3;   // x H: the plateau window ends at x = -0.3 H
inline constexpr double kNormalWallClearance = 0.6;    // x H from wall 4 (normal)
inline constexpr double kNormalHangingWallEdge = 0.5;  // x H (normal)
inline constexpr double kMinWindow = 0.1;         // x H: the shortest window
inline constexpr double kFarFieldLevelFraction = 0.05;  // of the throw
inline constexpr double kPlateauLevelFraction = 0.10;   // of the throw
inline constexpr double kLevelDiameters = 0.5;    // of the largest disk diameter

struct FaultGeometry {
  double height_m = 0.2;
  double dip_deg = 60;
  bool normal = false;           // the sense: the hanging wall moves down
  double throw_m = 0.05;         // the largest (final) throw
  double box_left_m = -0.15, box_right_m = 0.85;  // walls 4 and 3 at zero throw
};

double emergence_distance_m(const FaultGeometry& g);

// A window and, once checked, what the profile showed there.
struct Window {
  double x_min_m = 0, x_max_m = 0;
  bool fits = false;       // at least kMinWindow H long inside the box
  bool reached = false;    // fits, and the profile is flat at the expected level there
  double level_m = kNaN;   // median of the smoothed profile in the window
  double trend_m = kNaN;   // median of its right half minus median of its left half
  std::string reason;      // why not reached (empty when reached)
};

struct Windows {
  Window plateau, far_field;
};

// The windows of a geometry, unchecked.
Windows place_windows(const FaultGeometry& g);

// The box walls a geometry needs for both windows to fit (with no other change): the largest
// box_left_m and the smallest box_right_m.
struct BoxNeed {
  double box_left_m = 0, box_right_m = 0;
};
BoxNeed box_needed(const FaultGeometry& g);

// The placed windows checked on one profile (x ascending, dy may hold NaN gaps) at a throw;
// smoothing_half_width_m as the surface metrics use; dmax_m the largest disk diameter.
Windows check_windows(const Windows& placed, const FaultGeometry& g, Values x_m, Values dy_m,
                      double throw_m, double smoothing_half_width_m, double dmax_m);

// The surface metrics' options with their plateau and far-field windows set to these.
SurfaceMetricsOptions with_windows(SurfaceMetricsOptions o, const Windows& w);

// The metrics with every value that depends on a window not reached set to NaN: without the
// far field nothing is measured (every level, the scarp and the zone are read against it; a
// zone that runs past the box puts the steepest slope elsewhere); without the plateau all but
// the footwall level.
SurfaceMetrics only_measured(const SurfaceMetrics& m, const Windows& w);

// The one-line reason of a window not reached, with the box that would do ("the box is too
// short for this dip: the far field ... (box_right_m >= 0.385 m would do)").
std::string box_advice(const FaultGeometry& g, const Windows& w);

}  // namespace scarp::analysis
