#include "engine/guards.h"

#include <cmath>
#include <cstdio>
#include <fmt/format.h>

#include "engine/errors.h"

namespace scarp {

namespace {

std::string g(double v) {
  return fmt::format("{:.6g}", v);
}

[[noreturn]] void fail(const World& w, const std::string& stage, std::size_t i,
                       const std::string& what, const std::string& advice) {
  std::string who = "disk id " + std::to_string(w.id()[i]) + " (index " + std::to_string(i) +
                    ") at (" + g(w.x()[i]) + ", " + g(w.y()[i]) + ") m";
  throw RunError(stage + ": step " + std::to_string(w.step_count()) + ": " + who + ": " + what +
                 "; " + advice);
}

constexpr const char* kUnstable =
    "the run is numerically unstable (try a smaller contact.dt_safety, or check the stiffness "
    "and density values)";

}  // namespace

double kinetic_energy(const World& w) {
  const auto &m = w.mass(), &vx = w.vx(), &vy = w.vy(), &sp = w.spin(), &r = w.radius();
  double ke = 0;
  for (std::size_t i = 0; i < w.size(); ++i)
    ke += 0.5 * m[i] * (vx[i] * vx[i] + vy[i] * vy[i]) + 0.25 * m[i] * r[i] * r[i] * sp[i] * sp[i];
  return ke;
}

void check_world(const World& w, const GuardLimits& lim, const std::string& stage,
                 GuardHistory* history) {
  const std::size_t n = w.size();
  const auto &x = w.x(), &y = w.y(), &vx = w.vx(), &vy = w.vy(), &sp = w.spin();
  const auto &fx = w.force_x(), &fy = w.force_y(), &mo = w.moment();
  const auto &m = w.mass(), &r = w.radius();
  const bool forces = fx.size() == n && fy.size() == n && mo.size() == n;
  const double x0 = lim.x_min - lim.margin_m, x1 = lim.x_max + lim.margin_m;
  const double y0 = lim.y_min - lim.margin_m, y1 = lim.y_max + lim.margin_m;
  double ke = 0, ke_max = -1;
  std::size_t i_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i]))
      fail(w, stage, i, "position is not finite", kUnstable);
    if (!std::isfinite(vx[i]) || !std::isfinite(vy[i]) || !std::isfinite(sp[i]))
      fail(w, stage, i,
           "velocity is not finite (vx=" + g(vx[i]) + ", vy=" + g(vy[i]) + ", spin=" + g(sp[i]) + ")",
           kUnstable);
    if (forces && (!std::isfinite(fx[i]) || !std::isfinite(fy[i]) || !std::isfinite(mo[i])))
      fail(w, stage, i,
           "force is not finite (fx=" + g(fx[i]) + ", fy=" + g(fy[i]) + ", moment=" + g(mo[i]) + ")",
           kUnstable);
    if (x[i] < x0 || x[i] > x1 || y[i] < y0 || y[i] > y1)
      fail(w, stage, i,
           "outside the box [" + g(lim.x_min) + ", " + g(lim.x_max) + "] x [" + g(lim.y_min) + ", " +
               g(lim.y_max) + "] m (margin " + g(lim.margin_m) + " m)",
           "a disk escaped through a wall (too fast for the wall stiffness, or a gap between "
           "walls)");
    const double e =
        0.5 * m[i] * (vx[i] * vx[i] + vy[i] * vy[i]) + 0.25 * m[i] * r[i] * r[i] * sp[i] * sp[i];
    ke += e;
    if (e > ke_max) ke_max = e, i_max = i;
  }
  if (n == 0) return;
  const std::string speed = "speed " + g(std::hypot(vx[i_max], vy[i_max])) + " m/s";
  if (!std::isfinite(ke) || ke > lim.max_kinetic_energy_J)
    fail(w, stage, i_max,
         "the kinetic energy " + g(ke) + " J exceeds the limit " + g(lim.max_kinetic_energy_J) +
             " J (this is the most energetic disk, " + speed + ")",
         kUnstable);
  if (history) {
    if (lim.runaway_factor > 1 && history->kinetic_energy_J >= 0 && ke > lim.runaway_floor_J &&
        ke > lim.runaway_factor * history->kinetic_energy_J)
      fail(w, stage, i_max,
           "the kinetic energy grew from " + g(history->kinetic_energy_J) + " J at step " +
               std::to_string(history->step) + " to " + g(ke) + " J, more than " +
               g(lim.runaway_factor) + " times (this is the most energetic disk, " + speed + ")",
           kUnstable);
    history->kinetic_energy_J = ke;
    history->step = w.step_count();
  }
}

}  // namespace scarp
