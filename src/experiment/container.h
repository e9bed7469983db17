// The fault container of the reference study (MODEL.md section 3, Fig. 13) as walls.
//
//   wall 1  hanging-wall base      y = 0, box_left <= x <= 0        moves with the block
//   wall 2  footwall base          y = 0, 0 <= x <= box_right       fixed
//   wall 3  footwall end           x = box_right                    fixed
//   wall 4  hanging-wall end       x = box_left                     moves with the block
//   wall 5  the fault face, along the fault plane:
//           reverse: the block's face (its skirt), from the block's corner down the plane,
//                    length fault_face_length_m; moves with the block.  Moving up-dip, it
//                    covers the footwall's face below the corner.
//           normal:  the part of the footwall's face that the block has uncovered, from the
//                    block's corner up to the tip: fixed material whose lower end follows the
//                    corner (Wall::end_a_group), so it grows from a point at zero slip.  Below
//                    the corner the footwall's face is covered by the block and is no wall:
//                    a disk on wall 1 next to the corner must not touch it through the block.
//
//   reverse (block up-dip by s)            normal (block down-dip by s)
//
//        4|     sand                          4|      sand
//         |_____________C                      |              / tip
//           1           \  5 (skirt)            \            /___________ 2
//                        \_____________ 2        |________C /  5 (footwall face)
//                     tip \                         1      /
//                          \                              /
//
// The block (walls 1, 4 and, reverse, 5) is wall group kBlockGroup; a reverse slip s moves it
// by s (cos beta, sin beta), a normal slip by -s (cos beta, sin beta).  Every wall is one-sided
// with the sand on the left of a -> b (Wall::side = +1), so no wall acts from behind on a disk
// that reaches it round a corner; where walls meet (the block's corner C, the tip, the box's
// corners) the engine counts the shared point once (engine/wall_kernel.h).  So the boundary
// of the sand is closed, and covered once, at every block position of either sense
// (tests/experiment/test_container.cpp).
//
// A bed is generated and consolidated in the reverse container; at zero slip wall 5 of either
// sense and any dip touches no disk (it lies behind walls 1 and 2 except at the tip, which
// walls 1 and 2 already count), so the fault stage installs the wall 5 of its own sense, dip
// and throw without changing the bed.
#pragma once

#include <array>
#include <string>

#include "config/experiment.h"
#include "engine/wall.h"

namespace scarp {

class World;

inline constexpr int kBlockGroup = 0;
inline constexpr int kFaultFaceLabel = 5;

struct ContainerGeometry {
  double box_left_m = -0.150, box_right_m = 0.850;
  double wall_height_m = 1.2;     // end walls reach this high
  double dip_deg = 60.0;
  std::string sense = "reverse";  // which face wall 5 is (see above)
  double fault_face_length_m = 0.3;  // wall 5, along the dip below the tip
  double wall_kn = 6e12, wall_ks = 6e12, wall_mu = 0.0, wall_mu_r = 0.0;
};

// The container of the bed stages (reverse sense); the fault stage sets `sense`.
ContainerGeometry container_from(const ExperimentConfig& c, double wall_height_m);

// Adds walls 1..5 (labels 1..5) to the world, the block at zero slip.
void add_container(World& w, const ContainerGeometry& g);

// Replaces wall 5 of a container at zero slip by the fault face of g (its sense, dip and
// throw: a bed generated for another experiment has its own), unless it already is that wall;
// the block's group velocity is left alone.  InputError if the world has no wall 5 or the block
// has moved.
void install_fault_face(World& w, const ContainerGeometry& g);

// The five walls of the container with the block moved by slip s >= 0 along its sense, in the
// order and with the labels add_container gives them (for geometric checks and tests).
std::array<Wall, 5> container_walls(const ContainerGeometry& g, double slip_m);

// Unit vector of the block's motion for a slip sense ("reverse" or "normal").
void block_direction(double dip_deg, const std::string& sense, double& ux, double& uy);

}  // namespace scarp
