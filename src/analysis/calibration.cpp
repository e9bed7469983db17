#include "analysis/calibration.h"

#include <cmath>

#include "analysis/profile.h"

namespace scarp::analysis {

double k0_from_friction_angle(double phi_deg) { return 0.95 - std::sin(deg_to_rad(phi_deg)); }
double poisson_from_k0(double K0) { return K0 / (1.0 + K0); }
double k0_from_poisson(double nu) { return nu / (1.0 - nu); }
double poisson_from_stiffness_ratio(double k) { return (k - 1.0) / (2.0 * k + 3.0); }
double stiffness_ratio_from_poisson(double nu) { return (1.0 + 3.0 * nu) / (1.0 - 2.0 * nu); }

double yimsiri_soga_E_Pa(double r_m, double coordination, double V_m3, double Kn_N_m,
                         double Ks_N_m) {
  return 4.0 * r_m * r_m * coordination / (9.0 * V_m3) * 15.0 * Kn_N_m * Ks_N_m /
         (2.0 * Kn_N_m + 3.0 * Ks_N_m);
}
double yimsiri_soga_G_Pa(double r_m, double coordination, double V_m3, double Kn_N_m,
                         double Ks_N_m) {
  return 4.0 * r_m * r_m * coordination / (9.0 * V_m3) * 15.0 * Kn_N_m * Ks_N_m /
         (6.0 * Kn_N_m + 4.0 * Ks_N_m);
}
double constrained_modulus_from_E(double E, double nu) {
  return (1.0 - nu) * E / ((1.0 + nu) * (1.0 - 2.0 * nu));
}
double paper_numerical_modulus(double E, double nu) { return E / (1.0 - nu * nu); }
double stress_dependent_kn_N_m(double kn0_N_m, double sigma_v_kPa, double sigma_v0_kPa,
                               double m) {
  return kn0_N_m * std::pow(sigma_v_kPa / sigma_v0_kPa, m);
}

}  // namespace scarp::analysis
