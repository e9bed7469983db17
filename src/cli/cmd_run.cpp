#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/measured.h"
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
      std::printf("%s g: deformation begins at x = %s, band width %.1f mm, near-surface dip %s\n",
                  g_label(a.g_level).c_str(), mm_text(a.final_metrics.zone_start_x_m).c_str(),
                  a.zone.mean_band_width_m * 1e3,
                  deg_text(a.zone.near_surface_dip_deg, "not found").c_str());
      if (!a.not_measured.empty())
        std::printf("%s g: surface metrics not measured: %s\n", g_label(a.g_level).c_str(),
                    a.not_measured.c_str());
    }
    std::printf("report: %s (%.0f s)\n", r.report_path.c_str(), r.seconds);
  });
}

}  // namespace scarp::cli
