// The measured data an experiment file may name (docs/experiment-file.md), read strictly: a
// strict CSV table (csv.h: a header, then rows of finite numbers), the columns each file needs
// (others are ignored, in any order) and the rules below.  Every problem is an InputError of
// one line naming the file and line.  load_experiment (config/experiment_toml.h) reads both
// files, so a bad one is refused before any stage runs; calibration and analysis read them
// again where they use them, through the same functions.
#pragma once

#include <string>
#include <vector>

namespace scarp {

// calibration.measured_csv: columns g_level, settlement_mm (the surface settlement since the
// first g-level, any finite number); at least two rows, g_level >= 1 and increasing down the
// file.
struct MeasuredSettlements {
  std::vector<double> g_level;
  std::vector<double> settlement_mm;
};
MeasuredSettlements read_measured_settlements(const std::string& path);

// output.measured_profiles_csv: columns x_mm, dy_mm, throw_mm, g_level, one row per point, at
// least one row; g_level >= 1, throw_mm >= 0.  One entry per (g-level, throw), points sorted
// by x (equal x in file order), in metres; rows whose g-levels agree to 1e-6 g and throws to
// 1 um are one profile.
struct MeasuredProfile {
  double g_level = 0;
  double throw_m = 0;
  std::vector<double> x_m, dy_m;
};
std::vector<MeasuredProfile> read_measured_profiles(const std::string& path);

}  // namespace scarp
