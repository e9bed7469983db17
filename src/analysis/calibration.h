// Micromechanical calibration formulas of the paper (Eqs. 1, 5-10, 13; MODEL.md section 7).
//
//   Eq. 8   K0 = 0.95 - sin(phi')           (the paper's form; Jaky's classical one is 1 - sin)
//   Eq. 9   K0 = nu / (1 - nu),  nu = K0 / (1 + K0)
//   Eq. 7   nu = (Kn/Ks - 1) / (2 Kn/Ks + 3)   <=>   Kn/Ks = (1 + 3 nu) / (1 - 2 nu)
//   Eq. 5   E = (4 r^2 N / 9 V) * 15 Kn Ks / (2 Kn + 3 Ks)       (Yimsiri & Soga)
//   Eq. 6   G = (4 r^2 N / 9 V) * 15 Kn Ks / (6 Kn + 4 Ks)
//   Eq. 1   M = (1 - nu) E / ((1 + nu)(1 - 2 nu))   (constrained modulus, elastic)
//   Eq. 10  M_numerical = E / (1 - nu^2)            (as the paper writes it for the disks)
//   Eq. 13  kn = Kn0 (sigma_v' / sigma_v0')^m
// For phi' = 41 deg: K0 = 0.2939 (paper 0.294), nu = 0.2272 (0.227), Kn/Ks = 3.082 (the paper
// prints 3.07; from its rounded nu = 0.227 the formula gives 3.079) -> 3 used.
#pragma once

namespace scarp::analysis {

double k0_from_friction_angle(double phi_deg);     // Eq. 8
double poisson_from_k0(double K0);                 // Eq. 9-b
double k0_from_poisson(double nu);                 // Eq. 9-a
double poisson_from_stiffness_ratio(double kn_over_ks);  // Eq. 7
double stiffness_ratio_from_poisson(double nu);          // Eq. 7 inverted

// Eqs. 5, 6: r particle radius (m), N coordination number, V assembly volume (m^3; area x 1 m
// in 2D), Kn, Ks contact stiffness (N/m).  Result in Pa.
double yimsiri_soga_E_Pa(double r_m, double coordination, double V_m3, double Kn_N_m,
                         double Ks_N_m);
double yimsiri_soga_G_Pa(double r_m, double coordination, double V_m3, double Kn_N_m,
                         double Ks_N_m);
double constrained_modulus_from_E(double E, double nu);    // Eq. 1 (same unit as E)
double paper_numerical_modulus(double E, double nu);       // Eq. 10 (same unit as E)
// Eq. 13
double stress_dependent_kn_N_m(double kn0_N_m, double sigma_v_kPa, double sigma_v0_kPa,
                               double m);

}  // namespace scarp::analysis
