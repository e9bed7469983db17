// The specimen file: a sand bed saved by one stage and loaded by the next (the study reuses
// one bed).  A versioned, checksummed binary file (the checkpoint container, kind
// "scarp-specimen"): a small text header of key = value lines, then World::save_state.
#pragma once

#include <string>

#include "engine/world.h"

namespace scarp {

struct SpecimenInfo {
  int format = 1;
  std::string stage;              // who wrote it: "generate", "consolidate-80g", ...
  std::string fingerprint;        // of the experiment that made it
  double g_level = 1.0;           // the g-level it is in equilibrium at
  double height_m = 0.2;          // nominal bed height H
  double box_left_m = -0.150, box_right_m = 0.850;
  double surface_m = 0.0;         // mean surface elevation over the central part, m
  unsigned long seed = 0;
  long disks = 0;
};

void save_specimen(const std::string& path, const World& w, const SpecimenInfo& info);
// Throws InputError (one line, naming the path) when the file is missing, truncated, corrupt,
// of another format version, or not a specimen.
World load_specimen(const std::string& path, SpecimenInfo* info = nullptr);

}  // namespace scarp
