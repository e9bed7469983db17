#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/session.h"
#include "experiment/consolidate.h"

namespace scarp::cli {

void register_consolidate(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto specimen = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "consolidate",
      "Self-weight consolidation: settle the 1 g bed at each consolidation.g_levels, record "
      "settlements, stress profiles, K0 and moduli");
  add_common_options(c, *o);
  c->add_option("--specimen", *specimen,
                "the 1 g bed (default <output.dir>/generate/specimen.scarp)");
  c->callback([o, specimen] {
    Session s(*o, "consolidate");
    ConsolidateOptions co;
    co.specimen_path = *specimen;
    const ConsolidateResult r = run_consolidate(s.config, s.context("consolidate"), co);
    std::printf("%zu g-levels, %ld disks, unit weight %.2f kN/m^3 at 1 g, bed height %.2f mm\n",
                r.levels.size(), r.disks, r.gamma_kN_m3, r.height_m * 1e3);
    std::printf("%8s %14s %12s %10s %10s %7s %9s %8s\n", "g", "settlement_mm", "eq2_mm",
                "sigma_kPa", "M_kPa", "K0", "steps", "s");
    for (const LevelResult& L : r.levels)
      std::printf("%8g %14.4f %12.4f %10.2f %10.0f %7.3f %9ld %8.1f\n", L.g_level,
                  L.settlement_m * 1e3, L.measured_m * 1e3, L.sigma_mid_kPa, L.M_kPa, L.K0,
                  L.steps, L.seconds);
    std::printf("settlement vs Eq. 2: RMS %.4f mm (relative %.3f); %ld steps, %.0f s\n",
                r.error.rms_mm, r.error.relative, r.steps, r.seconds);
    std::printf("results: %s/consolidate\n", s.root().c_str());
  });
}

}  // namespace scarp::cli
