// Numerical guards: stop a run that has gone bad (NaN, a disk escaped, energy running away)
// with one line naming the stage, the step and the particle, instead of producing nonsense.
// Reads only World's public accessors; O(N) with no allocation, cheap enough to call every few
// hundred steps.
#pragma once

#include <limits>
#include <string>

#include "engine/world.h"

namespace scarp {

struct GuardLimits {
  // Disk centres must stay inside [x_min - margin, x_max + margin] x [y_min - margin,
  // y_max + margin] (the box; the caller updates it as walls move).  Infinite = no bound.
  double x_min = -std::numeric_limits<double>::infinity();
  double x_max = std::numeric_limits<double>::infinity();
  double y_min = -std::numeric_limits<double>::infinity();
  double y_max = std::numeric_limits<double>::infinity();
  double margin_m = 0.0;
  // Total kinetic energy (translational + rotational, J per metre of thickness) above this is
  // an error.  Infinite = no limit.
  double max_kinetic_energy_J = std::numeric_limits<double>::infinity();
  // > 1: the kinetic energy may grow by at most this factor from one check to the next
  // (judged only once it is above runaway_floor_J, so a bed at rest starting to move is fine).
  double runaway_factor = 0.0;
  double runaway_floor_J = 0.0;
};

// What the runaway check remembers between calls (one per stage).
struct GuardHistory {
  double kinetic_energy_J = -1.0;  // at the last check; < 0 = none yet
  long step = -1;
};

// Throws RunError, e.g. "fault-40g: step 123456: disk id 812 at (0.1021, 0.0433) m: velocity
// is not finite (vx=nan, vy=0.01, spin=0); the run is numerically unstable ...".
// `history` (optional) enables the runaway-growth check and is updated.
void check_world(const World& world, const GuardLimits& limits, const std::string& stage,
                 GuardHistory* history = nullptr);

// The kinetic energy check_world uses: sum of m v^2 / 2 + I w^2 / 2, I = m r^2 / 2.
double kinetic_energy(const World& world);

}  // namespace scarp
