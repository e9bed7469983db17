#include "experiment/container.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "engine/errors.h"
#include "engine/world.h"

namespace scarp {

ContainerGeometry container_from(const ExperimentConfig& c, double wall_height_m) {
  ContainerGeometry g;
  g.box_left_m = c.specimen.box_left_m;
  g.box_right_m = c.specimen.box_right_m;
  g.wall_height_m = wall_height_m;
  g.dip_deg = c.fault.dip_deg;
  // long enough that its far end stays below the tip and the block's corner for the whole
  // slip, with margin
  const double slip = c.fault.throw_m / std::sin(c.fault.dip_deg * std::numbers::pi / 180.0);
  g.fault_face_length_m = 2.0 * slip + 0.05;
  g.wall_kn = c.contact.wall_kn_N_m;
  g.wall_ks = c.contact.wall_ks_N_m;
  g.wall_mu = c.contact.wall_friction;
  g.wall_mu_r = c.contact.wall_rolling_friction;
  return g;
}

std::array<Wall, 5> container_walls(const ContainerGeometry& g, double s) {
  std::array<Wall, 5> out;
  double ux = 0, uy = 0;
  block_direction(g.dip_deg, g.sense, ux, uy);
  const double b = g.dip_deg * std::numbers::pi / 180.0;
  const double cb = std::cos(b), sb = std::sin(b), L = g.fault_face_length_m;
  const double dx = s * ux, dy = s * uy;  // the block's displacement
  auto wall = [&](Wall& wl, double ax, double ay, double bx, double by, int group, int label) {
    wl = Wall{};
    wl.ax = ax, wl.ay = ay, wl.bx = bx, wl.by = by;
    wl.kn = g.wall_kn, wl.ks = g.wall_ks, wl.mu = g.wall_mu, wl.mu_r = g.wall_mu_r;
    wl.group = group;
    wl.label = label;
    wl.side = 1;  // the sand on the left of a -> b
  };
  wall(out[0], g.box_left_m + dx, dy, dx, dy, kBlockGroup, 1);
  wall(out[1], 0.0, 0.0, g.box_right_m, 0.0, -1, 2);
  wall(out[2], g.box_right_m, 0.0, g.box_right_m, g.wall_height_m, -1, 3);
  wall(out[3], g.box_left_m + dx, g.wall_height_m + dy, g.box_left_m + dx, dy, kBlockGroup, 4);
  if (g.sense == "normal") {  // the footwall's face the block uncovers: from its corner up
    wall(out[4], dx, dy, 0.0, 0.0, -1, kFaultFaceLabel);
    out[4].end_a_group = kBlockGroup;
  } else {
    wall(out[4], dx, dy, dx - L * cb, dy - L * sb, kBlockGroup, kFaultFaceLabel);
  }
  return out;
}

void add_container(World& w, const ContainerGeometry& g) {
  for (const Wall& wl : container_walls(g, 0.0)) w.add_wall(wl);
  w.set_group_velocity(kBlockGroup, 0.0, 0.0);
}

void install_fault_face(World& w, const ContainerGeometry& g) {
  double bdx = 0, bdy = 0;
  w.group_displacement(kBlockGroup, bdx, bdy);
  if (bdx != 0.0 || bdy != 0.0)
    throw InputError("install_fault_face: the block has already moved");
  const std::array<Wall, 5> walls = container_walls(g, 0.0);
  for (std::size_t k = 0; k < w.walls().size(); ++k) {
    const Wall& now = w.walls()[k];
    if (now.label != kFaultFaceLabel) continue;
    if (!(now == walls[4])) w.set_wall(k, walls[4]);  // the same wall: not even the lists change
    return;
  }
  throw InputError("the bed has no fault face (wall 5): is it a bed of scarp generate?");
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
