// The sweep file (docs/sweep-file.md): an ensemble of experiments made from one base experiment
// file by varying some of its keys and the seed.  TOML in, SweepConfig out, strictly: every
// problem (an unknown or unvariable key with the nearest valid one suggested, an empty list,
// zipped lists of different lengths, more members than max_members, a value that breaks the
// base experiment's validation) is an InputError of one line naming the file (and position) and
// the key, raised before anything runs; every member's experiment is validated here.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "config/experiment.h"

namespace scarp {

// One varied key with its values (TOML text, as a member's experiment gets it).
struct SweepAxis {
  std::string key;                  // dotted experiment key, e.g. "fault.dip_deg"
  std::string where;                // "sweep.toml:7:1", for messages
  std::vector<std::string> values;  // TOML text of each value: "45", "[1, 40, 80]", "\"normal\""
};

struct SweepMember {
  std::size_t index = 0;            // in expansion order (docs/sweep-file.md)
  std::size_t group = 0;            // SweepConfig::groups index: the same values, another seed
  unsigned long seed = 0;           // specimen.seed
  std::vector<std::string> values;  // one per axis, the axis' value text
  std::string name;                 // its folder under <out>/members/
  ExperimentConfig config;          // validated; output.dir = <out>/members/<name>
};

struct SweepGroup {
  std::vector<std::string> values;   // one per axis
  std::string label;                 // "fault.dip_deg = 45, fault.sense = \"normal\"" ("base")
  std::vector<std::size_t> members;  // indices, in seed order
};

struct SweepConfig {
  std::string path;       // the sweep file
  std::string base_path;  // the base experiment file (relative to the sweep file's folder)
  std::string out_dir;    // absolute
  bool zip = false;       // combine = "zip": the i-th values of every axis together
  std::size_t max_members = 1000;
  std::vector<SweepAxis> axes;
  std::vector<unsigned long> seeds;
  ExperimentConfig base;
  std::vector<SweepMember> members;
  std::vector<SweepGroup> groups;
};

// Reads, expands and validates a sweep file and its base experiment.  `out_override`
// (non-empty) replaces the file's `out`.  Throws InputError (one line).
SweepConfig load_sweep(const std::string& path, const std::string& out_override = "");

}  // namespace scarp
