// Bulk properties of the disk assembly: solid fraction, unit weight, coordination number and
// the inertial number.  2D disks are unit-thickness cylinders (MODEL.md section 2).
//
// Solid fraction of a region = (area of the disks inside the region) / (region area), with the
// disks clipped at the region boundary EXACTLY (closed-form disk-rectangle and disk-circle
// intersection areas).  The small contact overlaps between disks are counted twice (the
// overlap of a PFC contact is ~1e-4 of a diameter, negligible).
//
// Unit weight gamma = rho g solid_fraction (kN/m^3 with rho in kg/m^3, g in m/s^2); the paper's
// 15.35 kN/m^3 with rho = 1850 kg/m^3 at 1 g needs a solid fraction of 0.846.
//
// Coordination number Z = (2 N_ball-ball + N_ball-wall) / N_balls, touching contacts only (wall
// contacts count once, as Diagnostics::coordination).  The "mechanical" variant excludes
// rattlers (balls with fewer than 2 contacts) and their contacts, iteratively.
//
// Inertial number I = gamma_dot d sqrt(rho / p) (MODEL.md section 5), gamma_dot the shear rate
// (1/s), d the mean diameter (m), rho the disk density (kg/m^3), p the mean stress (Pa).
// Quasi-static: I well under 1e-3.
#pragma once

#include <cstddef>
#include <span>

#include "analysis/geometry.h"
#include "analysis/profile.h"
#include "engine/world.h"

namespace scarp::analysis {

// Area (m^2) of the intersection of the disk (xc, yc, r) with a rectangle / circle.
double disk_overlap_area_m2(double xc_m, double yc_m, double r_m, const Rect& region);
double disk_overlap_area_m2(double xc_m, double yc_m, double r_m, const Circle& region);

double solid_fraction(Values x_m, Values y_m, Values r_m, const Rect& region);
double solid_fraction(Values x_m, Values y_m, Values r_m, const Circle& region);

inline double porosity(double solid_fraction) { return 1.0 - solid_fraction; }
inline double void_ratio(double solid_fraction) {
  return (1.0 - solid_fraction) / solid_fraction;
}
inline double unit_weight_kN_m3(double rho_kg_m3, double solid_fraction,
                                double g_m_s2 = kStandardGravity) {
  return rho_kg_m3 * g_m_s2 * solid_fraction * 1e-3;
}
// The disk density that gives a target unit weight at a solid fraction (MODEL.md section 4).
inline double density_for_unit_weight_kg_m3(double gamma_kN_m3, double solid_fraction,
                                            double g_m_s2 = kStandardGravity) {
  return gamma_kN_m3 * 1e3 / (g_m_s2 * solid_fraction);
}

// Z over all n_balls balls.
double coordination_number(std::span<const ContactRecord> contacts, std::size_t n_balls);
// Z over the balls whose centre lies in the region (their contacts with any body count).
double coordination_number(std::span<const ContactRecord> contacts, Values x_m, Values y_m,
                           const Rect& region);
// Mechanical coordination number: rattlers (< 2 contacts) removed until none is left.
double mechanical_coordination_number(std::span<const ContactRecord> contacts,
                                      std::size_t n_balls);

inline double inertial_number(double shear_rate_1_s, double diameter_m, double rho_kg_m3,
                              double pressure_Pa) {
  return shear_rate_1_s * diameter_m * std::sqrt(rho_kg_m3 / pressure_Pa);
}
// The dimensionless contact stiffness kappa = Kn / (p t): Kn the contact's normal stiffness
// (N/m), p the mean stress (Pa), t the disks' thickness (1 m for scarp's unit disks).  The
// contact force is about p d t, so 1/kappa is the typical overlap over the diameter; a linear,
// cohesionless DEM at equal kappa (and inertial number, and initial state) is the same
// material whatever the g-level.
inline double dimensionless_stiffness(double kn_N_m, double pressure_Pa, double thickness_m = 1.0) {
  return kn_N_m / (pressure_Pa * thickness_m);
}
// The shear rate of a band of width w sheared at a relative speed v: v / w, 1/s.
inline double band_shear_rate_1_s(double speed_m_s, double band_width_m) {
  return speed_m_s / band_width_m;
}

}  // namespace scarp::analysis
