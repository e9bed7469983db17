// Smoothing, derivatives, curvature and the hinges of a flexed marker layer.
//
// Smoothing (used by every derivative in the analysis layer): a moving least-squares quadratic
// ("LOESS" of degree 2).  At an evaluation point xe the points with |x - xe| < h (h the half
// width, m) are fitted by weighted least squares with
//     y ~ a + b (x - xe) + c (x - xe)^2,
// giving the smoothed value a, slope y' = b and second derivative y'' = 2c at xe.  Weights:
//   * Tricube (default): w = (1 - |u|^3)^3, u = (x - xe)/h: smooth in xe, so the derivative
//     profiles have no jumps as points enter and leave the window;
//   * Uniform: w = 1 for |u| <= 1 (on evenly spaced data this is the Savitzky-Golay filter).
// A quadratic is reproduced exactly by either weighting, whatever the window, so a parabola's
// curvature comes out exact.  Near the ends of the data the window is one-sided (still a valid
// fit, but noisier).  NaN samples are skipped; a fit needs >= 3 distinct x with positive weight.
//
// Curvature: kappa = y'' / (1 + y'^2)^(3/2), 1/m, signed: kappa > 0 concave up (valley),
// kappa < 0 concave down (crest).  Radius of curvature R = 1/|kappa| = (1 + y'^2)^1.5 / |y''|.
//
// Hinges (MODEL.md section 8, the paper's "points of minimum radius of curvature"): a
// reverse-fault monocline of a marker layer is high on the hanging wall (x < 0) and low on
// the footwall, so going toward +x it bends first concave down (the hanging-wall-side hinge)
// then concave up (the footwall-side hinge).  find_hinges picks, among the candidate local
// extrema of kappa, the pair (concave-down at smaller x, concave-up at larger x; the senses
// swap with left_hinge_concave_down = false, e.g. for a normal fault) with the largest
// |kappa_1| + |kappa_2|, i.e. the two strongest curvature extrema of opposite sign in the
// expected order.  Candidates [decisions, for robustness]: only samples whose smoothing window
// lies wholly inside the valid data (one-sided fits at the ends of a layer are noisy), inside
// [x_min, x_max], with radius below max_radius_m and |kappa| >= min_relative_strength x the
// largest |kappa| of the candidates' window (default 0.1: round-off and small wiggles on
// straight parts never count).  Extrema positions are refined by a parabola through the three
// samples around each.
#pragma once

#include <cstddef>

#include "analysis/profile.h"

namespace scarp::analysis {

enum class Weighting { Tricube, Uniform };

struct LocalFit {
  bool ok = false;
  double value = kNaN;   // smoothed y at xe
  double slope = kNaN;   // dy/dx
  double second = kNaN;  // d2y/dx2, 1/m
  std::size_t points = 0;  // points with positive weight
};

// Local quadratic fit at xe of the points (x, y); x must be sorted ascending (throws
// std::invalid_argument otherwise or on a size mismatch or h <= 0).
LocalFit local_quadratic(Values x_m, Values y_m, double xe_m, double half_width_m,
                         Weighting w = Weighting::Tricube);

// Smoothed value / slope of (x, y) evaluated at the sample positions xe (x sorted).
std::vector<double> smooth(Values x_m, Values y_m, Values xe_m, double half_width_m,
                           Weighting w = Weighting::Tricube);
std::vector<double> slope(Values x_m, Values y_m, Values xe_m, double half_width_m,
                          Weighting w = Weighting::Tricube);

// Signed curvature (1/m) and radius of curvature (m; +inf for a straight line) from y', y''.
double curvature_1_m(double slope, double second_1_m);
double radius_of_curvature_m(double slope, double second_1_m);

struct CurvatureProfile {
  std::vector<double> x_m;
  std::vector<double> y_m;           // smoothed
  std::vector<double> slope;         // y'
  std::vector<double> second_1_m;    // y''
  std::vector<double> curvature_1_m; // signed kappa (NaN where the fit failed)
  std::vector<double> radius_m;      // 1/|kappa|
};

// Curvature at every sample of the polyline (x sorted; NaN y are skipped and come out NaN).
CurvatureProfile curvature_profile(Values x_m, Values y_m, double half_width_m,
                                   Weighting w = Weighting::Tricube);
// Curvature of the points (x, y) (x sorted, repeats allowed: e.g. a layer's disks) evaluated
// at the positions xe (ascending), NaN where the fit fails.
CurvatureProfile curvature_profile_at(Values x_m, Values y_m, Values xe_m, double half_width_m,
                                      Weighting w = Weighting::Tricube);

struct Hinge {
  bool found = false;
  double x_m = kNaN, y_m = kNaN;  // position on the smoothed layer
  double curvature_1_m = kNaN;    // signed
  double radius_m = kNaN;         // minimum radius of curvature
  std::size_t index = 0;          // nearest sample
};

struct HingePair {
  Hinge hanging_wall;  // smaller x (left)
  Hinge footwall;      // larger x (right)
  bool found() const { return hanging_wall.found && footwall.found; }
};

struct HingeOptions {
  double half_width_m = 0.010;   // smoothing window half width (about 3 D50 at 2.98 mm)
  Weighting weighting = Weighting::Tricube;
  double x_min_m = -kInf;        // search only x_min <= x <= x_max
  double x_max_m = kInf;
  double max_radius_m = kInf;    // count an extremum only if its radius is below (<=0: any)
  double min_separation_m = 0.0; // the two hinges at least this far apart in x
  double min_relative_strength = 0.1;  // |kappa| >= this x max |kappa| in the window
  bool left_hinge_concave_down = true;  // reverse fault, hanging wall on x < 0
};

// The two hinges of a flexed layer (see the header comment).  If no ordered pair exists, the
// strongest candidate of each sense is still reported on its side (e.g. a layer with one
// hinge so far); if candidates of both senses exist but only in the wrong order, only the
// stronger one is reported.  found = false for a side without a hinge.
HingePair find_hinges(Values x_m, Values y_m, const HingeOptions& opt = {});
// Same, for scattered points (x sorted, repeats allowed) with the curvature evaluated on the
// grid xe (ascending; e.g. every 1-2 mm).
HingePair find_hinges(Values x_m, Values y_m, Values xe_m, const HingeOptions& opt);
// Same, on an already computed curvature profile (opt.half_width_m is used to keep candidates
// a full window away from the ends of the valid data).
HingePair find_hinges(const CurvatureProfile& c, const HingeOptions& opt = {});

}  // namespace scarp::analysis
