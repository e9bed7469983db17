// A tiny bed for the fault and analyze tests (about 250 disks in a 90 x 24 mm box with the
// fault container: walls 1-5, the tip at x = 0), built directly (disks on a jittered grid,
// settled at 1 g, trimmed, settled again, marker layers every 6 mm) and cached once per ctest
// run (support/test_files.h).
#pragma once

#include <filesystem>
#include <random>
#include <string>

#include "config/experiment.h"
#include "engine/errors.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "experiment/container.h"
#include "experiment/generate.h"
#include "experiment/specimen.h"
#include "experiment/stage.h"
#include "support/test_files.h"

namespace scarp::fault_test {

namespace fs = std::filesystem;

using test::TempDir;

// The tiny study: 90 x 24 mm bed, a 3 mm throw at 1 g at a fixed speed, profiles every 1 mm.
inline ExperimentConfig tiny_config(const std::string& out_dir) {
  ExperimentConfig c;
  c.name = "tiny-fault";
  c.threads = 1;
  c.specimen.box_left_m = -0.03;
  c.specimen.box_right_m = 0.06;
  c.specimen.height_m = 0.024;
  c.specimen.layers = 2;
  c.specimen.disks_per_layer = 150;
  c.specimen.marker_spacing_m = 0.006;
  c.specimen.marker_thickness_m = 0.003;
  c.consolidation.g_levels = {1, 2, 4};
  c.consolidation.measure_radius_m = 0.006;
  c.consolidation.profile_columns = 1;
  c.fault.g_levels = {1};
  c.fault.throw_m = 0.003;
  c.fault.speed_m_s = 0.05;
  c.fault.profile_every_m = 0.001;
  c.fault.snapshot_throws_m = {0.002};
  c.fault.scan_x_min_m = -0.03;
  c.fault.scan_x_max_m = 0.06;
  c.fault.scan_spacing_m = 0.001;
  c.output.dir = out_dir;
  c.output.vtk = false;
  c.output.figures = false;
  c.output.checkpoint_every_s = 1e9;
  return c;
}

inline World build_tiny_bed(const ExperimentConfig& c) {
  World::Settings s;
  s.threads = 1;
  World w(s);
  add_container(w, container_from(c, 0.1));
  const DepthStiffness law = depth_stiffness_from(c.contact);
  BallMaterial mat;
  mat.kn = law.kn0;
  mat.ks = law.kn0 / law.kn_over_ks;
  mat.mu = 0.3;  // a low deposition friction packs denser
  std::mt19937_64 rng(7);
  const double rmax = 1.49e-3, pitch = 2 * rmax + 0.2e-3;
  const double L = c.specimen.box_left_m, R = c.specimen.box_right_m;
  for (int row = 0; row < 10; ++row)
    for (int col = 0;; ++col) {
      const double x = L + rmax + 0.1e-3 + col * pitch + (row % 2) * 0.5 * pitch;
      if (x > R - rmax - 0.1e-3) break;
      const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;
      const double r = u < 0.766 ? 1.49e-3 : u < 0.844 ? 1.05e-3 : 0.74e-3;
      w.add_ball(x, rmax + 0.1e-3 + row * pitch, r, mat);
    }
  apply_depth_stiffness(w, law);
  StageContext ctx;
  ctx.checkpoint_every_s = 1e9;
  SettleOptions so;
  so.stiffness = &law;
  so.max_steps = 400000;
  settle(w, so, ctx, {});
  std::vector<char> cut(w.size(), 0);
  for (std::size_t i = 0; i < w.size(); ++i) cut[i] = w.y()[i] > c.specimen.height_m;
  w.remove_balls(cut);
  for (std::size_t i = 0; i < w.size(); ++i) w.set_ball_friction(i, c.contact.friction);
  apply_depth_stiffness(w, law);
  settle(w, so, ctx, {});
  const BedWindow win = central_window(L, R, 0.6);
  tag_marker_layers(w, c.specimen.marker_spacing_m, c.specimen.marker_thickness_m,
                    mean_surface_m(w, win));
  return w;
}

// Path of the cached 1 g bed (built when missing or unreadable).
inline std::string tiny_bed() {
  return test::cached_specimen("fault_bed", [](const std::string& path) {
    const ExperimentConfig c = tiny_config("unused");
    const World w = build_tiny_bed(c);
    SpecimenInfo info;
    info.stage = "test";
    info.g_level = 1.0;
    info.height_m = c.specimen.height_m;
    info.box_left_m = c.specimen.box_left_m;
    info.box_right_m = c.specimen.box_right_m;
    save_specimen(path, w, info);
  });
}

}  // namespace scarp::fault_test
