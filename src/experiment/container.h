// The fault container of the reference study (MODEL.md section 3, Fig. 13) as walls.
//
//   wall 1  hanging-wall base      y = 0, box_left <= x <= 0        moves with the block
//   wall 2  footwall base          y = 0, 0 <= x <= box_right       fixed
//   wall 3  footwall end           x = box_right                    fixed
//   wall 4  hanging-wall end       x = box_left                     moves with the block
//   wall 5  the block's fault face from the tip (0, 0) down the fault plane, moves with the block
//
// The block (walls 1, 4, 5) is wall group kBlockGroup; a reverse slip s moves it by
// s (cos beta, sin beta), a normal slip by -s (cos beta, sin beta).
#pragma once

#include "config/experiment.h"

namespace scarp {

class World;

inline constexpr int kBlockGroup = 0;

struct ContainerGeometry {
  double box_left_m = -0.150, box_right_m = 0.850;
  double wall_height_m = 1.2;     // end walls reach this high
  double dip_deg = 60.0;
  double fault_face_length_m = 0.3;  // wall 5, along the dip below the tip
  double wall_kn = 6e12, wall_ks = 6e12, wall_mu = 0.0;
};

ContainerGeometry container_from(const ExperimentConfig& c, double wall_height_m);

// Adds walls 1..5 (labels 1..5) to the world.
void add_container(World& w, const ContainerGeometry& g);

// Unit vector of the block's motion for a slip sense ("reverse" or "normal").
void block_direction(double dip_deg, const std::string& sense, double& ux, double& uy);

}  // namespace scarp
