#include <gtest/gtest.h>

#include <algorithm>

#include "analysis/markers.h"

using namespace scarp::analysis;

namespace {
struct Bed {
  std::vector<double> x, y;
  std::vector<int> tag;
};
// layers 1 (y = 0.02) and 2 (y = 0.04) plus untagged disks; 3 disks per 6 mm bin, symmetric
Bed make_bed() {
  Bed b;
  for (int k = 0; k < 200; ++k) {
    const double x = -0.099 + 0.002 * k;
    b.x.push_back(x);
    b.y.push_back(0.02);
    b.tag.push_back(1);
    b.x.push_back(x);
    b.y.push_back(0.04);
    b.tag.push_back(2);
    b.x.push_back(x);
    b.y.push_back(0.03);
    b.tag.push_back(0);
  }
  return b;
}
}  // namespace

TEST(Markers, TagsAndFlatShapes) {
  const Bed b = make_bed();
  EXPECT_EQ(marker_tags(b.tag), (std::vector<int>{1, 2}));
  const LayerShape s = layer_shape(b.x, b.y, b.tag, 2, -0.1, 0.2, 0.006);
  ASSERT_EQ(s.x_m.size(), 50u);
  EXPECT_NEAR(s.x_m[0], -0.097, 1e-15);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_DOUBLE_EQ(s.y_m[k], 0.04);
    EXPECT_EQ(s.count[k], 3u);
  }
  EXPECT_NEAR(s.mean_y_m, 0.04, 1e-15);
  // bins past the data are gaps
  const LayerShape wide = layer_shape(b.x, b.y, b.tag, 1, -0.1, 0.4, 0.006);
  EXPECT_TRUE(std::isnan(wide.y_m.back()));
  EXPECT_EQ(wide.count.back(), 0u);
}

TEST(Markers, DeformedShapeAndDisplacements) {
  const Bed b0 = make_bed();
  Bed b1 = b0;
  // layer 2 tilted: y = 0.04 + 0.1 (x + 0.05); layer 1 shifted right by 1 mm and up 2 mm
  for (std::size_t i = 0; i < b1.x.size(); ++i) {
    if (b1.tag[i] == 2) b1.y[i] = 0.04 + 0.1 * (b1.x[i] + 0.05);
    if (b1.tag[i] == 1) {
      b1.x[i] += 0.001;
      b1.y[i] += 0.002;
    }
  }
  const auto shapes0 = layer_shapes(b0.x, b0.y, b0.tag, -0.1, 0.2, 0.006);
  const auto shapes1 = layer_shapes(b1.x, b1.y, b1.tag, -0.1, 0.2, 0.006);
  ASSERT_EQ(shapes1.size(), 2u);
  EXPECT_EQ(shapes1[1].tag, 2);
  for (std::size_t k = 0; k < shapes1[1].x_m.size(); ++k)  // median of 3 symmetric points
    EXPECT_NEAR(shapes1[1].y_m[k], 0.04 + 0.1 * (shapes1[1].x_m[k] + 0.05), 1e-15);
  const Profile d = layer_displacement(shapes1[1], shapes0[1]);
  EXPECT_NEAR(d.y_m[10], 0.1 * (d.x_m[10] + 0.05), 1e-15);
  // the same as layer_shape for a single layer
  const LayerShape one = layer_shape(b1.x, b1.y, b1.tag, 2, -0.1, 0.2, 0.006);
  EXPECT_EQ(one.y_m, shapes1[1].y_m);
  // Lagrangian displacement of layer 1
  const LayerDiskDisplacement u =
      layer_disk_displacement(b0.x, b0.y, b1.x, b1.y, b0.tag, 1, -0.1, 0.2, 0.006);
  for (std::size_t k = 0; k < u.x_m.size(); ++k) {
    EXPECT_NEAR(u.ux_m[k], 0.001, 1e-15);
    EXPECT_NEAR(u.uy_m[k], 0.002, 1e-15);
    EXPECT_EQ(u.count[k], 3u);
  }
  // mean vs median on a bin with an outlier
  Bed b2 = b0;
  b2.y[0] = 0.05;  // first disk (layer 1, bin 0) far above its layer
  const LayerShape med = layer_shape(b2.x, b2.y, b2.tag, 1, -0.1, 0.2, 0.006);
  const LayerShape avg = layer_shape(b2.x, b2.y, b2.tag, 1, -0.1, 0.2, 0.006, BinStatistic::Mean);
  EXPECT_DOUBLE_EQ(med.y_m[0], 0.02);
  EXPECT_NEAR(avg.y_m[0], (0.05 + 0.04) / 3.0, 1e-15);
}

TEST(Markers, BadArguments) {
  const Bed b = make_bed();
  EXPECT_THROW(layer_shape(b.x, b.y, b.tag, 1, 0, 1, 0), std::invalid_argument);
  EXPECT_THROW(layer_shape(b.x, b.y, b.tag, 1, 1, 0, 0.1), std::invalid_argument);
  std::vector<int> short_tag = {1};
  EXPECT_THROW(layer_shape(b.x, b.y, short_tag, 1, 0, 1, 0.1), std::invalid_argument);
  const LayerShape a = layer_shape(b.x, b.y, b.tag, 1, -0.1, 0.2, 0.006);
  const LayerShape c = layer_shape(b.x, b.y, b.tag, 1, -0.1, 0.2, 0.005);
  EXPECT_THROW(layer_displacement(a, c), std::invalid_argument);
}

TEST(Markers, LayerPointsRemoveTheInitialRoughness) {
  // a rough layer (y0 alternating +-1.5 mm) uplifted uniformly by 3 mm and moved right 1 mm
  std::vector<double> x0, y0, x1, y1;
  std::vector<int> tag;
  for (int k = 0; k < 40; ++k) {
    x0.push_back(0.1 - 0.0025 * k);  // descending: the output is sorted by x1
    y0.push_back(0.06 + (k % 2 ? 0.0015 : -0.0015));
    x1.push_back(x0.back() + 0.001);
    y1.push_back(y0.back() + 0.003);
    tag.push_back(k == 7 ? 0 : 3);  // one disk not in the layer
  }
  const LayerPoints p = layer_points(x0, y0, x1, y1, tag, 3);
  ASSERT_EQ(p.x_m.size(), 39u);
  EXPECT_EQ(p.tag, 3);
  EXPECT_TRUE(std::is_sorted(p.x_m.begin(), p.x_m.end()));
  for (double v : p.y_m) EXPECT_NEAR(v, p.mean_y0_m + 0.003, 1e-15);
  EXPECT_NEAR(p.x_m.front(), 0.1 - 0.0025 * 39 + 0.001, 1e-15);
  const LayerPoints raw = layer_points(x0, y0, x1, y1, tag, 3, false);
  EXPECT_NEAR(raw.y_m.front(), 0.06 + 0.0015 + 0.003, 1e-15);  // k = 39 is odd
  EXPECT_TRUE(layer_points(x0, y0, x1, y1, tag, 9).x_m.empty());
}

TEST(Markers, TopLayerMeanElevationInTheWindow) {
  const std::vector<double> x = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<double> y = {0.02, 0.04, 0.041, 0.043, 0.02, 0.05};
  const std::vector<int> tag = {1, 2, 2, 2, 1, 2};
  // layer 2 in [0.1, 0.3]: (0.04 + 0.041 + 0.043) / 3; the disk at x = 0.5 is outside
  EXPECT_NEAR(top_marker_mean_y(x, y, tag, 0.1, 0.3), (0.04 + 0.041 + 0.043) / 3.0, 1e-15);
  EXPECT_TRUE(std::isnan(top_marker_mean_y(x, y, std::vector<int>(6, 0), 0.0, 1.0)));  // no layers
  EXPECT_TRUE(std::isnan(top_marker_mean_y(x, y, tag, 0.6, 0.9)));  // none of the top layer there
}
