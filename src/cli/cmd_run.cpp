#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/session.h"
#include "experiment/study.h"

namespace scarp::cli {

void register_run(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto* c = app.add_subcommand(
      "run", "The whole study: generate, bring to each g-level, fault, analyse, report");
  add_common_options(c, *o);
  c->callback([o] {
    Session s(*o, "run");
    StageContext base = s.context(".");
    base.dir = s.root();
    const StudyResult r = run_study(s.config, base);
    for (const FaultResult& f : r.faults)
      std::printf("%s: throw %.2f mm, speed %.4g m/s (inertial number %.3g)%s\n",
                  fault_dir_name(f.g_level).c_str(), f.final_throw_m * 1e3, f.speed.speed_m_s,
                  f.speed.inertial_number, f.skipped ? " (finished before)" : "");
    for (const RunAnalysis& a : r.analysis.runs) {
      const double x = a.final_metrics.zone_start_x_m, dip = a.zone.near_surface_dip_deg;
      std::printf("%s g: deformation begins at x = %s, band width %.1f mm, near-surface dip %s\n",
                  g_label(a.g_level).c_str(),
                  std::isfinite(x) ? fmt::format("{:.1f} mm", x * 1e3).c_str() : "not measured",
                  a.zone.mean_band_width_m * 1e3,
                  std::isfinite(dip) ? fmt::format("{:.1f} deg", dip).c_str() : "not found");
      if (!a.not_measured.empty())
        std::printf("%s g: surface metrics not measured: %s\n", g_label(a.g_level).c_str(),
                    a.not_measured.c_str());
    }
    std::printf("report: %s (%.0f s)\n", r.report_path.c_str(), r.seconds);
  });
}

}  // namespace scarp::cli
