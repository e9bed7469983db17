#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/session.h"
#include "experiment/fault.h"
#include "experiment/layout.h"

namespace scarp::cli {

void register_fault(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto g = std::make_shared<double>(0.0);
  auto specimen = std::make_shared<std::string>();
  auto speed = std::make_shared<double>(-1.0);
  auto suffix = std::make_shared<std::string>();
  auto* c = app.add_subcommand(
      "fault", "Move the hanging-wall block along the fault to the throw, scanning the surface");
  add_common_options(c, *o);
  c->add_option("--g", *g, "g-level (default: the last of fault.g_levels)")
      ->check(positive());
  c->add_option("--specimen", *specimen,
                "bed to fault (default: <out>/consolidate/specimen_<N>g.scarp, else "
                "<out>/generate/specimen.scarp brought to N g)");
  c->add_option("--speed", *speed,
                "block speed along the fault, m/s (overrides fault.speed_m_s; 0 = automatic)")
      ->check(non_negative());
  c->add_option("--suffix", *suffix,
                "write into fault-<N>g-<suffix> (e.g. a run at another speed, to compare with "
                "scarp analyze --compare)");
  c->callback([o, g, specimen, speed, suffix] {
    Session s(*o, "fault");
    if (*speed >= 0) s.config.fault.speed_m_s = *speed;
    FaultOptions fo;
    fo.g_level = *g > 0 ? *g : s.config.fault.g_levels.back();
    fo.specimen = *specimen;
    const std::string sub = layout::fault_dir_name(fo.g_level, *suffix);
    const FaultResult r = run_fault(s.config, fo, s.context(sub));
    std::printf("%s: throw %.3f mm at %s g, speed %.4g m/s (inertial number %.3g, %s), %ld "
                "steps, %.0f s%s\n",
                sub.c_str(), r.final_throw_m * 1e3,
                g_label(r.g_level).c_str(), r.speed.speed_m_s, r.speed.inertial_number,
                r.speed.limit.c_str(), r.steps_fault, r.seconds,
                r.skipped ? " (finished before)" : "");
    std::printf("results: %s\n", r.dir.c_str());
  });
}

}  // namespace scarp::cli
