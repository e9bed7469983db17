// The files the stages write: particle tables (CSV, units in the column names), VTK for
// ParaView, bed pictures (PNG and SVG), and summary.json (keys in docs/outputs.md).
#pragma once

#include <string>
#include <vector>

#include "config/experiment.h"

namespace scarp {

class World;
struct GenerateResult;

// Average stress inside each disk, kPa, compression positive (Love's formula over the disk's
// contacts: sigma = -(1/A) sum (x_c - x_b) (x) f_c, A = pi r^2).
struct BallStress {
  std::vector<double> xx_kPa, yy_kPa, xy_kPa;
};
BallStress ball_stress(const World& w);

// stem.csv (id, x_mm, y_mm, r_mm, marker_layer, vx_mm_s, vy_mm_s, rotation_deg, kn_N_m,
// sigma_xx_kPa, sigma_yy_kPa, sigma_xy_kPa) and stem.vtp (the same as VTK point data, SI).
void write_particles(const std::string& stem, const World& w);

// A picture of the bed, disks coloured by marker layer (grey: untagged), walls drawn.
// Writes stem.png and stem.svg.  `x_range_mm`: {lo, hi} or empty for the whole box.
void draw_bed(const std::string& stem, const World& w, const std::string& title,
              std::vector<double> x_range_mm = {});

void write_generate_outputs(const ExperimentConfig& c, const std::string& dir, const World& w,
                            const GenerateResult& r);

}  // namespace scarp
