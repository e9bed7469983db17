// The band's thickness from the strain field (analysis/band.h) on constructed fields: a
// Gaussian band of known perpendicular width, a flat band whose horizontal width is its
// thickness over sin(dip), a field with no band, a second weaker strand, a sparse slab.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "analysis/band.h"

using namespace scarp::analysis;

namespace {

constexpr double kPiTest = 3.14159265358979323846;

struct Field {
  std::vector<double> x, y, s;
};

// Disks on a 1 mm grid over x in [-0.2, 0.4], y in [0, 0.2], strain f(x, y).
Field field(const std::function<double(double, double)>& f, double spacing = 0.001) {
  Field F;
  for (double y = 0.0; y <= 0.2 + 1e-12; y += spacing)
    for (double x = -0.2; x <= 0.4 + 1e-12; x += spacing) {
      F.x.push_back(x);
      F.y.push_back(y);
      F.s.push_back(f(x, y));
    }
  return F;
}

// distance from the line through the origin rising at theta toward +x, perpendicular
double perpendicular(double x, double y, double theta) {
  return (x - y / std::tan(theta)) * std::sin(theta);
}

BandOptions options() {
  BandOptions o;
  for (int k = 0; k < 8; ++k) o.elevations_m.push_back(0.03 + 0.02 * k);
  return o;
}

}  // namespace

TEST(BandFromStrain, GaussianBandOfKnownThicknessAndDip) {
  const double theta = 60.0 * kPiTest / 180.0, sigma = 0.005;
  const Field F = field([&](double x, double y) {
    const double d = perpendicular(x, y, theta);
    return 0.01 + 0.5 * std::exp(-d * d / (2 * sigma * sigma));
  });
  const BandFromStrain b = band_from_strain(F.x, F.y, F.s, options());
  ASSERT_EQ(b.slices.size(), 8u);
  const double fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * sigma;  // 11.77 mm
  for (const BandSlice& s : b.slices) {
    EXPECT_TRUE(s.not_measured.empty()) << s.elevation_m << ": " << s.not_measured;
    EXPECT_NEAR(s.centre_x_m, s.elevation_m / std::tan(theta), 0.0015);
    EXPECT_NEAR(s.dip_deg, 60.0, 1.0);
    EXPECT_NEAR(s.thickness_m, fwhm, 0.08 * fwhm);
    EXPECT_NEAR(s.width_m, fwhm / std::sin(theta), 0.08 * fwhm / std::sin(theta));
  }
  EXPECT_EQ(b.measured, 8u);
  EXPECT_NEAR(b.mean_thickness_m, fwhm, 0.08 * fwhm);
}

// The example: a 40 mm band at 25 degrees is 95 mm wide horizontally.
TEST(BandFromStrain, AFlatBandIsWideHorizontallyButNotThick) {
  const double theta = 25.0 * kPiTest / 180.0, T = 0.040;
  const Field F = field([&](double x, double y) {
    return std::fabs(perpendicular(x + 0.15, y, theta)) < 0.5 * T ? 1.0 : 0.02;
  });
  BandOptions o = options();
  o.elevations_m = {0.05, 0.07, 0.09, 0.11};
  const BandFromStrain b = band_from_strain(F.x, F.y, F.s, o);
  for (const BandSlice& s : b.slices) {
    EXPECT_TRUE(s.not_measured.empty()) << s.not_measured;
    EXPECT_NEAR(s.dip_deg, 25.0, 1.0);
    EXPECT_NEAR(s.width_m, T / std::sin(theta), 0.005);  // 94.6 mm
    EXPECT_NEAR(s.thickness_m, T, 0.003);
  }
}

TEST(BandFromStrain, NoBandIsNotMeasured) {
  const Field F = field([](double, double) { return 0.05; });
  const BandFromStrain b = band_from_strain(F.x, F.y, F.s, options());
  EXPECT_EQ(b.measured, 0u);
  EXPECT_TRUE(std::isnan(b.mean_thickness_m));
  for (const BandSlice& s : b.slices) {
    EXPECT_TRUE(std::isnan(s.width_m));
    EXPECT_NE(s.not_measured.find("no band"), std::string::npos) << s.not_measured;
  }
}

// A secondary strand 60 mm toward the hanging wall, weaker and separated by a gap below half
// height: the width is the main strand's.
TEST(BandFromStrain, ASecondStrandIsNotPartOfTheBand) {
  const double theta = 60.0 * kPiTest / 180.0, sigma = 0.005;
  const Field F = field([&](double x, double y) {
    const double d = perpendicular(x, y, theta), d2 = perpendicular(x + 0.06, y, theta);
    return 0.01 + 0.5 * std::exp(-d * d / (2 * sigma * sigma)) +
           0.3 * std::exp(-d2 * d2 / (2 * sigma * sigma));
  });
  const BandFromStrain b = band_from_strain(F.x, F.y, F.s, options());
  const double fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * sigma;
  for (const BandSlice& s : b.slices) EXPECT_NEAR(s.thickness_m, fwhm, 0.1 * fwhm);
}

TEST(BandFromStrain, SparseSlabsAndBadInput) {
  const Field F = field([](double x, double) { return std::fabs(x) < 0.01 ? 1.0 : 0.01; }, 0.02);
  BandOptions o = options();
  o.min_disks = 100;  // a 20 mm grid puts ~30 disks in a slab
  const BandFromStrain b = band_from_strain(F.x, F.y, F.s, o);
  for (const BandSlice& s : b.slices)
    EXPECT_NE(s.not_measured.find("fewer than"), std::string::npos) << s.not_measured;
  EXPECT_THROW(band_from_strain(F.x, F.y, std::vector<double>{1.0}, o), std::invalid_argument);
  o.slab_m = 0;
  EXPECT_THROW(band_from_strain(F.x, F.y, F.s, o), std::invalid_argument);
}
