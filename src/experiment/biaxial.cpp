#include "experiment/biaxial.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "analysis/bulk.h"
#include "analysis/stress.h"
#include "config/experiment_toml.h"
#include "engine/contact_law.h"
#include "engine/errors.h"
#include "engine/stiffness.h"
#include "engine/world.h"
#include "experiment/bed.h"
#include "experiment/done.h"
#include "experiment/generate.h"
#include "experiment/specimen.h"
#include "io/csv.h"
#include "io/progress.h"
#include "output/json.h"
#include "output/plot.h"
#include "output/vtk.h"

// ----- records (io/record.h) -----
template <>
struct scarp::record::Fields<scarp::BiaxialSample> {
  static constexpr const char* name = "biaxial-sample";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("axial_strain", r.axial_strain);
    f("lateral_strain", r.lateral_strain);
    f("sigma1_Pa", r.sigma1_Pa);
    f("sigma3_Pa", r.sigma3_Pa);
    f("sigma1_particles_Pa", r.sigma1_particles_Pa);
    f("sigma3_particles_Pa", r.sigma3_particles_Pa);
    f("time_s", r.time_s);
    f("step", r.step);
  }
};

namespace scarp {
namespace {
// A test's progress (its checkpoint holds this, then the World).
struct BiaxialProgress {
  int phase = 1;                    // 1: isotropic consolidation, 2: shearing
  long start_step = 0;              // the world's step when the test began
  long shear_step = 0;              // ... and when shearing began
  double width0_m = 0, height0_m = 0;
  double solid_fraction = 0;
  double next_record = 0;           // the axial strain of the next curve point
  double best_friction_deg = -1;    // the largest mobilised friction angle so far
  double servo_left = 0, servo_right = 0;  // the side plates' integral speeds (Servo), m/s
  std::vector<double> theta0;       // each disk's rotation when shearing began
  std::vector<BiaxialSample> curve;
};
}  // namespace
}  // namespace scarp

template <>
struct scarp::record::Fields<scarp::BiaxialProgress> {
  static constexpr const char* name = "biaxial-progress";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("phase", r.phase);
    f("start_step", r.start_step);
    f("shear_step", r.shear_step);
    f("width0_m", r.width0_m);
    f("height0_m", r.height0_m);
    f("solid_fraction", r.solid_fraction);
    f("next_record", r.next_record);
    f("best_friction_deg", r.best_friction_deg);
    f("servo_left", r.servo_left);
    f("servo_right", r.servo_right);
    f("theta0", r.theta0);
    f("curve", r.curve);
  }
};

template <>
struct scarp::record::Fields<scarp::BiaxialTestResult> {
  static constexpr const char* name = "biaxial-test-result";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("confining_Pa", r.confining_Pa);
    f("disks", r.disks);
    f("kn_N_m", r.kn_N_m);
    f("solid_fraction_start", r.solid_fraction_start);
    f("width_m", r.width_m);
    f("height_m", r.height_m);
    f("strain_rate_1_s", r.strain_rate_1_s);
    f("steps_consolidate", r.steps_consolidate);
    f("steps_shear", r.steps_shear);
    f("seconds", r.seconds);
    f("peak_friction_deg", r.peak_friction_deg);
    f("peak_axial_strain", r.peak_axial_strain);
    f("peak_sigma1_Pa", r.peak_sigma1_Pa);
    f("peak_sigma3_Pa", r.peak_sigma3_Pa);
    f("critical_friction_deg", r.critical_friction_deg);
    f("critical_sigma1_Pa", r.critical_sigma1_Pa);
    f("critical_sigma3_Pa", r.critical_sigma3_Pa);
    f("dilation_deg_at_peak", r.dilation_deg_at_peak);
    f("dvol_daxial_at_peak", r.dvol_daxial_at_peak);
    f("E50_Pa", r.E50_Pa);
    f("poisson", r.poisson);
    f("peak_friction_particles_deg", r.peak_friction_particles_deg);
    f("max_stress_difference", r.max_stress_difference);
    f("max_confining_error", r.max_confining_error);
    f("missing", r.missing);
    f("curve", r.curve);
  }
};

namespace scarp {
namespace {

constexpr const char* kStage = "biaxial-test";
// the four plates' groups (the generate box's walls 0, 1, 2, 3 become them; wall 4 is parked)
constexpr int kBottom = 20, kTop = 21, kRight = 22, kLeft = 23;
constexpr std::size_t kBottomWall = 0, kTopWall = 1, kRightWall = 2, kLeftWall = 3, kSpareWall = 4;
constexpr long kServoEvery = 1;    // steps between plate velocity updates (PFC: every step)
constexpr long kCheckEvery = 200;  // steps between equilibrium checks and checkpoints
constexpr double kServoGain = 0.5; // fraction of a plate's force error corrected per update
constexpr double kServoIntegral = 0.01;  // the integral part's rate, per update

double mean_diameter(const SpecimenConfig& sp) {
  double d = 0, w = 0;
  for (std::size_t k = 0; k < sp.radii_m.size() && k < sp.count_fractions.size(); ++k)
    d += 2.0 * sp.radii_m[k] * sp.count_fractions[k], w += sp.count_fractions[k];
  return w > 0.0 ? d / w : 2.0 * sp.radii_m.front();
}

// The specimen's sides: the plates' lines.
struct Box {
  double x_l, x_r, y_b, y_t;
  double width() const { return x_r - x_l; }
  double height() const { return y_t - y_b; }
};
Box box_of(const World& w) {
  const auto& W = w.walls();
  return {W[kLeftWall].ax, W[kRightWall].ax, W[kBottomWall].ay, W[kTopWall].ay};
}

// The generate box's walls become the four plates, each one-sided (the disks on its inner
// side) and long enough for the specimen's change of shape.
void make_plates(World& w, const Box& b, const ContactConfig& k) {
  if (w.walls().size() != 5)
    throw RunError(fmt::format("biaxial: the specimen has {} walls, not the generate box's 5",
                               w.walls().size()));
  const double W = b.width(), H = b.height();
  auto plate = [&](std::size_t idx, double ax, double ay, double bx, double by, int group, int label) {
    Wall wl;
    wl.ax = ax, wl.ay = ay, wl.bx = bx, wl.by = by;
    wl.kn = k.wall_kn_N_m, wl.ks = k.wall_ks_N_m, wl.mu = k.wall_friction, wl.mu_r = k.wall_rolling_friction;
    wl.group = group;
    wl.label = label;
    wl.side = 1;  // the disks on the left of a -> b
    w.set_wall(idx, wl);
  };
  plate(kBottomWall, b.x_l - W, b.y_b, b.x_r + W, b.y_b, kBottom, 1);
  plate(kTopWall, b.x_r + W, b.y_t, b.x_l - W, b.y_t, kTop, 2);
  plate(kRightWall, b.x_r, b.y_b - H, b.x_r, b.y_t + H, kRight, 3);
  plate(kLeftWall, b.x_l, b.y_t + H, b.x_l, b.y_b - H, kLeft, 4);
  Wall spare;  // far from everything, touching nothing
  spare.ax = b.x_r + 100.0, spare.ay = b.y_b - 100.0, spare.bx = spare.ax + W, spare.by = spare.ay;
  spare.label = 5;
  w.set_wall(kSpareWall, spare);
  for (const int g : {kBottom, kTop, kRight, kLeft}) w.set_group_velocity(g, 0.0, 0.0);
}

// A plate's normal stress on the specimen, Pa (compression positive): the disks' force on it
// over the side it bounds.
double plate_stress(const World& w, int group, const Box& b) {
  double fx = 0, fy = 0;
  w.group_reaction(group, fx, fy);
  switch (group) {
    case kBottom: return -fy / b.width();
    case kTop: return fy / b.width();
    case kRight: return fx / b.height();
    default: return -fx / b.height();
  }
}

// Plate servo (PFC's): the speed that corrects a fraction of the force error by the next
// update, from the contact stiffness and the number of disks along the plate; inward > 0.
// While the specimen shears, the side plates must follow its dilation at a speed that grows
// with its width: a proportional servo lags it by an error in proportion (15-25 % of sigma3
// at the default size), so there an integral part (*integral, kept in the progress record)
// learns that speed and the proportional part corrects about it.
struct Servo {
  double target_Pa, kn, d, vmax;
  void update(World& w, int group, const Box& b, double* integral = nullptr) const {
    const double L = (group == kBottom || group == kTop) ? b.width() : b.height();
    const double contacts = std::max(1.0, L / d);
    const double err_N = (target_Pa - plate_stress(w, group, b)) * L;
    double v = kServoGain * err_N / (kn * contacts * w.dt() * static_cast<double>(kServoEvery));
    if (integral) {
      *integral = std::clamp(*integral + kServoIntegral * v, -vmax, vmax);
      v += *integral;
    }
    v = std::clamp(v, -vmax, vmax);
    switch (group) {
      case kBottom: w.set_group_velocity(group, 0.0, v); break;
      case kTop: w.set_group_velocity(group, 0.0, -v); break;
      case kRight: w.set_group_velocity(group, -v, 0.0); break;
      default: w.set_group_velocity(group, v, 0.0); break;
    }
  }
};

BiaxialSample sample(const World& w, const BiaxialProgress& p, const Box& b) {
  BiaxialSample s;
  s.axial_strain = (p.height0_m - b.height()) / p.height0_m;
  s.lateral_strain = (p.width0_m - b.width()) / p.width0_m;
  s.sigma1_Pa = 0.5 * (plate_stress(w, kTop, b) + plate_stress(w, kBottom, b));
  s.sigma3_Pa = 0.5 * (plate_stress(w, kLeft, b) + plate_stress(w, kRight, b));
  // The Love-Weber average over the specimen: every contact, the plates' included.  A plate
  // contact's point sits mid-overlap, just beyond the plate's line, so the region reaches a
  // little past the lines (no other contact point is there) and the sum is taken over the
  // specimen's own area.
  const std::vector<ContactRecord> cs = w.contacts();
  const double m = 0.5 * *std::min_element(w.radius().begin(), w.radius().end());
  const analysis::Rect region{b.x_l - m, b.x_r + m, b.y_b - m, b.y_t + m};
  const analysis::StressTensor t = analysis::contact_stress(cs, region);
  const double scale = region.area_m2() / (b.width() * b.height());
  s.sigma1_particles_Pa = t.yy_Pa * scale;
  s.sigma3_particles_Pa = t.xx_Pa * scale;
  s.time_s = w.time();
  s.step = w.step_count();
  return s;
}

double specimen_solid_fraction(const World& w, const Box& b) {
  return analysis::solid_fraction(w.x(), w.y(), w.radius(), analysis::Rect{b.x_l, b.x_r, b.y_b, b.y_t});
}

// Steps to the next absolute multiple of n.
void step_to_multiple(World& w, long n) { w.step(n - w.step_count() % n); }

// The test's world at its start: the specimen without gravity, the plates, the stiffness.
World start_test(const ExperimentConfig& c, const GenerateResult& g, double sigma3_Pa,
                 double& kn, BiaxialProgress& p) {
  World w = load_specimen(g.specimen_path);
  w.set_threads(c.threads);
  w.set_g_level(0.0);
  const double half_width = 0.5 * c.biaxial.width_disks * mean_diameter(c.specimen);
  Box b{-half_width, half_width, 0.0, 0.0};
  for (std::size_t i = 0; i < w.size(); ++i) b.y_t = std::max(b.y_t, w.y()[i] + w.radius()[i]);
  make_plates(w, b, c.contact);
  // Eq. 13 at the depth where the 1 g overburden of the generated bed is sigma3
  const DepthStiffness law = depth_stiffness_from(c.contact);
  const double depth = std::max(law.depth_floor, sigma3_Pa / (g.unit_weight_kN_m3 * 1e3));
  kn = law.stress_dependent ? depth_kn(law, depth, 1.0) : law.kn0;
  for (std::size_t i = 0; i < w.size(); ++i) w.set_ball_stiffness(i, kn, kn / law.kn_over_ks);
  p.start_step = w.step_count();
  return w;
}

void consolidate_isotropically(World& w, const ExperimentConfig& c, const Servo& sv,
                               BiaxialProgress& p, Checkpointer& ckpt, const StageContext& ctx,
                               const std::string& label) {
  auto payload = [&] { return checkpoint_payload(p, w); };
  if (ctx.progress) ctx.progress->begin("biaxial " + label + ": isotropic consolidation", w.step_count());
  const double tol = c.biaxial.servo_tolerance;
  for (;;) {
    step_to_multiple(w, kServoEvery);
    const Box b = box_of(w);
    for (const int g : {kBottom, kTop, kRight, kLeft}) sv.update(w, g, b);
    if (w.step_count() % kCheckEvery != 0) continue;
    ckpt.maybe(payload, w.step_count());
    const double ratio = w.diagnostics().unbalanced_ratio;
    if (ctx.progress) ctx.progress->ratio(w.step_count(), ratio, c.specimen.settle_ratio);
    bool held = true;
    for (const int g : {kBottom, kTop, kRight, kLeft})
      held = held && std::fabs(plate_stress(w, g, b) - sv.target_Pa) <= tol * sv.target_Pa;
    if (held && ratio < c.specimen.settle_ratio) break;
    if (w.step_count() - p.start_step > c.specimen.settle_max_steps)
      throw RunError(fmt::format("biaxial {}: isotropic consolidation did not reach equilibrium in "
                                 "{} steps (specimen.settle_max_steps)",
                                 label, c.specimen.settle_max_steps));
  }
  if (ctx.progress) ctx.progress->end();
  for (const int g : {kBottom, kTop, kRight, kLeft}) w.set_group_velocity(g, 0.0, 0.0);
  const Box b = box_of(w);
  p.phase = 2;
  p.shear_step = w.step_count();
  p.width0_m = b.width();
  p.height0_m = b.height();
  p.solid_fraction = specimen_solid_fraction(w, b);
  p.theta0 = w.theta();
  p.next_record = 0.0;
  p.curve.push_back(sample(w, p, b));
  p.next_record = c.biaxial.record_every;
  ckpt.maybe(payload, w.step_count(), true);
}

void shear(World& w, const ExperimentConfig& c, const Servo& sv, double rate, BiaxialProgress& p,
           Checkpointer& ckpt, const StageContext& ctx, const std::string& label) {
  auto payload = [&] { return checkpoint_payload(p, w); };
  const double v = 0.5 * rate * p.height0_m;  // each plate
  w.set_group_velocity(kTop, 0.0, -v);
  w.set_group_velocity(kBottom, 0.0, v);
  const double end = c.biaxial.axial_strain_end;
  if (ctx.progress) ctx.progress->begin("biaxial " + label + ": shearing", w.step_count(), 0.0);
  for (;;) {
    step_to_multiple(w, kServoEvery);
    const Box b = box_of(w);
    sv.update(w, kLeft, b, &p.servo_left);
    sv.update(w, kRight, b, &p.servo_right);
    const double e1 = (p.height0_m - b.height()) / p.height0_m;
    if (e1 >= p.next_record || e1 >= end) {
      p.curve.push_back(sample(w, p, b));
      const BiaxialSample& s = p.curve.back();
      const double phi = analysis::mobilised_friction_deg(s.sigma1_Pa, s.sigma3_Pa);
      if (phi > p.best_friction_deg) {
        p.best_friction_deg = phi;
        SpecimenInfo info;
        info.stage = "biaxial-peak";
        save_specimen(ctx.dir + "/peak.scarp", w, info);
      }
      while (p.next_record <= e1) p.next_record += c.biaxial.record_every;
      if (ctx.progress)
        ctx.progress->update(w.step_count(), std::min(1.0, e1 / end),
                             fmt::format("axial strain {:.2f} %, friction {:.1f}°", 100.0 * e1, phi));
    }
    if (e1 >= end) break;
    if (w.step_count() % kCheckEvery == 0) ckpt.maybe(payload, w.step_count());
  }
  if (ctx.progress) ctx.progress->end();
  for (const int g : {kBottom, kTop, kRight, kLeft}) w.set_group_velocity(g, 0.0, 0.0);
}

BiaxialTestResult test_result(const BiaxialProgress& p, double sigma3_Pa, double kn, double rate,
                              long disks) {
  BiaxialTestResult r;
  r.confining_Pa = sigma3_Pa;
  r.disks = disks;
  r.kn_N_m = kn;
  r.solid_fraction_start = p.solid_fraction;
  r.width_m = p.width0_m;
  r.height_m = p.height0_m;
  r.strain_rate_1_s = rate;
  r.steps_consolidate = p.shear_step - p.start_step;
  r.steps_shear = p.curve.empty() ? 0 : p.curve.back().step - p.shear_step;
  r.curve = p.curve;
  std::vector<analysis::BiaxialPoint> walls, particles;
  for (const BiaxialSample& s : p.curve) {
    walls.push_back({s.axial_strain, s.lateral_strain, s.sigma1_Pa, s.sigma3_Pa});
    particles.push_back({s.axial_strain, s.lateral_strain, s.sigma1_particles_Pa, s.sigma3_particles_Pa});
    r.max_stress_difference = std::max({r.max_stress_difference,
                                        std::fabs(s.sigma1_Pa - s.sigma1_particles_Pa) / sigma3_Pa,
                                        std::fabs(s.sigma3_Pa - s.sigma3_particles_Pa) / sigma3_Pa});
    r.max_confining_error = std::max(r.max_confining_error, std::fabs(s.sigma3_Pa - sigma3_Pa) / sigma3_Pa);
  }
  const analysis::BiaxialStrength st = analysis::biaxial_strength(walls, 0.05, 0.01);
  r.peak_friction_deg = st.peak_friction_deg;
  r.peak_axial_strain = st.peak_axial_strain;
  r.peak_sigma1_Pa = st.peak_sigma1_Pa;
  r.peak_sigma3_Pa = st.peak_sigma3_Pa;
  r.critical_friction_deg = st.critical_friction_deg;
  r.critical_sigma1_Pa = st.critical_sigma1_Pa;
  r.critical_sigma3_Pa = st.critical_sigma3_Pa;
  r.dilation_deg_at_peak = st.dilation_deg_at_peak;
  r.dvol_daxial_at_peak = st.dvol_daxial_at_peak;
  r.E50_Pa = st.E50_Pa;
  r.poisson = st.poisson;
  r.missing = st.missing;
  r.peak_friction_particles_deg = analysis::biaxial_strength(particles, 0.05, 0.01).peak_friction_deg;
  return r;
}

// ----- outputs -----

void write_curve_csv(const std::string& path, const BiaxialTestResult& r) {
  std::vector<std::vector<double>> cols(10);
  for (const BiaxialSample& s : r.curve) {
    cols[0].push_back(s.axial_strain);
    cols[1].push_back(s.lateral_strain);
    cols[2].push_back(s.axial_strain + s.lateral_strain);
    cols[3].push_back(s.sigma1_Pa * 1e-3);
    cols[4].push_back(s.sigma3_Pa * 1e-3);
    cols[5].push_back((s.sigma1_Pa - s.sigma3_Pa) * 1e-3);
    cols[6].push_back(analysis::mobilised_friction_deg(s.sigma1_Pa, s.sigma3_Pa));
    cols[7].push_back(s.sigma1_particles_Pa * 1e-3);
    cols[8].push_back(s.sigma3_particles_Pa * 1e-3);
    cols[9].push_back(s.time_s);
  }
  write_csv(path,
            {"axial_strain", "lateral_strain", "volumetric_strain", "sigma1_kPa", "sigma3_kPa",
             "deviator_kPa", "mobilised_friction_deg", "sigma1_particles_kPa",
             "sigma3_particles_kPa", "time_s"},
            cols);
}

Json test_json(const BiaxialTestResult& r) {
  Json j = Json::object();
  j.set("confining_kPa", r.confining_Pa * 1e-3).set("disks", r.disks).set("kn_N_m", r.kn_N_m);
  j.set("solid_fraction_start", r.solid_fraction_start);
  j.set("width_mm", r.width_m * 1e3).set("height_mm", r.height_m * 1e3);
  j.set("strain_rate_1_s", r.strain_rate_1_s);
  j.set("steps_consolidate", r.steps_consolidate).set("steps_shear", r.steps_shear);
  j.set("peak_friction_deg", r.peak_friction_deg).set("peak_axial_strain", r.peak_axial_strain);
  j.set("peak_sigma1_kPa", r.peak_sigma1_Pa * 1e-3).set("peak_sigma3_kPa", r.peak_sigma3_Pa * 1e-3);
  j.set("critical_friction_deg", r.critical_friction_deg);
  j.set("critical_sigma1_kPa", r.critical_sigma1_Pa * 1e-3).set("critical_sigma3_kPa", r.critical_sigma3_Pa * 1e-3);
  j.set("dilation_deg_at_peak", r.dilation_deg_at_peak).set("dvol_daxial_at_peak", r.dvol_daxial_at_peak);
  j.set("E50_kPa", r.E50_Pa * 1e-3).set("poisson", r.poisson);
  j.set("peak_friction_particles_deg", r.peak_friction_particles_deg);
  j.set("max_plate_particle_difference_over_sigma3", r.max_stress_difference);
  j.set("max_confining_error_over_sigma3", r.max_confining_error);
  j.set("missing", Json::array(r.missing));
  j.set("seconds", r.seconds);
  return j;
}

// The specimen coloured by each disk's rotation since shearing began.
void draw_rotation(const std::string& stem, const World& w, const std::vector<double>& theta0,
                   const std::string& title) {
  plot::Figure fig(360, 0);
  auto& ax = fig.axes();
  std::vector<double> x, y, r, rot;
  for (std::size_t i = 0; i < w.size(); ++i) {
    x.push_back(w.x()[i] * 1e3), y.push_back(w.y()[i] * 1e3), r.push_back(w.radius()[i] * 1e3);
    rot.push_back((w.theta()[i] - (i < theta0.size() ? theta0[i] : 0.0)) * 180.0 / std::numbers::pi);
  }
  // the colour range: the 98th percentile of |rotation| (a few disks spin far more than the
  // band's and would wash the band out)
  std::vector<double> mag;
  for (const double v : rot) mag.push_back(std::fabs(v));
  std::sort(mag.begin(), mag.end());
  const double top = mag.empty() ? 1.0 : std::max(1.0, mag[static_cast<std::size_t>(0.98 * static_cast<double>(mag.size() - 1))]);
  ax.title(title).xlabel("x (mm)").ylabel("y (mm)").equal_aspect().tight().grid(false);
  ax.disks({.x = x, .y = y, .r = r, .value = rot, .cmap = plot::Colormap::Diverging,
            .vmin = -top, .vmax = top, .colorbar_label = "rotation since shearing began (°)"});
  plot::save(fig, stem);
}

void write_test_outputs(const ExperimentConfig& c, const std::string& dir, const World& end,
                        const BiaxialProgress& p, const BiaxialTestResult& r, const std::string& label) {
  write_curve_csv(dir + "/curve.csv", r);
  write_json(dir + "/summary.json", test_json(r));
  std::vector<std::pair<std::string, const World*>> states = {{"end", &end}};
  World peak;
  if (std::filesystem::exists(dir + "/peak.scarp")) {
    peak = load_specimen(dir + "/peak.scarp");
    states.insert(states.begin(), {"peak", &peak});
  }
  for (const auto& [name, w] : states) {
    if (c.output.vtk) {
      VtkPolyData v = particles_to_vtk(*w);
      std::vector<double> rot(w->size());
      for (std::size_t i = 0; i < w->size(); ++i)
        rot[i] = (w->theta()[i] - (i < p.theta0.size() ? p.theta0[i] : 0.0)) * 180.0 / std::numbers::pi;
      v.add_point_data("rotation_since_shear_deg", rot);
      write_vtp(dir + "/particles_" + name + ".vtp", v);
      write_vtp(dir + "/walls_" + name + ".vtp", walls_to_vtk(w->walls()));
    }
    if (c.output.figures)
      draw_rotation(dir + "/specimen_" + name, *w, p.theta0,
                    fmt::format("σ3 = {} kPa, {} (axial strain {:.1f} %)", label, name,
                                100.0 * (name == "peak" ? r.peak_axial_strain : r.curve.back().axial_strain)));
  }
}

void write_stage_figures(const std::string& dir, const BiaxialResult& res) {
  plot::Figure fig(480, 0, 2, 1);
  fig.share_x();
  auto& top = fig.axes(0);
  auto& bot = fig.axes(1);
  top.title("Biaxial compression").ylabel("deviator σ1 − σ3 (kPa)");
  bot.xlabel("axial strain (%)").ylabel("volumetric strain (%, contraction > 0)");
  for (const BiaxialTestResult& t : res.tests) {
    std::vector<double> e, q, v;
    for (const BiaxialSample& s : t.curve) {
      e.push_back(100.0 * s.axial_strain);
      q.push_back((s.sigma1_Pa - s.sigma3_Pa) * 1e-3);
      v.push_back(100.0 * (s.axial_strain + s.lateral_strain));
    }
    const std::string lab = fmt::format("σ3 = {:g} kPa", t.confining_Pa * 1e-3);
    top.line(e, q, {.label = lab});
    bot.line(e, v, {.label = lab});
  }
  plot::save(fig, dir + "/stress_strain");

  plot::Figure m;
  auto& ax = m.axes();
  ax.title("Mohr circles at the peak, and the envelope").xlabel("σ (kPa)").ylabel("τ (kPa)").equal_aspect();
  double smax = 0;
  for (const BiaxialTestResult& t : res.tests) {
    const double c = 0.5 * (t.peak_sigma1_Pa + t.peak_sigma3_Pa) * 1e-3;
    const double rad = 0.5 * (t.peak_sigma1_Pa - t.peak_sigma3_Pa) * 1e-3;
    if (!std::isfinite(c) || !std::isfinite(rad)) continue;
    std::vector<double> x, y;
    for (int k = 0; k <= 90; ++k) {
      const double a = std::numbers::pi * k / 90.0;
      x.push_back(c + rad * std::cos(a)), y.push_back(rad * std::sin(a));
    }
    ax.line(x, y, {.label = fmt::format("σ3 = {:g} kPa", t.confining_Pa * 1e-3)});
    smax = std::max(smax, c + rad);
  }
  const analysis::MohrCoulomb& env = res.peak_envelope;
  if (std::isfinite(env.friction_deg) && smax > 0.0) {
    const double tp = std::tan(env.friction_deg * std::numbers::pi / 180.0);
    const std::vector<double> x = {0.0, smax}, y = {env.cohesion_Pa * 1e-3, env.cohesion_Pa * 1e-3 + tp * smax};
    ax.line(x, y, {.label = fmt::format("φ = {:.1f}°, c = {:.2f} kPa", env.friction_deg, env.cohesion_Pa * 1e-3),
                   .color = plot::Color::gray(0.2), .dash = plot::Dash::Dashed});
  }
  plot::save(m, dir + "/mohr");
}

Json stage_json(const BiaxialResult& r) {
  Json j = Json::object();
  j.set("specimen", r.specimen_path).set("disks", r.disks).set("solid_fraction", r.solid_fraction);
  for (const auto& [key, e] : {std::pair{"peak_envelope", &r.peak_envelope},
                               std::pair{"critical_envelope", &r.critical_envelope}}) {
    Json& x = j[key];
    x.set("friction_deg", e->friction_deg).set("cohesion_kPa", e->cohesion_Pa * 1e-3).set("tests", e->tests);
    if (!e->missing.empty()) x.set("missing", e->missing);
  }
  Json tests = Json::array();
  for (const BiaxialTestResult& t : r.tests) tests.push(test_json(t));
  j.set("tests", tests);
  j.set("seconds", r.seconds);
  return j;
}

// One test: resumed from its checkpoint, or reused when finished.
BiaxialTestResult run_test(const ExperimentConfig& c, const GenerateResult& g, double sigma3_Pa,
                           const StageContext& ctx, bool& reused) {
  const double t0 = wall_seconds();
  std::filesystem::create_directories(ctx.dir);
  ExperimentConfig one = c;
  one.biaxial.confining_kPa = {sigma3_Pa * 1e-3};
  const std::string fp = stage_fingerprint(one, Stage::Biaxial);
  const std::string label = fmt::format("{:g}", sigma3_Pa * 1e-3);
  std::string why;
  if (auto done = finished_result<BiaxialTestResult>(ctx.dir, kStage, fp, &why)) {
    ctx.event("biaxial", "sigma3 = " + label + " kPa: finished before, reused");
    reused = true;
    return *done;
  }
  if (!why.empty()) ctx.event("biaxial", "sigma3 = " + label + " kPa: rerun (" + why + ")");
  forget_stage_done(ctx.dir);
  const double rate = biaxial_strain_rate(c, sigma3_Pa);
  Checkpointer ckpt(ctx, "biaxial", "biaxial");
  BiaxialProgress p;
  double kn = 0;
  World w;
  if (auto payload = ckpt.load()) {
    p = resume_from<BiaxialProgress>(*payload, w, ctx.dir + "/biaxial.ckpt", kStage);
    w.set_threads(c.threads);
    kn = w.kn().empty() ? 0.0 : w.kn().front();
    ctx.event("biaxial", fmt::format("sigma3 = {} kPa: resumed at step {}, phase {}", label,
                                     w.step_count(), p.phase));
  } else {
    w = start_test(c, g, sigma3_Pa, kn, p);
    std::filesystem::remove(ctx.dir + "/peak.scarp");
  }
  const double d = mean_diameter(c.specimen);
  const Servo sv{sigma3_Pa, law::series(kn, c.contact.wall_kn_N_m), d,
                 4.0 * rate * c.biaxial.aspect_ratio * c.biaxial.width_disks * d};
  if (p.phase == 1) consolidate_isotropically(w, c, sv, p, ckpt, ctx, label);
  shear(w, c, sv, rate, p, ckpt, ctx, label);
  BiaxialTestResult r = test_result(p, sigma3_Pa, kn, rate, static_cast<long>(w.size()));
  r.seconds = wall_seconds() - t0;
  write_test_outputs(c, ctx.dir, w, p, r, label);
  write_stage_done(ctx.dir, kStage, fp, r);
  ckpt.remove();
  ctx.event("biaxial", fmt::format("sigma3 = {} kPa: peak friction {:.1f}° at {:.1f} %, critical "
                                   "{:.1f}°, dilation {:.1f}°",
                                   label, r.peak_friction_deg, 100.0 * r.peak_axial_strain,
                                   r.critical_friction_deg, r.dilation_deg_at_peak));
  return r;
}

}  // namespace

ExperimentConfig biaxial_specimen_config(const ExperimentConfig& c) {
  ExperimentConfig s = c;
  SpecimenConfig& sp = s.specimen;
  const double d = mean_diameter(c.specimen);
  const double W = c.biaxial.width_disks * d, H = c.biaxial.aspect_ratio * W;
  const double box = c.specimen.box_right_m - c.specimen.box_left_m;
  sp.box_left_m = -0.5 * W;
  sp.box_right_m = 0.5 * W;
  sp.height_m = H;
  sp.disks_per_layer = std::max(1, static_cast<int>(std::lround(c.specimen.disks_per_layer * W / box)));
  sp.layers = std::max(1, static_cast<int>(std::ceil(c.specimen.layers * H / c.specimen.height_m)));
  sp.marker_spacing_m = H;  // no marker layers inside
  s.fault.scan_x_min_m = sp.box_left_m;
  s.fault.scan_x_max_m = sp.box_right_m;
  return s;
}

double biaxial_strain_rate(const ExperimentConfig& c, double sigma3_Pa) {
  const double d = mean_diameter(c.specimen);
  return c.biaxial.max_inertial_number / (2.0 * d * std::sqrt(c.specimen.density_kg_m3 / sigma3_Pa));
}

std::string biaxial_test_dir_name(double sigma3_Pa) {
  return fmt::format("sigma3-{:g}kPa", sigma3_Pa * 1e-3);
}

std::optional<BiaxialResult> finished_biaxial(const ExperimentConfig& c, const std::string& dir) {
  BiaxialResult res;
  std::vector<double> p1, p3;
  for (const double s3_kPa : c.biaxial.confining_kPa) {
    ExperimentConfig one = c;
    one.biaxial.confining_kPa = {s3_kPa * 1e3 * 1e-3};  // as run_test makes it, bit for bit
    auto t = finished_result<BiaxialTestResult>(dir + "/" + biaxial_test_dir_name(s3_kPa * 1e3),
                                                kStage, stage_fingerprint(one, Stage::Biaxial));
    if (!t) return std::nullopt;
    res.tests.push_back(*t);
    p1.push_back(t->peak_sigma1_Pa), p3.push_back(t->peak_sigma3_Pa);
  }
  res.peak_envelope = analysis::mohr_coulomb_fit(p1, p3);
  res.tests_reused = static_cast<int>(res.tests.size());
  return res;
}

BiaxialResult run_biaxial(const ExperimentConfig& c, const StageContext& ctx) {
  const double t0 = wall_seconds();
  std::filesystem::create_directories(ctx.dir);
  // the specimen, made by the generate stage in the test's box
  const ExperimentConfig sc = biaxial_specimen_config(c);
  StageContext gctx = ctx;
  gctx.dir = ctx.dir + "/generate";
  std::string why;
  std::optional<GenerateResult> g = finished_generate(gctx.dir, stage_fingerprint(sc, Stage::Generate), &why);
  BiaxialResult res;
  res.specimen_reused = g.has_value();
  if (g) {
    ctx.event("biaxial", "specimen generated before, reused: " + g->specimen_path);
  } else {
    if (!why.empty()) ctx.event("biaxial", "specimen regenerated (" + why + ")");
    forget_stage_done(gctx.dir);
    g = run_generate(sc, gctx);
  }
  res.specimen_path = g->specimen_path;
  res.disks = g->disks;
  res.solid_fraction = g->solid_fraction;
  std::vector<double> p1, p3, c1, c3;
  for (const double s3_kPa : c.biaxial.confining_kPa) {
    StageContext tctx = ctx;
    tctx.dir = ctx.dir + "/" + biaxial_test_dir_name(s3_kPa * 1e3);
    bool reused = false;
    res.tests.push_back(run_test(c, *g, s3_kPa * 1e3, tctx, reused));
    res.tests_reused += reused;
    const BiaxialTestResult& t = res.tests.back();
    p1.push_back(t.peak_sigma1_Pa), p3.push_back(t.peak_sigma3_Pa);
    c1.push_back(t.critical_sigma1_Pa), c3.push_back(t.critical_sigma3_Pa);
  }
  res.peak_envelope = analysis::mohr_coulomb_fit(p1, p3);
  res.critical_envelope = analysis::mohr_coulomb_fit(c1, c3);
  res.seconds = wall_seconds() - t0;
  write_json(ctx.dir + "/summary.json", stage_json(res));
  if (c.output.figures) write_stage_figures(ctx.dir, res);
  return res;
}

}  // namespace scarp
