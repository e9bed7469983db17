// A small generated bed (about 300 disks, 60 x 40 mm) for the consolidation and calibration
// tests, made once and cached in the temporary folder (every test runs in its own process).
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>

#include "config/experiment.h"
#include "engine/errors.h"
#include "experiment/generate.h"
#include "experiment/specimen.h"
#include "experiment/stage.h"

namespace scarp::consol_test {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("scarp_test_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  std::string str() const { return path.string(); }
};

// The small study: the tiny box of the consolidation tests, consolidated at 1, 20, 40 g.
inline ExperimentConfig small_config(const std::string& out_dir) {
  ExperimentConfig c;
  c.name = "small";
  c.threads = 1;
  c.specimen.box_left_m = -0.03;
  c.specimen.box_right_m = 0.03;
  c.specimen.height_m = 0.04;
  c.specimen.layers = 6;
  c.specimen.disks_per_layer = 95;
  c.specimen.marker_spacing_m = 0.01;
  c.specimen.marker_thickness_m = 0.002;
  c.consolidation.g_levels = {1, 20, 40};
  c.consolidation.measure_radius_m = 0.006;
  c.consolidation.profile_points = 7;
  c.fault.g_levels = {40};
  c.output.dir = out_dir;
  c.output.vtk = false;
  c.output.figures = false;
  c.output.checkpoint_every_s = 1e9;
  return c;
}

// Path of the cached 1 g bed of small_config (generated when missing or unreadable).
inline std::string small_bed() {
  const fs::path cache = fs::temp_directory_path() / "scarp_test_small_bed_v1.scarp";
  try {
    (void)load_specimen(cache.string());
    return cache.string();
  } catch (const InputError&) {
  }
  TempDir t("small_bed_gen");
  const ExperimentConfig c = small_config(t.str());
  StageContext ctx;
  ctx.dir = t.str() + "/generate";
  ctx.checkpoint_every_s = 1e9;
  const GenerateResult g = run_generate(c, ctx);
  // atomic publish: concurrent test processes may race here, each with an identical file
  const fs::path tmp = cache.string() + "." + std::to_string(::getpid());
  fs::copy_file(g.specimen_path, tmp, fs::copy_options::overwrite_existing);
  fs::rename(tmp, cache);
  return cache.string();
}

}  // namespace scarp::consol_test
