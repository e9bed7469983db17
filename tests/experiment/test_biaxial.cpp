// The biaxial stage on small specimens (12 disks wide, ~300 disks): the servo holds sigma3,
// the axial strain is applied as configured, plate and particle stresses agree, frictionless
// disks are weak, rolling resistance makes the material stronger (an ordering, not a number),
// and a killed test resumes to the same curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "experiment/biaxial.h"
#include "support/test_files.h"

using namespace scarp;
using test::TempDir;

namespace {

struct Killed {};

ExperimentConfig small(const std::string& out) {
  ExperimentConfig c;
  c.name = "biaxial small";
  c.threads = 1;
  c.specimen.deposition_damping = 0.1;
  c.biaxial.width_disks = 12;
  c.biaxial.confining_kPa = {50};
  c.biaxial.axial_strain_end = 0.06;
  c.biaxial.record_every = 0.002;
  c.biaxial.max_inertial_number = 2e-4;  // 4x the default's rate: these test mechanics, not
                                         // the converged strength (docs/biaxial.md)
  c.output.dir = out;
  c.output.vtk = false;
  c.output.figures = false;
  return c;
}

StageContext context(const std::string& dir, double every_s = 1e9) {
  StageContext ctx;
  ctx.dir = dir;
  ctx.checkpoint_every_s = every_s;
  return ctx;
}

}  // namespace

TEST(Biaxial, ServoHoldsSigma3AndTheStrainIsApplied) {
  TempDir t("biaxial_servo");
  ExperimentConfig c = small(t.str());
  c.output.figures = true;  // part of the stage's contract
  c.output.vtk = true;
  const BiaxialResult r = run_biaxial(c, context(t.str() + "/biaxial"));
  ASSERT_EQ(r.tests.size(), 1u);
  const BiaxialTestResult& b = r.tests[0];
  std::printf("  %ld disks, phi_peak %.1f deg at %.1f %%, phi_cs %.1f, psi %.1f, E50 %.3g kPa, "
              "nu %.2f; servo error max %.2f %%, plates - particles max %.2f %% of sigma3\n",
              b.disks, b.peak_friction_deg, 100 * b.peak_axial_strain, b.critical_friction_deg,
              b.dilation_deg_at_peak, b.E50_Pa * 1e-3, b.poisson, 100 * b.max_confining_error,
              100 * b.max_stress_difference);
  EXPECT_GT(b.disks, 150);
  // the side plates hold sigma3 within 5 % at every curve point (the stated tolerance of the
  // servo at the default inertial number, docs/biaxial.md)
  EXPECT_LT(b.max_confining_error, 0.05);
  // the axial strain goes to the configured end, in points record_every apart
  ASSERT_GT(b.curve.size(), 20u);
  EXPECT_EQ(b.curve.front().axial_strain, 0.0);
  EXPECT_GE(b.curve.back().axial_strain, 0.06);
  EXPECT_LT(b.curve.back().axial_strain, 0.0605);
  for (std::size_t k = 1; k + 1 < b.curve.size(); ++k)
    EXPECT_NEAR(b.curve[k].axial_strain - b.curve[k - 1].axial_strain, 0.002, 0.0005) << k;
  // the plates' stress and the contacts' average agree at the isotropic start
  EXPECT_NEAR(b.curve.front().sigma3_particles_Pa, b.curve.front().sigma3_Pa, 0.02 * 50e3);
  EXPECT_NEAR(b.curve.front().sigma1_particles_Pa, b.curve.front().sigma1_Pa, 0.02 * 50e3);
  // a frictional disk assembly: some strength, and no more than the disks' own friction gives
  EXPECT_GT(b.peak_friction_deg, 15.0);
  EXPECT_LT(b.peak_friction_deg, 40.0);
  EXPECT_TRUE(std::isfinite(b.E50_Pa));
  for (const char* f : {"summary.json", "mohr.png", "stress_strain.svg"})
    EXPECT_TRUE(std::filesystem::exists(t.str() + "/biaxial/" + f)) << f;
  for (const char* f : {"curve.csv", "summary.json", "stage.done", "particles_peak.vtp",
                        "particles_end.vtp", "specimen_end.png"})
    EXPECT_TRUE(std::filesystem::exists(t.str() + "/biaxial/sigma3-50kPa/" + f)) << f;
  // a second run reuses the specimen and the finished test
  const BiaxialResult again = run_biaxial(c, context(t.str() + "/biaxial"));
  EXPECT_EQ(again.tests[0].peak_friction_deg, b.peak_friction_deg);
}

TEST(Biaxial, FrictionlessDisksAreWeakAndRollingResistanceIsStronger) {
  auto peak = [](double mu, double mu_r, const char* name) {
    TempDir t(name);
    ExperimentConfig c = small(t.str());
    c.contact.friction = mu;
    c.contact.rolling_friction = mu_r;
    const BiaxialResult r = run_biaxial(c, context(t.str() + "/biaxial"));
    std::printf("  mu %.2f, mu_r %.2f: peak %.1f deg, dilation %.1f deg\n", mu, mu_r,
                r.tests[0].peak_friction_deg, r.tests[0].dilation_deg_at_peak);
    return r.tests[0].peak_friction_deg;
  };
  const double none = peak(0.0, 0.0, "biaxial_mu0");
  const double plain = peak(0.5, 0.0, "biaxial_mu05");
  const double rolling = peak(0.5, 0.3, "biaxial_mu05_mur03");
  EXPECT_LT(none, 12.0);  // frictionless disks: geometric interlocking only
  EXPECT_LT(none, plain);
  EXPECT_GT(rolling, plain);
}

TEST(Biaxial, KilledTestResumesToTheSameCurve) {
  TempDir t("biaxial_resume");
  const ExperimentConfig c = small(t.str());
  const BiaxialResult a = run_biaxial(c, context(t.str() + "/a"));
  // b: killed at its fifth checkpoint of the test (during the isotropic consolidation or the
  // shearing), then rerun from the checkpoint; the specimen is a's
  std::filesystem::create_directories(t.str() + "/b");
  std::filesystem::copy(t.str() + "/a/generate", t.str() + "/b/generate",
                        std::filesystem::copy_options::recursive);
  StageContext ctx = context(t.str() + "/b", 0.0);
  int n = 0;
  ctx.after_checkpoint = [&](long) {
    if (++n == 5) throw Killed{};
  };
  EXPECT_THROW(run_biaxial(c, ctx), Killed);
  ASSERT_TRUE(std::filesystem::exists(t.str() + "/b/sigma3-50kPa/biaxial.ckpt"));
  const BiaxialResult b = run_biaxial(c, context(t.str() + "/b", 0.0));
  const auto &ca = a.tests[0].curve, &cb = b.tests[0].curve;
  ASSERT_EQ(ca.size(), cb.size());
  for (std::size_t k = 0; k < ca.size(); ++k) {
    EXPECT_EQ(ca[k].step, cb[k].step) << k;
    EXPECT_EQ(ca[k].sigma1_Pa, cb[k].sigma1_Pa) << k;
    EXPECT_EQ(ca[k].lateral_strain, cb[k].lateral_strain) << k;
  }
  EXPECT_EQ(a.tests[0].peak_friction_deg, b.tests[0].peak_friction_deg);
}

TEST(Biaxial, BadKeysAreRefusedByName) {
  try {
    parse_experiment("[biaxial]\nconfining_kPa = [50, 25]\n", "exp.toml");
    FAIL() << "a decreasing list was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("biaxial.confining_kPa"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_experiment("[biaxial]\nwidth_disks = 2\n", "exp.toml"), InputError);
  EXPECT_THROW(parse_experiment("[biaxial]\nwidht_disks = 20\n", "exp.toml"), InputError);
  // the study's fingerprint does not depend on the biaxial table
  ExperimentConfig a, b;
  b.biaxial.width_disks = 30;
  EXPECT_EQ(fingerprint(a), fingerprint(b));
  EXPECT_NE(stage_fingerprint(a, Stage::Biaxial), stage_fingerprint(b, Stage::Biaxial));
}
