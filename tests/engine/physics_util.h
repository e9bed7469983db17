// Small helpers shared by the engine physics tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/contact_law.h"
#include "engine/world.h"

namespace scarp::testing {

// A ball material with the given normal stiffness (ks = kn / 3), friction and damping.
inline BallMaterial material(double kn, double mu, double alpha, double density = 1850.0) {
  BallMaterial m;
  m.density = density;
  m.kn = kn;
  m.ks = kn / 3.0;
  m.mu = mu;
  m.alpha = alpha;
  return m;
}

// A fixed wall segment with PFC's 6e12 N/m stiffness and the given friction.
inline Wall wall(double ax, double ay, double bx, double by, double mu = 0.0, int group = -1) {
  Wall w;
  w.ax = ax, w.ay = ay, w.bx = bx, w.by = by;
  w.mu = mu;
  w.group = group;
  return w;
}

inline double disk_mass(double density, double r) { return density * std::numbers::pi * r * r; }

// A world's saved state as bytes, and a world loaded from them.
inline std::string save(const World& w) {
  std::ostringstream o(std::ios::binary);
  w.save_state(o);
  return o.str();
}
inline void load(World& w, const std::string& s) {
  std::istringstream in(s, std::ios::binary);
  w.load_state(in);
}

// Nine disks in a walled column on a floor (wall 0, group 0) that a test can drag sideways:
// shear forces build and slide.  far_ball_now: a tenth disk far away (its later addition
// forces a list rebuild).  mu_r > 0: rolling friction on the disks and half of it on the floor.
inline void dragged_column(World& w, bool far_ball_now, double mu_r = 0.0) {
  Wall floor = wall(-0.05, 0.0, 0.05, 0.0, 0.6, 0);
  floor.mu_r = 0.5 * mu_r;
  w.add_wall(floor);
  w.add_wall(wall(-4e-3, 0.0, -4e-3, 0.02, 0.3));
  w.add_wall(wall(4e-3, 0.02, 4e-3, 0.0, 0.3));
  for (int k = 0; k < 3; ++k)
    for (int row = 0; row < 3; ++row)
      w.add_ball(-2.2e-3 + 2.2e-3 * k + (row % 2) * 0.3e-3, 1.05e-3 + 2.1e-3 * row,
                 1.0e-3 - 0.05e-3 * k, material(1e7, 0.4 + 0.1 * row, 0.7));
  if (far_ball_now) w.add_ball(0.5, 0.5, 1e-3, material(1e7, 0.5, 0.7));
  if (mu_r > 0.0) w.set_rolling_friction(mu_r);
}

// A hexagonal pile of equal disks resting on a floor: cheap to build, quiet to step.
inline World pile(int threads, int cols, int rows) {
  World::Settings s;
  s.g_level = 1.0;
  s.threads = threads;
  s.serial_below = 0;
  World w(s);
  const double r = 1e-3, width = 2.0 * r * (cols + 1);
  w.add_wall(wall(0.0, 0.0, width, 0.0, 0.0));
  w.add_wall(wall(width, 0.0, width, 1.0, 0.0));
  w.add_wall(wall(0.0, 1.0, 0.0, 0.0, 0.0));
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      w.add_ball(r * (2.0 * i + 1.0 + (j % 2)), r * (1.0 + 1.7320508075688772 * j), r * 0.999,
                 material(1e7, 0.5, 0.7));
  return w;
}

// Least-squares slope of y against x.
inline double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double sx = 0, sy = 0;
  for (std::size_t k = 0; k < x.size(); ++k) sx += x[k], sy += y[k];
  const double mx = sx / n, my = sy / n;
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxy / sxx;
}

// The ball-wall contact record of ball i with wall index wi, or nullptr.
inline const ContactRecord* wall_contact(const std::vector<ContactRecord>& cs, int i, int wi) {
  for (const auto& c : cs)
    if (c.i == i && c.j == -wi - 1) return &c;
  return nullptr;
}

}  // namespace scarp::testing
