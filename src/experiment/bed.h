// What the stages share about the bed (issue 9): the experiment's contact-stiffness law, the
// settling options and the guard box built from the configuration, and the two steps every
// stage that changes the gravity takes, the path of g-levels to N g and "this bed at g".
// generate, consolidate and fault used to build each of these themselves.
#pragma once

#include <vector>

#include "config/experiment.h"
#include "engine/guards.h"
#include "engine/stiffness.h"
#include "engine/world.h"
#include "experiment/stage.h"

namespace scarp {

// Eq. 13 as configured (contact.kn0_N_m, stiffness_exponent, ...).
DepthStiffness depth_stiffness_from(const ContactConfig& c);

// How far a disk centre may stray outside the box before a guard stops the run.
inline constexpr double kGuardMargin_m = 0.01;

// The guard box [x_min, x_max] x [y_min, y_max], with kGuardMargin_m around it.
GuardLimits guard_box(double x_min, double x_max, double y_min, double y_max);

// Settling to equilibrium as the specimen table asks (specimen.settle_ratio, settle_max_steps),
// refreshing `law` at each check, inside `guards`.  The caller names the stage and may add a
// rest criterion or its own check interval.
SettleOptions settle_options(const SpecimenConfig& sp, const DepthStiffness& law,
                             const GuardLimits& guards);

// The world at g-level g with its Eq. 13 stiffness for that level: the start of a level.
void set_bed_g_level(World& w, double g, const DepthStiffness& law);

// The g-levels a bed at `from` g passes on its way to `to` g: the consolidation levels
// strictly between, then `to` (just `to` when it is not above `from`).
std::vector<double> path_to_g(const std::vector<double>& consolidation_levels, double from,
                              double to);

}  // namespace scarp
