// End to end on a constructed faulted bed: disks on a jittered lattice, marker layers tagged
// as MODEL.md section 6 does, a kinematic reverse-fault displacement with a shear band of known
// width along the 60 degree dip; then layer shapes -> hinges -> distortion zone, and surface
// scan -> surface metrics.
#include <gtest/gtest.h>

#include <cstdint>

#include "analysis/distortion_zone.h"
#include "analysis/markers.h"
#include "analysis/surface.h"
#include "analysis/surface_metrics.h"

using namespace scarp::analysis;

namespace {

constexpr double kBeta = 60.0 * kPi / 180.0;
constexpr double kW = 0.040;    // band width (horizontal, reference configuration)
constexpr double kThrow = 0.010;

double band_centre(double y) { return y / std::tan(kBeta); }

// hanging wall (left of the band) moves by s (cos, sin); footwall fixed; linear across the band
void displace(double x, double y, double& ux, double& uy) {
  const double s = kThrow / std::sin(kBeta);
  const double t = std::clamp((x - (band_centre(y) - kW / 2)) / kW, 0.0, 1.0);  // 0 HW, 1 FW
  ux = (1.0 - t) * s * std::cos(kBeta);
  uy = (1.0 - t) * s * std::sin(kBeta);
}

struct Bed {
  std::vector<double> x, y, r, x1, y1;
  std::vector<int> tag;
};

Bed make_bed() {
  Bed b;
  std::uint64_t s = 2024;
  auto u = [&] {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(s >> 11) / static_cast<double>(1ull << 53) - 0.5;
  };
  const double dx = 0.003, dy = 0.0026;
  for (int j = 0; j * dy <= 0.2 - 0.0013; ++j)
    for (int i = 0; i * dx <= 0.55; ++i) {
      const double x = -0.15 + i * dx + (j % 2) * dx / 2 + 2e-4 * u();
      const double y = 0.0013 + j * dy + 2e-4 * u();
      b.x.push_back(x);
      b.y.push_back(y);
      b.r.push_back(0.0014);
      int t = 0;
      for (int k = 1; k <= 10; ++k)
        if (std::fabs(y - 0.02 * k) <= 0.002) t = k;
      b.tag.push_back(t);
      double ux, uy;
      displace(x, y, ux, uy);
      // plus +-0.25 mm of per-disk rearrangement noise
      b.x1.push_back(x + ux + 5e-4 * u());
      b.y1.push_back(y + uy + 5e-4 * u());
    }
  return b;
}

}  // namespace

TEST(Pipeline, FaultedBedGivesTheBandItWasBuiltWith) {
  const Bed b = make_bed();
  HingeOptions ho;
  ho.half_width_m = 0.010;
  const auto grid = uniform_samples(-0.15, 0.45, 0.001);
  const auto lh = layer_hinges_from_disks(b.x, b.y, b.x1, b.y1, b.tag, grid, ho);
  ASSERT_EQ(lh.size(), 10u);
  const DistortionZone z = distortion_zone(lh);
  ASSERT_GE(z.levels.size(), 9u);  // the 200 mm layer holds only part of the top row
  const double shift = kThrow / std::tan(kBeta);  // s cos(beta): horizontal move of the HW
  for (const ZoneLevel& v : z.levels) {
    const double xc = band_centre(v.elevation_m);
    EXPECT_NEAR(v.upper_x_m, xc - kW / 2 + shift, 0.003) << v.elevation_m;
    EXPECT_NEAR(v.lower_x_m, xc + kW / 2, 0.003) << v.elevation_m;
    EXPECT_NEAR(v.upper_y_m - v.lower_y_m, kThrow, 0.001) << v.elevation_m;
    EXPECT_NEAR(v.width_m, kW - shift, 0.004) << v.elevation_m;
  }
  EXPECT_NEAR(z.near_surface_dip_deg, 60.0, 2.0);
  // the whole set of centres follows the 60 degree band
  std::vector<double> cx, cy;
  for (const ZoneLevel& v : z.levels) {
    cx.push_back(v.centre_x_m);
    cy.push_back(v.centre_y_m);
  }
  EXPECT_NEAR(rising_angle_deg(fit_line_x_of_y(cx, cy).b), 60.0, 1.5);

  // the binned-median shapes carry the layers' +-2 mm roughness: with a wide window they
  // still find the hinges, less precisely (errors up to ~8 mm instead of ~2 mm)
  const auto shapes0 = layer_shapes(b.x, b.y, b.tag, -0.15, 0.45, 0.003);
  const auto shapes1 = layer_shapes(b.x1, b.y1, b.tag, -0.15, 0.45, 0.003);
  HingeOptions wide;
  wide.half_width_m = 0.02;
  const DistortionZone zb = distortion_zone(layer_hinges(shapes1, shapes0, wide));
  std::size_t good = 0;
  for (const ZoneLevel& v : zb.levels) {
    const double xc = band_centre(v.elevation_m);
    if (std::fabs(v.upper_x_m - (xc - kW / 2 + shift)) < 0.008 &&
        std::fabs(v.lower_x_m - (xc + kW / 2)) < 0.008)
      ++good;
  }
  EXPECT_GE(good, 8u);

  // surface: plateau = throw; the deformation begins where the band meets the surface
  const auto xs = uniform_samples(-0.15, 0.45, 0.002);
  const SurfaceScan s0 = scan_surface(b.x, b.y, b.r, xs);
  const SurfaceScan s1 = scan_surface(b.x1, b.y1, b.r, xs);
  auto dy = surface_change(s1, s0);
  fill_gaps(xs, dy, 0.01);
  SurfaceMetricsOptions mo;
  mo.far_field_x_min_m = 0.25;
  mo.far_field_x_max_m = 0.40;
  mo.edge_fraction = 0.1;  // grain-scale roughness of the scanned surface
  const SurfaceMetrics m = surface_metrics(xs, dy, mo);
  EXPECT_NEAR(m.plateau_uplift_m, kThrow, 0.001);
  const double top = 0.2;
  EXPECT_NEAR(m.zone_start_x_m, band_centre(top) - kW / 2 + shift, 0.008);
  EXPECT_NEAR(m.zone_end_x_m, band_centre(top) + kW / 2, 0.008);
  EXPECT_NEAR(m.angular_distortion, kThrow / (kW - shift), 0.05);
}
