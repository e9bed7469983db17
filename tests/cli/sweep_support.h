// Tiny sweeps for the sweep tests: the 90 x 24 mm bed of tests/experiment/fault_bed.h
// (tiny_config, 3 layers of 120 disks, 1 -> 4 g, a 2 mm throw at 4 g), about 1 s per member.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "support/test_files.h"

namespace scarp::sweep_test {

namespace fs = std::filesystem;

inline const char* kTinyExperiment = R"(name = "tiny-sweep"
threads = 1
[specimen]
box_left_m = -0.03
box_right_m = 0.06
height_m = 0.024
layers = 3
disks_per_layer = 120
marker_spacing_m = 0.006
marker_thickness_m = 0.003
[consolidation]
g_levels = [1, 4]
measure_radius_m = 0.006
profile_columns = 1
[fault]
g_levels = [4]
throw_m = 0.002
speed_m_s = 0.05
profile_every_m = 0.001
snapshot_throws_m = []
scan_x_min_m = -0.03
scan_x_max_m = 0.06
scan_spacing_m = 0.001
[output]
vtk = false
figures = true
)";

struct CliRun {
  int status = -1;
  std::string out, err;
};

// The scarp binary with `args` (shell words), its output captured in `dir`.
inline CliRun run_scarp(const fs::path& dir, const std::string& args) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string("'") + SCARP_BINARY + "' " + args + " >'" + out.string() +
                          "' 2>'" + err.string() + "'";
  const int rc = std::system(cmd.c_str());
  CliRun r;
  if (rc != -1 && WIFEXITED(rc)) r.status = WEXITSTATUS(rc);
  r.out = test::slurp(out);
  r.err = test::slurp(err);
  return r;
}

inline void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

}  // namespace scarp::sweep_test
