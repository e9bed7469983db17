#include <gtest/gtest.h>

#include <cmath>

#include "analysis/calibration.h"

using namespace scarp::analysis;

TEST(Calibration, PaperValuesForPhi41) {
  const double K0 = k0_from_friction_angle(41.0);
  EXPECT_NEAR(K0, 0.294, 5e-4);  // Eq. 8
  const double nu = poisson_from_k0(K0);
  EXPECT_NEAR(nu, 0.227, 5e-4);  // Eq. 9-b
  const double k = stiffness_ratio_from_poisson(nu);
  // The paper prints 3.07; the exact value is 3.082 (3.079 from the rounded nu = 0.227).
  EXPECT_NEAR(k, 3.07, 0.015);
  EXPECT_NEAR(stiffness_ratio_from_poisson(0.227), 3.0788, 1e-4);
  EXPECT_NEAR(poisson_from_stiffness_ratio(k), nu, 1e-14);  // Eq. 7 inverted exactly
  EXPECT_NEAR(k0_from_poisson(nu), K0, 1e-14);             // Eq. 9-a
  EXPECT_NEAR(poisson_from_stiffness_ratio(3.0), 2.0 / 9.0, 1e-15);
  EXPECT_NEAR(poisson_from_stiffness_ratio(1.0), 0.0, 1e-15);
}

TEST(Calibration, ElasticRelations) {
  // Eq. 5 with Kn = Ks = k: E = (4 r^2 N / 9V) * 3 k, G = (4 r^2 N / 9V) * 1.5 k: E = 2 G (nu 0)
  const double E = yimsiri_soga_E_Pa(0.001, 4.0, 1e-4, 1e6, 1e6);
  const double G = yimsiri_soga_G_Pa(0.001, 4.0, 1e-4, 1e6, 1e6);
  EXPECT_NEAR(E, 4e-6 * 4.0 / 9e-4 * 3e6, 1e-6);
  EXPECT_NEAR(E, 2.0 * G, 1e-6);
  // E = 2 G (1 + nu) holds with nu from Eq. 7 for any ratio
  for (double k : {1.5, 3.0, 5.0}) {
    const double e = yimsiri_soga_E_Pa(0.001, 4.0, 1e-4, k * 1e6, 1e6);
    const double g = yimsiri_soga_G_Pa(0.001, 4.0, 1e-4, k * 1e6, 1e6);
    EXPECT_NEAR(e, 2.0 * g * (1.0 + poisson_from_stiffness_ratio(k)), 1e-6 * e);
  }
  EXPECT_NEAR(constrained_modulus_from_E(1.0, 0.25), 0.75 / (1.25 * 0.5), 1e-15);
  EXPECT_NEAR(paper_numerical_modulus(1.0, 0.5), 1.0 / 0.75, 1e-15);
  // Eq. 13: doubling the stress at m = 0.4
  EXPECT_NEAR(stress_dependent_kn_N_m(0.5e7, 2.0, 1.0, 0.4), 0.5e7 * std::pow(2.0, 0.4), 1e-6);
}
