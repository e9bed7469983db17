// Measurement regions shared by the stress and bulk-property analyses.
#pragma once

namespace scarp::analysis {

// A circle (the PFC "measurement circle").
struct Circle {
  double x_m = 0, y_m = 0, radius_m = 0;
  bool contains(double px, double py) const {
    const double dx = px - x_m, dy = py - y_m;
    return dx * dx + dy * dy <= radius_m * radius_m;
  }
  double area_m2() const { return 3.14159265358979323846 * radius_m * radius_m; }
};

// An axis-aligned rectangle [x_min, x_max] x [y_min, y_max].
struct Rect {
  double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0;
  bool contains(double px, double py) const {
    return px >= x_min_m && px <= x_max_m && py >= y_min_m && py <= y_max_m;
  }
  double area_m2() const { return (x_max_m - x_min_m) * (y_max_m - y_min_m); }
};

}  // namespace scarp::analysis
