// A rigid line-segment wall (PFC2D's wall), as the engine stores it.
#pragma once

namespace scarp {

inline constexpr int kEndFollowsWall = -2;  // Wall::end_a_group: end a moves with `group`

// A segment from a to b.  Walls in the same group >= 0 move together with the group's
// prescribed velocity; group -1 is fixed.
//
// end_a_group: the group whose velocity moves end a, when it is not the wall's own.  A wall
// that a sliding block uncovers (the footwall's face as a normal-fault block slides down it)
// is fixed material (group -1: a ball on it rubs on a wall at rest) whose end a follows the
// block's corner along the wall's own line; it may then start with zero length.
//
// side: which side of the segment the balls are on.  0 = both (a free-standing wall); +1 = the
// left of a->b only, -1 = the right only.  A one-sided wall touches only a ball whose centre is
// on its front half-plane, so a wall that bounds a region (the container) cannot act from
// behind on a ball that reaches it past a corner (wall_kernel.h).
struct Wall {
  double ax = 0, ay = 0, bx = 0, by = 0;  // current endpoints, m
  double kn = 6.0e12, ks = 6.0e12;        // wall stiffness, N/m
  double mu = 0.0;                        // friction coefficient
  double mu_r = 0.0;                      // rolling friction (contact_law.h: rolling_moment)
  int group = -1;
  int label = 0;  // the user's wall number (the paper's 1..5)
  int side = 0;
  int end_a_group = kEndFollowsWall;

  bool operator==(const Wall&) const = default;
};

}  // namespace scarp
