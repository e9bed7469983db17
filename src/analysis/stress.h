// Average stress from contact forces (MODEL.md sections 4, 7; the PFC measurement circle).
//
// Sign convention: COMPRESSION POSITIVE (soil mechanics).  Stresses in Pa: forces are N per
// metre of thickness (unit-thickness disks), areas m^2 per metre.
//
// Contact forces (engine/world.h ContactRecord, checked against World::contacts() and the step
// loop in world.cpp): t = (-ny, nx) and the contact force vector is F = fn n + fs t, with
//   * ball-ball (j >= 0): n from centre i to centre j; F is the force ON BALL j (ball i gets
//     -F); the branch vector l = x_j - x_i;
//   * ball-wall (j < 0, wall -j-1): n from the wall's contact point to the ball centre; F is
//     the force ON THE BALL i (the wall gets -F); l = contact point - x_i.
// Love-Weber average over a region of area A (the contact-point form):
//     sigma_ab = (1/A) sum_c f_a l_b,
// with f the force on the body at the head of l: for ball-ball f = F (on j, l from i to j);
// for ball-wall f = -F (on the wall, l from the ball to the wall's contact point).  A
// compressive contact then adds f.l > 0: for a square packing of disks of diameter d carrying
// F per contact, sigma = F/d.  The index order is (force, branch): xy = sum f_x l_y / A; for an
// assembly in equilibrium the tensor is symmetric up to noise.
//
// contact_stress(): contacts whose CONTACT POINT lies in the region, divided by the region area
// [decision: the brief's documented equivalent of the PFC circle; branch vectors crossing the
// boundary bias it by about d / (region size)].
// pfc_circle_stress(): PFC2D's measurement circle: the balls whose CENTRE lies in the circle,
//     sigma_ab = (1 - n) / (sum_p A_p) * sum_p sum_{c of p} -f_a^(c on p) (x_c - x_p)_b,
// where A_p = pi r_p^2, f^(c on p) the force of contact c on ball p, x_c its contact point and
// 1 - n the solid fraction inside the circle (exact clipping, bulk.h).  For two balls sharing a
// contact the two terms add up to F_a l_b, as in the Love-Weber form.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "analysis/geometry.h"
#include "analysis/profile.h"
#include "engine/world.h"

namespace scarp::analysis {

struct StressTensor {
  double xx_Pa = 0, xy_Pa = 0, yx_Pa = 0, yy_Pa = 0;  // compression positive
  std::size_t contacts = 0;                           // contacts (or ball-contact ends) used

  double mean_Pa() const { return 0.5 * (xx_Pa + yy_Pa); }       // 2D mean stress p
  double shear_sym_Pa() const { return 0.5 * (xy_Pa + yx_Pa); }  // symmetric part's xy
  // Radius of Mohr's circle of the symmetric part (max shear stress), the 2D deviator q.
  double max_shear_Pa() const {
    const double d = 0.5 * (xx_Pa - yy_Pa), s = shear_sym_Pa();
    return std::sqrt(d * d + s * s);
  }
  double major_Pa() const { return mean_Pa() + max_shear_Pa(); }
  double minor_Pa() const { return mean_Pa() - max_shear_Pa(); }
  // Angle of the major principal direction from +x, degrees in (-90, 90].
  double major_angle_deg() const {
    return rad_to_deg(0.5 * std::atan2(2.0 * shear_sym_Pa(), xx_Pa - yy_Pa));
  }
};

// The contact force vector F = fn n + fs t (see above) and the branch-vector product terms.
inline void contact_force(const ContactRecord& c, double& fx, double& fy) {
  fx = c.fn * c.nx - c.fs * c.ny;
  fy = c.fn * c.ny + c.fs * c.nx;
}

StressTensor contact_stress(std::span<const ContactRecord> contacts, const Circle& region);
StressTensor contact_stress(std::span<const ContactRecord> contacts, const Rect& region);

// PFC measurement circle (balls by centre, porosity correction); x, y, r the ball arrays.
StressTensor pfc_circle_stress(std::span<const ContactRecord> contacts, Values x_m, Values y_m,
                               Values r_m, const Circle& region);

// Vertical stress profile from columns of measurement circles of radius radius_m centred at
// (column_x_m[c], y_k): at each y_k the stress tensors of the circles (one per column) are
// averaged; sigma_v = yy, sigma_h = xx, K0 = sigma_h / sigma_v of the mean tensor, compared
// with the geostatic gamma N D (D = surface_y_m - y_k; gamma the measured bulk unit weight at
// 1 g, kN/m^3).  `contacts` of a sample counts the contacts of all its circles.
enum class StressMethod { ContactPoint, PfcCircle };
struct StressSample {
  double y_m = kNaN, depth_m = kNaN;
  double sigma_v_kPa = kNaN, sigma_h_kPa = kNaN, tau_kPa = kNaN;
  double K0 = kNaN;
  double geostatic_kPa = kNaN;  // gamma N D
  std::size_t contacts = 0;
};
std::vector<StressSample> vertical_stress_profile(std::span<const ContactRecord> contacts,
                                                  Values x_m, Values y_m, Values r_m,
                                                  Values column_x_m, Values sample_y_m,
                                                  double radius_m, double surface_y_m,
                                                  double gamma_kN_m3, double g_level,
                                                  StressMethod method = StressMethod::PfcCircle);

// The circle centres of a vertical stress profile: `points` elevations from one circle radius
// below the surface down to one radius above the base, top first (ascending depth); one point
// is the middle of that range.
std::vector<double> profile_elevations(double surface_m, double radius_m, int points);

// A stress profile summed up below a depth (the consolidation's K0 and its match to the
// geostatic stress gamma N D): the mean K0 and the RMS of sigma_v / (gamma N D) - 1 and of
// sigma_v - gamma N D over the samples at least `min_depth_m` deep with a geostatic stress
// and a finite sigma_v and K0; NaN when there is none.
struct ProfileSummary {
  double K0 = kNaN;
  double error_rel = kNaN;  // RMS of the relative error
  double error_kPa = kNaN;  // RMS of the error
  std::size_t samples = 0;  // samples used
};
ProfileSummary summarize_profile(const std::vector<StressSample>& samples, double min_depth_m);

}  // namespace scarp::analysis
