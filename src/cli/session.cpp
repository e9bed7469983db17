#include "cli/session.h"

#include <omp.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "experiment/analyze.h"
#include "io/output_dir.h"

namespace scarp::cli {

void add_common_options(CLI::App* cmd, CommonOptions& o) {
  cmd->add_option("experiment", o.experiment, "experiment file (TOML)")->required();
  cmd->add_option("--out", o.out, "output folder (overrides output.dir)");
  cmd->add_option("--threads", o.threads, "OpenMP threads (overrides threads; 0 = all cores)");
  cmd->add_flag("--force", o.force, "reuse a folder that holds another experiment's results");
  cmd->add_flag("--quiet", o.quiet, "no progress line");
  cmd->add_flag("--strict-geometry", o.strict_geometry,
                "refuse a box too short for the fault's analysis windows (else a warning)");
  cmd->add_option("--checkpoint-every", o.checkpoint_every_s,
                  "seconds between checkpoints (overrides output.checkpoint_every_s)");
  cmd->add_flag("--profile", o.profile,
                "print where each stage's wall time goes (also SCARP_PROFILE=1); "
                "written to <stage>/profile.txt");
}

Session::Session(const CommonOptions& o, const std::string& command) {
  config = load_experiment(o.experiment);
  if (!o.out.empty()) config.output.dir = o.out;
  if (o.threads >= 0) config.threads = o.threads;
  if (o.checkpoint_every_s >= 0) config.output.checkpoint_every_s = o.checkpoint_every_s;
  validate_experiment(config, o.experiment);
  // a box too short for the dip: said before any work (the bed alone can take many minutes),
  // by the commands that make the bed or fault it
  const bool faults = command == "generate" || command == "fault" || command == "run";
  const std::string short_box = faults ? box_shortfall(config) : std::string();
  if (!short_box.empty() && o.strict_geometry)
    throw InputError(o.experiment + ": " + short_box + " (--strict-geometry)");
  if (!short_box.empty())
    std::fprintf(stderr, "scarp: warning: %s: %s (--strict-geometry makes this an error)\n",
                 o.experiment.c_str(), short_box.c_str());
  if (config.threads == 0) config.threads = omp_get_max_threads();
  const std::string toml = dump_experiment(config);
  const std::string fp = fingerprint(config);
  const OutputDirMode mode = prepare_output_dir(config.output.dir, toml, fp, o.force);
  RunInfo info;
  info.version = SCARP_VERSION;
  info.command_line = "scarp " + command + " " + o.experiment;
  info.config_toml = toml;
  info.fingerprint = fp;
  info.seed = config.specimen.seed;
  info.threads = config.threads;
  info.resumed = mode == OutputDirMode::resume;
  log = std::make_unique<RunLog>(config.output.dir, info);
  if (!short_box.empty()) log->event(command, "warning: " + short_box);
  Progress::Options po;
  po.mode = o.quiet ? Progress::Mode::quiet : Progress::Mode::automatic;
  progress = std::make_unique<Progress>(po);
  if (o.profile || profile_from_environment()) profile = std::make_unique<Profile>();
}

StageContext Session::context(const std::string& sub) const {
  StageContext c;
  c.dir = config.output.dir + "/" + sub;
  std::filesystem::create_directories(c.dir);
  c.threads = config.threads;
  c.checkpoint_every_s = config.output.checkpoint_every_s;
  c.progress = progress.get();
  c.log = log.get();
  c.profile = profile.get();
  return c;
}

}  // namespace scarp::cli
