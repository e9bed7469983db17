// The band's thickness from the slip across it (analysis/band_slip.h) on constructed
// displacement fields: a Gaussian shear band of known sigma (10-90 % = 2.563 sigma, 25-75 % =
// 1.349 sigma) whatever the disks' spacing and a rigid motion added, found from a centreline off
// the band, a sharp step (thinner than the spacing), two strands, noise, and the cases it must
// decline; the isotonic fit by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <vector>

#include "analysis/band_slip.h"

using namespace scarp::analysis;

namespace {

constexpr double kTheta = 60.0 * kPi / 180.0;

struct Field {
  std::vector<double> x0, y0, x1, y1;
};

// Disks on a square grid of the given spacing over x in [-0.3, 0.4], y in [0, 0.2] (their
// current centres); each moved by slip(d) along the band's direction (d the signed distance
// perpendicular to the line through the origin rising at 60 deg toward +x; the hanging wall at
// d < 0) plus a rigid translation (tx, ty) and a small deterministic noise of amplitude noise_m.
Field field(const std::function<double(double)>& slip, double spacing, double tx = 0, double ty = 0,
            double noise_m = 0) {
  Field F;
  const double ux = std::cos(kTheta), uy = std::sin(kTheta);
  std::uint64_t state = 12345;
  auto uniform = [&] {  // in [-1, 1)
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 4503599627370496.0 - 1.0;
  };
  const long nx = std::lround(0.7 / spacing), ny = std::lround(0.2 / spacing);
  for (long j = 0; j <= ny; ++j)
    for (long i = 0; i <= nx; ++i) {
      const double x = -0.3 + static_cast<double>(i) * spacing, y = static_cast<double>(j) * spacing;
      const double d = (x - y / std::tan(kTheta)) * std::sin(kTheta);
      const double u = slip(d) + noise_m * uniform();
      F.x1.push_back(x);
      F.y1.push_back(y);
      F.x0.push_back(x - u * ux - tx);
      F.y0.push_back(y - u * uy - ty);
    }
  return F;
}

// The strain field's centreline, by hand: slabs 20 mm apart on a line offset_m to the right of
// the band's, dipping at dip_deg (the band's 60 by default).
BandFromStrain centreline(double offset_m = 0.0, double dip_deg = 60.0) {
  BandFromStrain c;
  for (int k = 0; k < 8; ++k) {
    BandSlice s;
    s.elevation_m = 0.03 + 0.02 * k;
    s.centre_x_m = s.elevation_m / std::tan(kTheta) + offset_m;
    s.dip_deg = dip_deg;
    s.thickness_m = 0.01;
    c.slices.push_back(s);
  }
  return c;
}

SlipZoneOptions options() {
  SlipZoneOptions o;
  o.half_window_m = 0.08;
  return o;
}

double gaussian_slip(double d, double D, double sigma) {  // D Phi(-d / sigma): D on the hanging wall
  return D * 0.5 * std::erfc(d / (sigma * std::sqrt(2.0)));
}

}  // namespace

TEST(IsotonicFit, PoolsAdjacentViolatorsByHand) {
  const std::vector<double> down = isotonic_fit(std::vector<double>{3, 1, 2, 0}, true);
  EXPECT_EQ(down, (std::vector<double>{3, 1.5, 1.5, 0}));
  const std::vector<double> up = isotonic_fit(std::vector<double>{1, 3, 2, 4, 0}, false);
  // 3, 2 pool to 2.5; then 4, 0 to 2, which violates 2.5: 3, 2, 4, 0 pool to 2.25
  EXPECT_EQ(up, (std::vector<double>{1, 2.25, 2.25, 2.25, 2.25}));
  EXPECT_TRUE(isotonic_fit(std::vector<double>{}, true).empty());
  const std::vector<double> s = {0, 1, 2, 3};
  EXPECT_DOUBLE_EQ(monotone_crossing(s, std::vector<double>{4, 3, 1, 0}, 2.0, true), 1.5);
  EXPECT_DOUBLE_EQ(monotone_crossing(s, std::vector<double>{0, 1, 3, 4}, 2.0, false), 1.5);
  EXPECT_TRUE(std::isnan(monotone_crossing(s, std::vector<double>{4, 3, 3, 3}, 2.0, true)));  // never
  EXPECT_TRUE(std::isnan(monotone_crossing(s, std::vector<double>{1, 1, 0, 0}, 2.0, true)));  // before it
}

TEST(BandFromSlip, AGaussianBandWhateverTheDisksSpacingAndARigidMotion) {
  const double D = 0.05, sigma = 0.005;
  for (const double spacing : {0.001, 0.002, 0.004}) {
    const Field F = field([&](double d) { return gaussian_slip(d, D, sigma); }, spacing, 0.013, -0.021);
    const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), options());
    ASSERT_EQ(b.slices.size(), 8u);
    for (const SlipZoneSlice& s : b.slices) {
      ASSERT_TRUE(s.not_measured.empty()) << spacing << " " << s.elevation_m << ": " << s.not_measured;
      EXPECT_NEAR(s.slip_m, D, 1e-9);  // the rigid motion is in both sides' levels, not in the slip
      EXPECT_NEAR(s.thickness_m, 2.5631 * sigma, 0.04 * 2.5631 * sigma) << spacing;
      EXPECT_NEAR(s.core_thickness_m, 1.3490 * sigma, 0.06 * 1.3490 * sigma) << spacing;
      EXPECT_NEAR(s.centre_x_m, s.elevation_m / std::tan(kTheta), 0.05 * sigma / std::sin(kTheta));
      EXPECT_DOUBLE_EQ(s.dip_deg, 60.0);
    }
    EXPECT_EQ(b.measured, 8u);
    EXPECT_NEAR(b.mean_thickness_m, 2.5631 * sigma, 0.03 * 2.5631 * sigma);
  }
}

// The centreline the strain field gives is a start, not the answer for the centre: 4 mm off the
// band, the zone's centre is where the slip says.  Its dip is taken as given: a horizontal slab
// samples the band's horizontal extent, and the distance across it is that times the sine of the
// centreline's dip, so 5 deg off (55 for 60) scales the thickness by sin 55 / sin 60 = 0.946.
TEST(BandFromSlip, ACentrelineOffTheBandStillFindsIt) {
  const double sigma = 0.005;
  const Field F = field([&](double d) { return gaussian_slip(d, 0.05, sigma); }, 0.001);
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(0.004, 55.0), options());
  ASSERT_EQ(b.measured, 8u);
  for (const SlipZoneSlice& s : b.slices) {
    EXPECT_NEAR(s.centre_x_m, s.elevation_m / std::tan(kTheta), 0.0005) << s.elevation_m;
    const double expect = 2.5631 * sigma * std::sin(55.0 * kPi / 180.0) / std::sin(kTheta);
    EXPECT_NEAR(s.thickness_m, expect, 0.03 * expect) << s.elevation_m;
    EXPECT_DOUBLE_EQ(s.dip_deg, 55.0);
  }
}

TEST(BandFromSlip, TheSignOfTheSlipDoesNotMatter) {
  const Field F = field([](double d) { return -gaussian_slip(d, 0.03, 0.004); }, 0.002);
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), options());
  ASSERT_EQ(b.measured, 8u);
  EXPECT_NEAR(b.slices[3].slip_m, -0.03, 1e-9);
  EXPECT_NEAR(b.mean_thickness_m, 2.5631 * 0.004, 0.04 * 2.5631 * 0.004);
}

TEST(BandFromSlip, ASharpStepIsThinnerThanTheDisksSpacing) {
  const Field F = field([](double d) { return d < 0 ? 0.05 : 0.0; }, 0.002);
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), options());
  ASSERT_EQ(b.measured, 8u);
  for (const SlipZoneSlice& s : b.slices) EXPECT_LT(s.thickness_m, 0.002);
}

// 80 % of the slip on a strand 30 mm into the hanging wall, 20 % on the centreline: the zone is
// the 30 mm between them, its core (25-75 %) the first strand alone.
TEST(BandFromSlip, TwoStrandsMakeAZoneAsWideAsTheirSpacing) {
  const Field F = field([](double d) { return (d < -0.03 ? 0.04 : 0.0) + (d < 0 ? 0.01 : 0.0); }, 0.001);
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), options());
  ASSERT_EQ(b.measured, 8u);
  for (const SlipZoneSlice& s : b.slices) {
    EXPECT_NEAR(s.thickness_m, 0.03, 0.001);
    EXPECT_LT(s.core_thickness_m, 0.001);
  }
}

TEST(BandFromSlip, NoiseIsPooledNotCounted) {
  const double sigma = 0.006;
  const Field F = field([&](double d) { return gaussian_slip(d, 0.05, sigma); }, 0.0015, 0, 0, 0.0015);
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), options());
  ASSERT_EQ(b.measured, 8u);
  EXPECT_NEAR(b.mean_thickness_m, 2.5631 * sigma, 0.06 * 2.5631 * sigma);
  EXPECT_NEAR(b.mean_core_thickness_m, 1.3490 * sigma, 0.08 * 1.3490 * sigma);
}

TEST(BandFromSlip, WhatItDeclines) {
  const Field F = field([](double d) { return gaussian_slip(d, 0.05, 0.005); }, 0.002);
  BandFromStrain c = centreline();
  c.slices[0].centre_x_m = kNaN;
  c.slices[0].not_measured = "no band";
  c.slices[1].dip_deg = kNaN;
  const BandFromSlip b = band_from_slip(F.x0, F.y0, F.x1, F.y1, c, options());
  EXPECT_NE(b.slices[0].not_measured.find("no centreline here from the strain field (no band)"), std::string::npos);
  EXPECT_NE(b.slices[1].not_measured.find("no centreline"), std::string::npos);
  EXPECT_EQ(b.measured, 6u);

  SlipZoneOptions o = options();  // the hanging-wall side cut off by the x range
  o.x_min_m = 0.1;
  const BandFromSlip cut = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), o);
  EXPECT_EQ(cut.measured, 0u);
  EXPECT_NE(cut.slices[4].not_measured.find("hanging-wall strip"), std::string::npos) << cut.slices[4].not_measured;
  EXPECT_TRUE(std::isnan(cut.mean_thickness_m));

  o = options();  // the footwall side cut off
  o.x_max_m = 0.05;
  const BandFromSlip cut_fw = band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), o);
  EXPECT_NE(cut_fw.slices[6].not_measured.find("footwall strip"), std::string::npos) << cut_fw.slices[6].not_measured;

  // a band as wide as the window: its strips lie in its own tail, so its levels are not plateaus
  const Field wide = field([](double d) { return gaussian_slip(d, 0.05, 0.06); }, 0.002);
  const BandFromSlip tail = band_from_slip(wide.x0, wide.y0, wide.x1, wide.y1, centreline(), options());
  EXPECT_EQ(tail.measured, 0u);
  EXPECT_NE(tail.slices[3].not_measured.find("outer strips"), std::string::npos) << tail.slices[3].not_measured;

  // a footwall whose disks alternate between 0 and half the slip (3 in 5 at 0: the strip's
  // median is 0), pooled by the monotone fit to about 0.2 of the slip: the 90 % level is not
  // reached, or only at the window's end (then across the strip): no plateau, not measured
  std::size_t count = 0;
  const Field odd = field([&](double d) { return d < 0 ? 0.05 : (count++ % 5 < 2 ? 0.025 : 0.0); }, 0.002);
  const BandFromSlip never = band_from_slip(odd.x0, odd.y0, odd.x1, odd.y1, centreline(), options());
  EXPECT_EQ(never.measured, 0u);
  for (const SlipZoneSlice& s : never.slices)
    EXPECT_TRUE(s.not_measured.find("does not reach") != std::string::npos ||
                s.not_measured.find("outer strips") != std::string::npos)
        << s.not_measured;

  BandFromStrain flat = centreline();  // a centreline dip outside (0, 90) is no centreline
  flat.slices[2].dip_deg = 0.0;
  flat.slices[3].dip_deg = 95.0;
  const BandFromSlip bad_dip = band_from_slip(F.x0, F.y0, F.x1, F.y1, flat, options());
  EXPECT_NE(bad_dip.slices[2].not_measured.find("no centreline"), std::string::npos);
  EXPECT_NE(bad_dip.slices[3].not_measured.find("no centreline"), std::string::npos);

  const Field rigid = field([](double) { return 0.0; }, 0.002, 0.01, 0.02, 1e-4);  // no band
  const BandFromSlip none = band_from_slip(rigid.x0, rigid.y0, rigid.x1, rigid.y1, centreline(), options());
  EXPECT_EQ(none.measured, 0u);
  EXPECT_NE(none.slices[2].not_measured.find("not larger than"), std::string::npos) << none.slices[2].not_measured;

  std::vector<double> short_x(3, 0.0);
  EXPECT_THROW(band_from_slip(short_x, F.y0, F.x1, F.y1, centreline(), options()), std::invalid_argument);
  o = options();
  o.end_fraction = 0.6;
  EXPECT_THROW(band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), o), std::invalid_argument);
  o = options();
  o.min_end_disks = 0;
  EXPECT_THROW(band_from_slip(F.x0, F.y0, F.x1, F.y1, centreline(), o), std::invalid_argument);
}
