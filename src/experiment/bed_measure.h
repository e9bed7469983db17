// Headline measurements of a sand bed, shared by the stages: surface elevation over the
// central part of the bed (away from the end walls), solid fraction, unit weight.
#pragma once

#include <vector>

namespace scarp {

class World;

struct BedWindow {
  double x_min_m = 0, x_max_m = 0;  // the central part of the bed
};

// The central fraction f of the box width [left, right].
BedWindow central_window(double left_m, double right_m, double fraction);

struct BedMeasure {
  double surface_m = 0;        // mean surface elevation in the window, m
  double solid_fraction = 0;   // in the window, from the base to 2 diameters below the surface
  double unit_weight_kN_m3 = 0;  // at 1 g: rho g solid fraction
  double coordination = 0;
  long disks = 0;
};

// Mean elevation of the scanned surface in the window (samples every `spacing_m`).
double mean_surface_m(const World& w, const BedWindow& win, double spacing_m = 1e-3);
BedMeasure measure_bed(const World& w, const BedWindow& win);

}  // namespace scarp
