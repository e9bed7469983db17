// A small generated bed (about 300 disks, 60 x 40 mm) for the consolidation and calibration
// tests, made once per ctest run and cached (support/test_files.h).
#pragma once

#include <filesystem>
#include <string>

#include "config/experiment.h"
#include "engine/errors.h"
#include "experiment/generate.h"
#include "experiment/specimen.h"
#include "experiment/stage.h"
#include "support/test_files.h"

namespace scarp::consol_test {

namespace fs = std::filesystem;

using test::TempDir;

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
  c.consolidation.profile_columns = 1;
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
  return test::cached_specimen("small_bed", [](const std::string& path) {
    TempDir t("small_bed_gen");
    const ExperimentConfig c = small_config(t.str());
    StageContext ctx;
    ctx.dir = t.str() + "/generate";
    ctx.checkpoint_every_s = 1e9;
    const GenerateResult g = run_generate(c, ctx);
    fs::copy_file(g.specimen_path, path, fs::copy_options::overwrite_existing);
  });
}

}  // namespace scarp::consol_test
