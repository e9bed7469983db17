// Tiny sweeps for the sweep tests: the 90 x 24 mm bed of tests/experiment/fault_bed.h
// (tiny_config, 3 layers of 120 disks, 1 -> 4 g, a 2 mm throw at 4 g), about 1 s per member.
#pragma once

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/cli_run.h"
#include "support/test_files.h"

namespace scarp::sweep_test {

using test::CliRun;
using test::run_scarp;

namespace fs = std::filesystem;

// The tiny experiment (tests/data/tiny-sweep.toml, shared with the Slurm test).
inline std::string tiny_experiment() {
  return test::slurp(fs::path(SCARP_SOURCE_DIR) / "tests/data/tiny-sweep.toml");
}

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace scarp::sweep_test
