#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/session.h"
#include "experiment/generate.h"

namespace scarp::cli {

void register_generate(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto* c = app.add_subcommand("generate",
                               "Generate the sand bed: layered pluviation, settle at 1 g, trim, settle");
  add_common_options(c, *o);
  c->callback([o] {
    Session s(*o, "generate");
    const GenerateResult r = run_generate(s.config, s.context("generate"));
    std::printf("disks %ld, solid fraction %.4f, unit weight %.2f kN/m^3 at 1 g, bed height "
                "%.2f mm, coordination %.2f, %ld steps, %.0f s\n",
                r.disks, r.solid_fraction, r.unit_weight_kN_m3, r.height_m * 1e3, r.coordination,
                r.steps, r.seconds);
    std::printf("specimen: %s\n", r.specimen_path.c_str());
  });
}

}  // namespace scarp::cli
