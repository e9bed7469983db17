// What every stage command does before work starts: load and validate the experiment,
// apply command-line overrides, guard the output folder, open the run log and the progress
// line, and build the stage context.
#pragma once

#include <memory>
#include <string>

#include "config/experiment.h"
#include "experiment/stage.h"
#include "io/progress.h"
#include "io/run_log.h"

namespace CLI {
class App;
}

namespace scarp::cli {

struct CommonOptions {
  std::string experiment;   // the TOML file
  std::string out;          // overrides output.dir
  int threads = -1;         // overrides threads
  bool force = false;       // take over a folder holding another experiment's results
  bool quiet = false;
  bool strict_geometry = false;  // a box too short for the fault's analysis windows is an error
  double checkpoint_every_s = -1;  // overrides output.checkpoint_every_s
  bool profile = false;     // print where each stage's time goes (also SCARP_PROFILE=1)
};

void add_common_options(CLI::App* cmd, CommonOptions& o);

class Session {
 public:
  Session(const CommonOptions& o, const std::string& command);
  ExperimentConfig config;
  std::unique_ptr<Progress> progress;
  std::unique_ptr<RunLog> log;
  std::unique_ptr<Profile> profile;  // --profile (null: off)
  // A stage's context, writing into <output dir>/<sub>.
  StageContext context(const std::string& sub) const;
  std::string root() const { return config.output.dir; }
};

}  // namespace scarp::cli
