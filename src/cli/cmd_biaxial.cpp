#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/session.h"
#include "experiment/biaxial.h"

namespace scarp::cli {

void register_biaxial(CLI::App& app) {
  auto o = std::make_shared<CommonOptions>();
  auto* c = app.add_subcommand(
      "biaxial",
      "Biaxial compression tests of the bed's material: its friction and dilation angles "
      "([biaxial] table)");
  add_common_options(c, *o);
  c->callback([o] {
    Session s(*o, "biaxial");
    const BiaxialResult r = run_biaxial(s.config, s.context("biaxial"));
    std::printf("specimen: %ld disks, solid fraction %.4f (%s)\n", r.disks, r.solid_fraction,
                r.specimen_path.c_str());
    for (const BiaxialTestResult& t : r.tests)
      std::printf("sigma3 %7.2f kPa: peak friction %5.1f deg at %4.1f %%, critical %5.1f deg, "
                  "dilation %5.1f deg, E50 %.3g kPa, nu %.3f\n",
                  t.confining_Pa * 1e-3, t.peak_friction_deg, 100.0 * t.peak_axial_strain,
                  t.critical_friction_deg, t.dilation_deg_at_peak, t.E50_Pa * 1e-3, t.poisson);
    std::printf("Mohr-Coulomb envelope: peak %.1f deg, c = %.2f kPa; critical state %.1f deg, "
                "c = %.2f kPa\n",
                r.peak_envelope.friction_deg, r.peak_envelope.cohesion_Pa * 1e-3,
                r.critical_envelope.friction_deg, r.critical_envelope.cohesion_Pa * 1e-3);
  });
}

}  // namespace scarp::cli
