#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "experiment/benchmark.h"

namespace scarp::cli {

void register_bench(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  auto json = std::make_shared<bool>(false);
  opt->bed_csv = "../shared/bench/bed30k.csv";
  auto* c = app.add_subcommand("bench", "Time the shared benchmark case (settled bed at 80 g)");
  c->add_option("--bed", opt->bed_csv, "bed CSV (x_m,y_m,r_m)")->capture_default_str();
  c->add_option("--steps", opt->steps, "steps to run")->capture_default_str();
  c->add_option("--dt", opt->dt, "time step, s")->capture_default_str();
  c->add_option("--g-level", opt->g_level, "gravity as a multiple of 9.81 m/s^2")->capture_default_str();
  c->add_option("--threads", opt->threads, "OpenMP threads")->capture_default_str();
  c->add_option("--skin", opt->skin, "Verlet-list skin, m")->capture_default_str();
  c->add_option("--case", opt->kind,
                 "bed: the shared case (fixed step); fault: the fault stage on the shared bed "
                 "(80 g, its own time step, refreshes and captures)")
      ->capture_default_str();
  c->add_option("--throw", opt->throw_m, "fault case: the throw to reach, m")->capture_default_str();
  c->add_option("--rolling-friction", opt->rolling_friction,
                "disk-disk rolling resistance mu_r (0: none; its cost against none)")
      ->capture_default_str()
      ->check(non_negative());
  c->add_flag("--json", *json, "print one JSON object");
  c->callback([opt, json] {
    const BenchResult r = run_benchmark(*opt);
    if (*json) {
      std::printf("%s\n", to_json(r).c_str());
    } else {
      std::printf("case                 %s\n", r.kind.c_str());
      std::printf("particles            %zu\n", r.particles);
      if (r.kind == "fault")
        std::printf("steps                %ld (of block motion; timed: the stage)\n", r.steps);
      else
        std::printf("steps                %ld (timed: %ld)\n", r.steps, r.steps - 1);
      std::printf("threads              %d\n", r.threads);
      std::printf("loop time            %.3f s\n", r.seconds);
      std::printf("particle-steps/s     %.4g\n", r.particle_steps_per_s);
      std::printf("mean contacts/disk   %.3f\n", r.mean_contacts);
      std::printf("peak RSS / particle  %.0f B\n", r.peak_rss_bytes_per_particle);
      std::printf("list rebuilds        %ld\n", r.rebuilds);
      std::printf("candidate pairs      %zu (cross %zu)\n", r.candidate_pairs, r.cross_pairs);
      std::printf("unbalanced ratio     %.3g\n", r.unbalanced_ratio);
      std::printf("lanes (balls)       ");
      for (const std::size_t b : r.lane_balls) std::printf(" %zu", b);
      std::printf("  (split by the threads' measured speed)\n");
      if (r.kind != "fault")  // the fault stage runs its own worlds; their governors are not reported
        std::printf("threads in use       %d (%ld probes: %ld steps in %.3f s; %ld switches)\n",
                    r.threads_in_use, r.thread_probes, r.thread_probe_steps, r.thread_probe_seconds,
                    r.thread_switches);
      if (std::isfinite(r.governor_overhead))
        std::printf("governor overhead    %+.2f %% (its time against its own speed on %d thread%s)\n",
                    100.0 * r.governor_overhead, r.threads_in_use, r.threads_in_use == 1 ? "" : "s");
      if (!r.profile.empty()) std::printf("%s", r.profile.c_str());
    }
  });
}

}  // namespace scarp::cli
