#include "experiment/bed.h"

namespace scarp {

DepthStiffness depth_stiffness_from(const ContactConfig& c) {
  DepthStiffness d;
  d.kn0 = c.kn0_N_m;
  d.exponent = c.stiffness_exponent;
  d.kn_over_ks = c.kn_over_ks;
  d.reference_depth = c.reference_depth_m;
  d.depth_floor = c.depth_floor_m;
  d.column_width = c.surface_bin_m;
  d.stress_dependent = c.stress_dependent;
  return d;
}

GuardLimits guard_box(double x_min, double x_max, double y_min, double y_max) {
  GuardLimits g;
  g.x_min = x_min;
  g.x_max = x_max;
  g.y_min = y_min;
  g.y_max = y_max;
  g.margin_m = kGuardMargin_m;
  return g;
}

SettleOptions settle_options(const SpecimenConfig& sp, const DepthStiffness& law,
                             const GuardLimits& guards) {
  SettleOptions so;
  so.ratio_target = sp.settle_ratio;
  so.max_steps = sp.settle_max_steps;
  so.stiffness = &law;
  so.guards = guards;
  return so;
}

void set_bed_g_level(World& w, double g, const DepthStiffness& law) {
  w.set_g_level(g);
  apply_depth_stiffness(w, law);
}

std::vector<double> path_to_g(const std::vector<double>& levels, double from, double to) {
  std::vector<double> r;
  if (to > from)
    for (double g : levels)
      if (g > from + 1e-9 && g < to - 1e-9) r.push_back(g);
  r.push_back(to);
  return r;
}

}  // namespace scarp
