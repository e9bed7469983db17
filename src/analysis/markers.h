// Marker layers: the shape of each tagged layer of disks as a polyline y(x), and its
// displacement.  Tag k > 0 = marker layer k (MODEL.md section 6: layers near 20, 40, ...,
// 200 mm), tag 0 = no layer.
//
// Shape [decision]: the layer's disks are binned by their centre x into bins of width bin_m
// k = 0..n-1, n = ceil((x_max - x_min)/bin) (bin k = [x_min + k bin, x_min + (k+1) bin),
// reported at its centre; the last bin may reach past x_max);
// the layer's y in a bin is the median (default; robust to a stray disk or a fold) or the mean
// of the centre y of its disks; an empty bin is a gap (NaN).  A bin of 1-2 disk diameters
// (3-6 mm) follows the 4 mm thick layer of MODEL.md.  Centre elevations are used (not tops), so
// the shape of a flat layer is its mean centre elevation.
//
// Points (layer_points) [decision, recommended for hinges]: every disk of the layer as a point
// (x1, y0_mean + (y1 - y0)): its current x and the layer's initial mean elevation plus its own
// vertical displacement.  This is the deformed shape with the initial roughness of the layer
// removed (a 4 mm band of 3 mm disks is +-2 mm rough, as much curvature "noise" as a real
// hinge); sorted by x1, for the local fits of curvature.h, which accept scattered points.
// With detrend = false the points are the raw (x1, y1).
//
// Displacement: Eulerian (layer_displacement): the change of the layer's y at the same x bins,
// dy(x) = y_now(x) - y_initial(x) (what a photograph of the marker layer shows).  Lagrangian
// (layer_disk_displacement): the mean (or median) displacement (ux, uy) of the layer's disks
// binned by their initial x (needs the same disks in both states, in the same order).
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "analysis/profile.h"

namespace scarp::analysis {

enum class BinStatistic { Median, Mean };

struct LayerShape {
  int tag = 0;
  std::vector<double> x_m;          // bin centres
  std::vector<double> y_m;          // layer elevation in the bin (NaN = empty)
  std::vector<std::size_t> count;   // disks in the bin
  double mean_y_m = kNaN;           // mean centre elevation of all the layer's disks
};

// Distinct tags > 0 present, ascending.
std::vector<int> marker_tags(std::span<const int> tag);

// One layer's shape.  Throws std::invalid_argument on size mismatch, bin_m <= 0 or
// x_max <= x_min.
LayerShape layer_shape(Values x_m, Values y_m, std::span<const int> tag, int layer,
                       double x_min_m, double x_max_m, double bin_m,
                       BinStatistic stat = BinStatistic::Median);

// Every layer's shape (ascending tag), in one pass over the disks.
std::vector<LayerShape> layer_shapes(Values x_m, Values y_m, std::span<const int> tag,
                                     double x_min_m, double x_max_m, double bin_m,
                                     BinStatistic stat = BinStatistic::Median);

// Eulerian displacement of a layer: now.y - initial.y at the same bins (throws if the bins
// differ).
Profile layer_displacement(const LayerShape& now, const LayerShape& initial);

struct LayerPoints {
  int tag = 0;
  double mean_y0_m = kNaN;  // the layer's initial mean centre elevation
  std::vector<double> x_m;  // sorted ascending (repeats allowed)
  std::vector<double> y_m;
};
LayerPoints layer_points(Values x0_m, Values y0_m, Values x1_m, Values y1_m,
                         std::span<const int> tag, int layer, bool detrend = true);

struct LayerDiskDisplacement {
  int tag = 0;
  std::vector<double> x_m;   // bin centres (initial x)
  std::vector<double> ux_m;  // NaN = empty bin
  std::vector<double> uy_m;
  std::vector<std::size_t> count;
};

// Lagrangian displacement of a layer's disks binned by initial x.  tag is read from the
// initial state.
LayerDiskDisplacement layer_disk_displacement(Values x0_m, Values y0_m, Values x1_m,
                                              Values y1_m, std::span<const int> tag,
                                              int layer, double x_min_m, double x_max_m,
                                              double bin_m,
                                              BinStatistic stat = BinStatistic::Median);

// Mean centre elevation of the disks of the highest marker layer (the largest tag > 0) whose
// centre x lies in [x_min_m, x_max_m]; NaN when no disk is tagged or none of that layer is there.
double top_marker_mean_y(Values x_m, Values y_m, std::span<const int> tag, double x_min_m,
                         double x_max_m);

}  // namespace scarp::analysis
