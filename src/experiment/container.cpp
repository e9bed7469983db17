#include "experiment/container.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/world.h"

namespace scarp {

ContainerGeometry container_from(const ExperimentConfig& c, double wall_height_m) {
  ContainerGeometry g;
  g.box_left_m = c.specimen.box_left_m;
  g.box_right_m = c.specimen.box_right_m;
  g.wall_height_m = wall_height_m;
  g.dip_deg = c.fault.dip_deg;
  // long enough that no gap opens at the tip for the whole slip, with margin
  const double slip = c.fault.throw_m / std::sin(c.fault.dip_deg * std::numbers::pi / 180.0);
  g.fault_face_length_m = 2.0 * slip + 0.05;
  g.wall_kn = c.contact.wall_kn_N_m;
  g.wall_ks = c.contact.wall_ks_N_m;
  g.wall_mu = c.contact.wall_friction;
  return g;
}

void add_container(World& w, const ContainerGeometry& g) {
  auto wall = [&](double ax, double ay, double bx, double by, int group, int label) {
    Wall wl;
    wl.ax = ax, wl.ay = ay, wl.bx = bx, wl.by = by;
    wl.kn = g.wall_kn, wl.ks = g.wall_ks, wl.mu = g.wall_mu;
    wl.group = group;
    wl.label = label;
    w.add_wall(wl);
  };
  const double b = g.dip_deg * std::numbers::pi / 180.0;
  const double L = g.fault_face_length_m;
  wall(g.box_left_m, 0.0, 0.0, 0.0, kBlockGroup, 1);
  wall(0.0, 0.0, g.box_right_m, 0.0, -1, 2);
  wall(g.box_right_m, 0.0, g.box_right_m, g.wall_height_m, -1, 3);
  wall(g.box_left_m, g.wall_height_m, g.box_left_m, 0.0, kBlockGroup, 4);
  wall(0.0, 0.0, -L * std::cos(b), -L * std::sin(b), kBlockGroup, 5);
  w.set_group_velocity(kBlockGroup, 0.0, 0.0);
}

void block_direction(double dip_deg, const std::string& sense, double& ux, double& uy) {
  const double b = dip_deg * std::numbers::pi / 180.0;
  const double s = sense == "normal" ? -1.0 : 1.0;
  if (sense != "normal" && sense != "reverse")
    throw std::invalid_argument("fault sense must be 'reverse' or 'normal'");
  ux = s * std::cos(b);
  uy = s * std::sin(b);
}

}  // namespace scarp
