#include "experiment/outputs.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine/world.h"
#include "experiment/generate.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "output/json.h"
#include "output/plot.h"
#include "output/vtk.h"

namespace scarp {

BallStress ball_stress(const World& w) {
  const std::size_t n = w.size();
  BallStress s;
  s.xx_kPa.assign(n, 0.0);
  s.yy_kPa.assign(n, 0.0);
  s.xy_kPa.assign(n, 0.0);
  auto add = [&](std::size_t b, double bx, double by, double fx, double fy) {
    s.xx_kPa[b] -= bx * fx;
    s.yy_kPa[b] -= by * fy;
    s.xy_kPa[b] -= 0.5 * (bx * fy + by * fx);
  };
  for (const ContactRecord& c : w.contacts()) {
    const double fx = c.fn * c.nx - c.fs * c.ny, fy = c.fn * c.ny + c.fs * c.nx;
    const auto i = static_cast<std::size_t>(c.i);
    // for ball-ball: (fx, fy) acts on j, minus on i; for walls it acts on the ball i
    const double bx = c.cx - w.x()[i], by = c.cy - w.y()[i];
    if (c.j >= 0) {
      add(i, bx, by, -fx, -fy);
      const auto j = static_cast<std::size_t>(c.j);
      add(j, c.cx - w.x()[j], c.cy - w.y()[j], fx, fy);
    } else {
      add(i, bx, by, fx, fy);
    }
  }
  for (std::size_t b = 0; b < n; ++b) {
    const double a = std::numbers::pi * w.radius()[b] * w.radius()[b];
    s.xx_kPa[b] /= a * 1e3;
    s.yy_kPa[b] /= a * 1e3;
    s.xy_kPa[b] /= a * 1e3;
  }
  return s;
}

void write_particles(const std::string& stem, const World& w) {
  const std::size_t n = w.size();
  const BallStress st = ball_stress(w);
  std::vector<double> id(n), x(n), y(n), r(n), tag(n), vx(n), vy(n), rot(n);
  for (std::size_t i = 0; i < n; ++i) {
    id[i] = static_cast<double>(w.id()[i]);
    x[i] = w.x()[i] * 1e3;
    y[i] = w.y()[i] * 1e3;
    r[i] = w.radius()[i] * 1e3;
    tag[i] = w.tag()[i];
    vx[i] = w.vx()[i] * 1e3;
    vy[i] = w.vy()[i] * 1e3;
    rot[i] = w.theta()[i] * 180.0 / std::numbers::pi;
  }
  write_csv(stem + ".csv",
            {"id", "x_mm", "y_mm", "r_mm", "marker_layer", "vx_mm_s", "vy_mm_s", "rotation_deg",
             "kn_N_m", "sigma_xx_kPa", "sigma_yy_kPa", "sigma_xy_kPa"},
            {id, x, y, r, tag, vx, vy, rot, w.kn(), st.xx_kPa, st.yy_kPa, st.xy_kPa});
  VtkPolyData p = particles_to_vtk(w);
  p.add_point_data("sigma_xx_kPa", std::span<const double>(st.xx_kPa));
  p.add_point_data("sigma_yy_kPa", std::span<const double>(st.yy_kPa));
  p.add_point_data("sigma_xy_kPa", std::span<const double>(st.xy_kPa));
  write_vtp(stem + ".vtp", p);
  write_vtp(stem + "_walls.vtp", walls_to_vtk(w.walls()));
}

void draw_bed(const std::string& stem, const World& w, const std::string& title,
              std::vector<double> x_range_mm) {
  const std::size_t n = w.size();
  plot::DiskLayer d;
  d.x.resize(n), d.y.resize(n), d.r.resize(n), d.category.resize(n);
  double xmin = 1e300, xmax = -1e300, ymax = 0;
  for (std::size_t i = 0; i < n; ++i) {
    d.x[i] = w.x()[i] * 1e3;
    d.y[i] = w.y()[i] * 1e3;
    d.r[i] = w.radius()[i] * 1e3;
    d.category[i] = w.tag()[i] > 0 ? w.tag()[i] : -1;
    xmin = std::min(xmin, d.x[i] - d.r[i]);
    xmax = std::max(xmax, d.x[i] + d.r[i]);
    ymax = std::max(ymax, d.y[i] + d.r[i]);
  }
  if (x_range_mm.size() == 2) xmin = x_range_mm[0], xmax = x_range_mm[1];
  const double aspect = (ymax + 10) / std::max(1.0, xmax - xmin);
  plot::Figure fig(900, std::max(200.0, 900 * aspect + 80));
  plot::Axes& ax = fig.axes();
  ax.title(title).xlabel("x (mm)").ylabel("y (mm)").equal_aspect().grid(false);
  ax.xlim(xmin, xmax).ylim(-5, ymax + 5);
  ax.disks(std::move(d));
  for (const Wall& wl : w.walls()) {
    const double xs[2] = {wl.ax * 1e3, wl.bx * 1e3}, ys[2] = {wl.ay * 1e3, wl.by * 1e3};
    plot::Style s;
    s.color = plot::Color::gray(0.2);
    s.width = 2.0;
    ax.line(xs, ys, s);
  }
  plot::save(fig, stem);
}

void write_generate_outputs(const ExperimentConfig& c, const std::string& dir, const World& w,
                            const GenerateResult& r) {
  write_particles(dir + "/particles", w);
  draw_bed(dir + "/bed", w, "Generated bed (" + std::to_string(r.disks) + " disks), marker layers");
  Json j = Json::object();
  j.set("stage", "generate");
  j.set("disks", r.disks);
  j.set("paper_disks", 28759);
  j.set("solid_fraction", r.solid_fraction);
  j.set("paper_solid_fraction", 0.846);
  j.set("unit_weight_1g_kN_m3", r.unit_weight_kN_m3);
  j.set("paper_unit_weight_kN_m3", 15.35);
  j.set("bed_height_mm", r.height_m * 1e3);
  j.set("coordination", r.coordination);
  j.set("steps", r.steps);
  // where the steps go: the deposit's fall, its settling, the trimmed bed's settling
  if (r.steps_to_landing >= 0) j.set("steps_falling", r.steps_to_landing);
  j.set("steps_settling_deposit", r.steps_deposit - std::max(0L, r.steps_to_landing));
  j.set("steps_settling_trimmed", r.steps_trimmed);
  j.set("wall_time_s", r.seconds);
  j.set("threads", c.threads);
  j.set("seed", static_cast<long>(c.specimen.seed));
  j.set("specimen", "specimen.scarp");
  write_file_atomic(dir + "/summary.json", j.dump() + "\n");
}

}  // namespace scarp
