// The biaxial compression test of the bed's material (scarp biaxial, issue 11): what strength
// and dilatancy the study's disks have, measured the way a laboratory measures a sand's.
//
//   1. The specimen: a rectangle of the study's disk mix, biaxial.width_disks mean diameters
//      wide and aspect_ratio times as high, made by the generate stage itself in a box that
//      wide (the same layered pluviation, deposition friction and damping, settling and
//      trimming as the study's bed, so the same fabric and density), in biaxial/generate/.
//   2. For each confining stress sigma3 (biaxial/sigma3-<S>kPa/): no gravity; the box becomes
//      four rigid plates (bottom, top, left, right); every disk gets the Eq. 13 stiffness of a
//      disk at the depth where the 1 g overburden is sigma3 (kept through the test); the four
//      plates are servoed to sigma3 until the ratio is below specimen.settle_ratio and every
//      plate is within servo_tolerance (isotropic consolidation); then the top and bottom
//      plates close at a constant axial strain rate (I = 2 eps_dot d sqrt(rho / sigma3) =
//      max_inertial_number) while the side plates stay servoed at sigma3, to axial_strain_end.
//   3. Measured: the plates' stresses (force over the specimen's current side), the average
//      stress of the contacts inside the specimen (Love-Weber, analysis/stress.h) and their
//      difference; the strength measures of analysis/biaxial.h per test and the Mohr-Coulomb
//      envelope over the tests (peak and critical state).
//
// Each test is a sub-stage with its own checkpoint (progress record and World) and done-
// manifest; a killed run resumes in the test it was in and ends bit-identical.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "analysis/biaxial.h"
#include "config/experiment.h"
#include "experiment/stage.h"

namespace scarp {

// One point of a test's curve: plate and particle stresses, Pa; strains from the start of
// shearing (compression positive).
struct BiaxialSample {
  double axial_strain = 0, lateral_strain = 0;
  double sigma1_Pa = 0, sigma3_Pa = 0;                      // from the plates
  double sigma1_particles_Pa = 0, sigma3_particles_Pa = 0;  // from the contacts inside
  double time_s = 0;
  long step = 0;
};

struct BiaxialTestResult {
  double confining_Pa = 0;
  long disks = 0;
  double kn_N_m = 0;                    // every disk's normal stiffness in the test
  double solid_fraction_start = 0;      // after the isotropic consolidation
  double width_m = 0, height_m = 0;     // at the start of shearing
  double strain_rate_1_s = 0;
  long steps_consolidate = 0, steps_shear = 0;
  double seconds = 0;
  // analysis::biaxial_strength of the plate-stress curve
  double peak_friction_deg = 0, peak_axial_strain = 0, peak_sigma1_Pa = 0, peak_sigma3_Pa = 0;
  double critical_friction_deg = 0, critical_sigma1_Pa = 0, critical_sigma3_Pa = 0;
  double dilation_deg_at_peak = 0, dvol_daxial_at_peak = 0;
  double E50_Pa = 0, poisson = 0;
  double peak_friction_particles_deg = 0;  // the same from the particle stresses
  double max_stress_difference = 0;        // max |plate - particle| / sigma3 over the curve
  double max_confining_error = 0;          // max |side plates' sigma3 - target| / target
  std::vector<std::string> missing;        // "key: why"
  std::vector<BiaxialSample> curve;
};

struct BiaxialResult {
  std::string specimen_path;
  long disks = 0;
  double solid_fraction = 0;  // the generated specimen's
  std::vector<BiaxialTestResult> tests;
  analysis::MohrCoulomb peak_envelope, critical_envelope;
  double seconds = 0;
};

BiaxialResult run_biaxial(const ExperimentConfig& c, const StageContext& ctx);

// The experiment the specimen is generated from: the study's, in a box biaxial.width_disks
// mean diameters wide and aspect_ratio times as high (layers and disks per layer scaled).
ExperimentConfig biaxial_specimen_config(const ExperimentConfig& c);

// The strain rate that keeps the inertial number at max_inertial_number under sigma3.
double biaxial_strain_rate(const ExperimentConfig& c, double sigma3_Pa);

std::string biaxial_test_dir_name(double sigma3_Pa);  // "sigma3-25kPa"

}  // namespace scarp
