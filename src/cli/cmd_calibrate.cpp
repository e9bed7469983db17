#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/session.h"
#include "experiment/calibrate.h"

namespace scarp::cli {

namespace {

void print_stiffness(const CalibrateResult& r) {
  for (const std::string& l : r.analytic.lines) std::printf("%s\n", l.c_str());
  std::printf("Measured settlements: %s", r.measured_source == "eq2"
                                               ? "Eq. 2 (calibration.B_kPa, calibration.m)"
                                               : r.measured_source.c_str());
  if (r.fit.ok)
    std::printf("; Eq. 2 fitted to them: B %.0f kPa, m %.3f (RMS %.4f mm)", r.fit.B_kPa,
                r.fit.m, r.fit.rms_m * 1e3);
  std::printf("\n");
  if (r.column_width_m > 0)
    std::printf("Calibrated on a column %.1f mm wide cut from the middle of the bed\n",
                r.column_width_m * 1e3);
  std::printf("%12s %6s %8s %14s %10s %12s %10s %8s\n", "Kn0_N_m", "m", "sweeps",
              "rms_error_mm", "relative", "marker_rms_mm", "steps", "s");
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    const CalibrationPair& p = r.pairs[k];
    std::printf("%12.4g %6g %8s %14.4f %10.3f %12.4f %10ld %8.1f%s%s\n", p.kn0_N_m, p.m,
                p.kn0_sweep && p.m_sweep ? "Kn0,m" : (p.kn0_sweep ? "Kn0" : "m"),
                p.error.rms_mm, p.error.relative, p.marker_error.rms_mm, p.steps, p.seconds,
                p.reused ? " (earlier run)" : "", k == r.best ? "  <- best" : "");
  }
  const CalibrationPair& b = r.pairs[r.best];
  std::printf("best: Kn0 %.4g N/m, m %g (RMS %.4f mm); the paper's: Kn0 0.5e7 N/m, m 0.4\n",
              b.kn0_N_m, b.m, b.error.rms_mm);
  const CalibrationPair& bm = r.pairs[r.best_by_marker];
  if (bm.marker_error.points > 0)
    std::printf("by the top marker layer's settlements: Kn0 %.4g N/m, m %g (RMS %.4f mm)\n",
                bm.kn0_N_m, bm.m, bm.marker_error.rms_mm);
}

void print_strength(const StrengthCalibration& s) {
  std::printf("Strength: biaxial tests at sigma3 =");
  for (double v : s.confining_kPa) std::printf(" %g", v);
  std::printf(" kPa; target phi' %g deg (+- %g), psi %g deg\n", s.target_peak_deg,
              s.tolerance_deg, s.target_dilation_deg);
  std::printf("%9s %9s %12s %12s %10s %14s %8s\n", "friction", "mu_r", "phi_peak_deg",
              "phi_cs_deg", "psi_deg", "envelope_deg", "s");
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const StrengthPointResult& p = s.points[k];
    std::printf("%9g %9g %12.2f %12.2f %10.2f %14.2f %8.1f%s%s\n", p.friction,
                p.rolling_friction, p.mean_peak_friction_deg, p.mean_critical_friction_deg,
                p.mean_dilation_deg, p.envelope_friction_deg, p.seconds,
                p.reused ? " (earlier run)" : "", s.found && k == s.best ? "  <- picked" : "");
  }
  std::printf("%s%s\n", s.found ? "picked: " : "none picked: ", s.why.c_str());
  for (std::size_t k = 0; k < s.interpolated_friction.size(); ++k) {
    if (s.interpolated_missing[k].empty())
      std::printf("phi_peak = %g deg at friction %g: rolling friction %.3f (interpolated)\n",
                  s.target_peak_deg, s.interpolated_friction[k],
                  s.interpolated_rolling_friction[k]);
    else
      std::printf("phi_peak = %g deg at friction %g: %s\n", s.target_peak_deg,
                  s.interpolated_friction[k], s.interpolated_missing[k].c_str());
  }
}

}  // namespace

void register_calibrate(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto specimen = std::make_shared<std::string>();
  auto part = std::make_shared<std::string>("both");
  auto* c = app.add_subcommand(
      "calibrate",
      "Calibrate the contact stiffness (Eqs. 5-9, then consolidation sweeps of Kn0 and m "
      "against the measured settlements, paper Figs. 15-16) and, with "
      "calibration.strength_rolling_friction_grid, the disks' friction and rolling friction "
      "by biaxial tests against the sand's phi' and psi");
  add_common_options(c, *o);
  c->add_option("--specimen", *specimen,
                "the 1 g bed (default <output.dir>/generate/specimen.scarp)");
  c->add_option("--part", *part,
                "stiffness, strength or both (default: both; the strength part only with its "
                "grid set)")
      ->check(CLI::IsMember({"stiffness", "strength", "both"}));
  c->callback([o, specimen, part] {
    Session s(*o, "calibrate");
    CalibrateOptions co;
    co.specimen_path = *specimen;
    co.stiffness = *part != "strength";
    co.strength = *part != "stiffness";
    const CalibrateResult r = run_calibrate(s.config, s.context("calibrate"), co);
    if (r.stiffness) print_stiffness(r);
    if (r.strength.ran)
      print_strength(r.strength);
    else if (co.strength)
      std::printf("Strength: not calibrated (calibration.strength_rolling_friction_grid is "
                  "empty)\n");
    std::printf("results: %s/calibrate\n", s.root().c_str());
  });
}

}  // namespace scarp::cli

