// Choosing a disk material by its measured strength (scarp calibrate's strength part, issue 11):
// each point of a (friction, rolling friction) grid was measured by biaxial tests, and the
// point nearest a target peak friction angle and dilation angle is picked.  Pure functions.
//
// The rule, strength first (the angle the paper's Eq. 8 and its K0 come from), dilatancy next:
//   1. the candidates are the points whose peak friction angle is within `tolerance_deg` of
//      the target;
//   2. among them, the one whose dilation angle is nearest its target wins (equal: the nearer
//      peak angle; equal again: the first in grid order);
//   3. with no candidate, the point whose peak angle is nearest the target wins (equal: the
//      nearer dilation angle, then the first), and the pick says it missed the tolerance.
// A point whose peak or dilation angle is NaN (not measured) is never picked.
//
// Between grid points, the rolling friction that gives the target peak angle at one friction
// is read off the measured phi(mu_r) curve by linear interpolation on the first segment that
// brackets the target; outside the grid's range it is not extrapolated (NaN, with why).
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace scarp::analysis {

struct StrengthPoint {
  double friction = 0, rolling_friction = 0;
  double peak_friction_deg = 0, dilation_deg = 0;  // the measured means over the tests
};

struct StrengthPick {
  std::size_t index = 0;        // into the points; meaningful when `found`
  bool found = false;           // false: no point has both angles measured
  bool within_tolerance = false;
  std::string why;              // one line: which rule picked it, or why none was
};

StrengthPick pick_strength(std::span<const StrengthPoint> points, double target_peak_deg,
                           double target_dilation_deg, double tolerance_deg);

struct Interpolated {
  double value = 0;             // NaN when `missing` is set
  std::string missing;
};

// The rolling friction at which the peak angle of the points with this `friction` reaches
// target_peak_deg (the points need not be sorted; those with a NaN angle are left out).
Interpolated rolling_friction_for_peak(std::span<const StrengthPoint> points, double friction,
                                       double target_peak_deg);

}  // namespace scarp::analysis
