#include "experiment/fault.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "analysis/bulk.h"
#include "analysis/calibration.h"
#include "analysis/surface.h"
#include "config/experiment_toml.h"
#include "engine/contact_law.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "engine/guards.h"
#include "engine/stiffness.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "experiment/container.h"
#include "experiment/done.h"
#include "experiment/bed.h"
#include "experiment/layout.h"
#include "experiment/outputs.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/progress.h"
#include "io/record.h"
#include "io/run_log.h"
#include "output/json.h"
#include "output/vtk.h"

namespace scarp {

namespace fs = std::filesystem;

std::vector<CapturePlan> capture_plan(const FaultConfig& f) {
  std::vector<CapturePlan> p;
  if (f.profile_every_m > 0) {
    for (long k = 1;; ++k) {
      const double t = static_cast<double>(k) * f.profile_every_m;
      if (t > f.throw_m + 1e-9) break;
      p.push_back({t, false});
    }
  }
  for (double t : f.snapshot_throws_m) p.push_back({t, true});
  p.push_back({f.throw_m, false});
  std::stable_sort(p.begin(), p.end(), [](const CapturePlan& a, const CapturePlan& b) {
    return a.throw_m < b.throw_m;
  });
  std::vector<CapturePlan> out;
  for (const CapturePlan& c : p) {
    if (!out.empty() && std::fabs(out.back().throw_m - c.throw_m) <= 1e-9) {
      out.back().snapshot = out.back().snapshot || c.snapshot;
      // keep the rounder of the two values (a snapshot throw is given exactly)
      if (c.snapshot) out.back().throw_m = c.throw_m;
    } else {
      out.push_back(c);
    }
  }
  // the final state is always a snapshot
  if (!out.empty()) out.back().snapshot = true;
  return out;
}

SpeedChoice choose_fault_speed(const ExperimentConfig& c, const World& w, double g_level) {
  SpeedChoice s;
  const std::size_t n = w.size();
  double dsum = 0, dmin = 1e300, rho = 0;
  for (std::size_t i = 0; i < n; ++i) {
    dsum += 2.0 * w.radius()[i];
    dmin = std::min(dmin, 2.0 * w.radius()[i]);
    rho += w.density()[i];
  }
  if (n == 0) throw InputError("fault: the bed holds no disks");
  s.mean_diameter_m = dsum / static_cast<double>(n);
  rho /= static_cast<double>(n);
  s.band_width_m = kBandWidthDiameters * s.mean_diameter_m;
  const BedMeasure bm = measure_bed(
      w, central_window(c.specimen.box_left_m, c.specimen.box_right_m,
                        c.consolidation.central_fraction));
  const double phi = bm.solid_fraction > 0 ? bm.solid_fraction : 0.846;
  const double H = bm.surface_m > 0 ? bm.surface_m : c.specimen.height_m;
  const double K0 = analysis::k0_from_friction_angle(c.calibration.phi_deg);
  const double sigma_v = rho * phi * g_level * kStandardGravity * 0.5 * H;
  s.mean_stress_Pa = 0.5 * (1.0 + K0) * sigma_v;
  auto inertial = [&](double v) {
    return analysis::inertial_number(analysis::band_shear_rate_1_s(v, s.band_width_m),
                                     s.mean_diameter_m, rho, s.mean_stress_Pa);
  };
  if (c.fault.speed_m_s > 0) {
    s.automatic = false;
    s.speed_m_s = c.fault.speed_m_s;
    s.limit = "configured (fault.speed_m_s)";
  } else {
    // I is linear in v: the largest speed at the limit, rounded down to 2 significant digits
    const double v_i = c.fault.max_inertial_number / inertial(1.0);
    const double mag = std::pow(10.0, std::floor(std::log10(v_i)) - 1.0);
    double v = std::floor(v_i / mag * (1.0 + 1e-12)) * mag;
    s.limit = "inertial number";
    if (v > kMaxAutoSpeed) v = kMaxAutoSpeed, s.limit = "speed cap " + g_label(kMaxAutoSpeed) + " m/s";
    World probe = w;  // dt() may refresh the time step: do it on a copy (the bed stays untouched)
    const double dt = probe.dt();
    const double v_step = kMaxStepFraction * dmin / dt;
    if (v > v_step) v = v_step, s.limit = "block motion per step";
    s.speed_m_s = v;
  }
  s.shear_rate_1_s = analysis::band_shear_rate_1_s(s.speed_m_s, s.band_width_m);
  s.inertial_number = inertial(s.speed_m_s);
  return s;
}

analysis::ScanOptions scan_options(const World& w) {
  analysis::ScanOptions o;
  for (double r : w.radius()) o.probe_radius_m = std::max(o.probe_radius_m, r);
  o.probe_radius_m *= kScanProbeRadii;
  return o;
}

std::string find_fault_bed(const std::string& root, double g) {
  const std::string cons = layout::consolidated_specimen(root, g);
  if (fs::exists(cons)) return cons;
  const std::string gen = layout::generated_specimen(root);
  if (fs::exists(gen)) return gen;
  throw InputError("fault: no bed in " + root + " (neither " + cons + " nor " + gen +
                   "); run scarp generate (and scarp consolidate) first, or pass --specimen");
}

namespace {

std::string num(double v) { return fmt::format("{}", v); }

// The stiffness law while the block moves at N g: Eq. 13 as calibrated, or scaled so that
// kappa at mid-depth is Eq. 13's at fault.kappa_as_at_g.
double fault_stiffness_scale(const ExperimentConfig& c, double N) {
  if (c.fault.kappa_as_at_g <= 0) return 1.0;
  return kappa_holding_scale(depth_stiffness_from(c.contact), 0.5 * c.specimen.height_m,
                             c.fault.kappa_as_at_g, N);
}
DepthStiffness fault_stiffness(const ExperimentConfig& c, double N) {
  DepthStiffness law = depth_stiffness_from(c.contact);
  law.kn0 *= fault_stiffness_scale(c, N);
  return law;
}
// The local damping of every disk while the block moves.
double fault_damping(const ExperimentConfig& c) {
  return c.fault.local_damping >= 0 ? c.fault.local_damping : c.contact.local_damping;
}
// The friction of every wall while the block moves.
double fault_wall_friction(const ExperimentConfig& c) {
  return c.fault.wall_friction >= 0 ? c.fault.wall_friction : c.contact.wall_friction;
}

// The stage's progress, saved in the checkpoint in front of the World state.
struct FaultProgress {
  int phase = 1;          // 1: bringing the bed to N g; 2: faulting
  double from_g = 1;      // the g-level of the bed it started from
  std::size_t level = 0;  // phase 1: index of the g-level being settled
  bool started = false;   // faulting has started (initial.scarp written, speed chosen)
  long check_every = 0;   // steps between checks
  long steps_settle = 0;  // (counted from bed_step: a resumed level's steps are all counted)
  long bed_step = 0;      // the world's step count when the bed was loaded
  long start_step = 0;    // the step faulting started at
  double start_time = 0;  // the world's time then
  SpeedChoice speed;
  std::vector<FaultCapture> captures;  // done so far
};

}  // namespace
}  // namespace scarp

// The fault stage's records (io/record.h): the checkpoint's progress and the done-manifest's
// result, each described once.
template <>
struct scarp::record::Fields<scarp::SpeedChoice> {
  static constexpr const char* name = "fault-speed";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("speed_m_s", r.speed_m_s);
    f("inertial_number", r.inertial_number);
    f("mean_stress_Pa", r.mean_stress_Pa);
    f("shear_rate_1_s", r.shear_rate_1_s);
    f("mean_diameter_m", r.mean_diameter_m);
    f("band_width_m", r.band_width_m);
    f("automatic", r.automatic);
    f("limit", r.limit);
  }
};
template <>
struct scarp::record::Fields<scarp::FaultCapture> {
  static constexpr const char* name = "fault-capture";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("target_m", r.target_m);
    f("throw_m", r.throw_m);
    f("step", r.step);
    f("snapshot", r.snapshot);
    f("fx_N_per_m", r.fx_N_per_m);
    f("fy_N_per_m", r.fy_N_per_m);
    f("dy_m", r.dy_m);
  }
};
template <>
struct scarp::record::Fields<scarp::FaultProgress> {
  static constexpr const char* name = "fault-progress";
  static constexpr int version = 3;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("phase", r.phase);
    f("from_g", r.from_g);
    f("level", r.level);
    f("started", r.started);
    f("check_every", r.check_every);
    f("steps_settle", r.steps_settle);
    f("bed_step", r.bed_step);
    f("start_step", r.start_step);
    f("start_time", r.start_time);
    f("speed", r.speed);
    f("captures", r.captures);
  }
};
// What a finished run leaves: everything but where it is (dir) and how this call went
// (skipped, resumed); the fingerprint is the manifest's.
template <>
struct scarp::record::Fields<scarp::FaultResult> {
  static constexpr const char* name = "fault-result";
  static constexpr int version = 2;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("g_level", r.g_level);
    f("bed", r.bed);
    f("dip_deg", r.dip_deg);
    f("sense", r.sense);
    f("final_throw_m", r.final_throw_m);
    f("block_dx_m", r.block_dx_m);
    f("block_dy_m", r.block_dy_m);
    f("disks", r.disks);
    f("steps_settle", r.steps_settle);
    f("steps_fault", r.steps_fault);
    f("start_step", r.start_step);
    f("end_step", r.end_step);
    f("simulated_time_s", r.simulated_time_s);
    f("seconds", r.seconds);
    f("check_every", r.check_every);
    f("state_hash", r.state_hash);
    f("speed", r.speed);
    f("scan_x_m", r.scan_x_m);
    f("captures", r.captures);
  }
};

namespace scarp {
namespace {

constexpr const char* kStage = "fault";

double current_throw(const World& w, double uy) {
  double dx = 0, dy = 0;
  w.group_displacement(kBlockGroup, dx, dy);
  return uy >= 0 ? dy : -dy;
}

// Marker disks of the world with their initial position (matched by id).
void write_markers(const std::string& path, const World& w0, const World& w) {
  std::map<long, std::size_t> idx0;
  for (std::size_t i = 0; i < w0.size(); ++i) idx0[w0.id()[i]] = i;
  std::vector<double> id, tag, x0, y0, x, y, r;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const auto it = idx0.find(w.id()[i]);
    if (it == idx0.end()) continue;
    const int t = w0.tag()[it->second];
    if (t <= 0) continue;
    id.push_back(static_cast<double>(w.id()[i]));
    tag.push_back(t);
    x0.push_back(w0.x()[it->second] * 1e3);
    y0.push_back(w0.y()[it->second] * 1e3);
    x.push_back(w.x()[i] * 1e3);
    y.push_back(w.y()[i] * 1e3);
    r.push_back(w.radius()[i] * 1e3);
  }
  write_csv(path, {"id", "marker_layer", "x0_mm", "y0_mm", "x_mm", "y_mm", "r_mm"},
            {id, tag, x0, y0, x, y, r});
}

void write_fault_summary(const ExperimentConfig& c, const FaultResult& r) {
  Json j = Json::object();
  j.set("stage", "fault");
  j.set("g_level", r.g_level);
  j.set("bed", r.bed);
  j.set("dip_deg", r.dip_deg);
  j.set("sense", r.sense);
  j.set("target_throw_mm", c.fault.throw_m * 1e3);
  j.set("final_throw_mm", r.final_throw_m * 1e3);
  j.set("final_throw_ratio_percent", 100.0 * r.final_throw_m / c.specimen.height_m);
  j["block_displacement_mm"].set("x", r.block_dx_m * 1e3).set("y", r.block_dy_m * 1e3);
  Json& sp = j["speed"];
  sp.set("speed_m_s", r.speed.speed_m_s);
  sp.set("automatic", r.speed.automatic);
  sp.set("limited_by", r.speed.limit);
  sp.set("inertial_number", r.speed.inertial_number);
  sp.set("max_inertial_number", c.fault.max_inertial_number);
  sp.set("mean_stress_mid_depth_kPa", r.speed.mean_stress_Pa * 1e-3);
  sp.set("shear_rate_1_s", r.speed.shear_rate_1_s);
  sp.set("mean_diameter_mm", r.speed.mean_diameter_m * 1e3);
  sp.set("band_width_mm", r.speed.band_width_m * 1e3);
  {  // kappa at mid-depth: the fault run's stiffness of two disks there, in series, over p
    const double kn_ball = depth_kn(fault_stiffness(c, r.g_level), 0.5 * c.specimen.height_m, r.g_level);
    j.set("kappa_mid_depth",
          analysis::dimensionless_stiffness(law::series(kn_ball, kn_ball), r.speed.mean_stress_Pa));
    j.set("stiffness_scale", fault_stiffness_scale(c, r.g_level));
    j.set("local_damping", fault_damping(c));
    j.set("wall_friction", fault_wall_friction(c));
  }
  j.set("disks", r.disks);
  j.set("steps_settle", r.steps_settle);
  j.set("steps_fault", r.steps_fault);
  j.set("start_step", r.start_step);
  j.set("end_step", r.end_step);
  j.set("check_every_steps", r.check_every);
  j.set("simulated_time_s", r.simulated_time_s);
  j.set("wall_time_s", r.seconds);
  j.set("threads", c.threads);
  j.set("state_hash", fmt::format("{:016x}", r.state_hash));
  Json& pr = j["prototype"];
  pr.set("height_m", c.specimen.height_m * r.g_level);
  pr.set("final_throw_m", r.final_throw_m * r.g_level);
  Json caps = Json::array();
  for (const FaultCapture& k : r.captures) {
    Json e = Json::object();
    e.set("throw_mm", k.throw_m * 1e3);
    e.set("target_mm", k.target_m * 1e3);
    e.set("step", k.step);
    e.set("snapshot", k.snapshot);
    e.set("fx_N_per_m", k.fx_N_per_m);
    e.set("fy_N_per_m", k.fy_N_per_m);
    caps.push(std::move(e));
  }
  j.set("captures", std::move(caps));
  Json& f = j["files"];
  f.set("profiles", "profiles.csv");
  f.set("reaction", "reaction.csv");
  f.set("initial", layout::kInitialSpecimen);
  f.set("specimen", "specimen.scarp");
  f.set("particles", "particles.pvd");
  write_json(r.dir + "/summary.json", j);
}

// What the specimen files of a fault run record about it.
SpecimenInfo fault_specimen_info(const ExperimentConfig& c, const std::string& stage,
                                 const std::string& fp, double N, const World& w) {
  SpecimenInfo info;
  info.stage = stage;
  info.fingerprint = fp;
  info.g_level = N;
  info.height_m = c.specimen.height_m;
  info.box_left_m = c.specimen.box_left_m;
  info.box_right_m = c.specimen.box_right_m;
  info.surface_m = mean_surface_m(
      w, central_window(c.specimen.box_left_m, c.specimen.box_right_m,
                        c.consolidation.central_fraction));
  info.seed = c.specimen.seed;
  return info;
}

}  // namespace

bool fault_finished(const std::string& dir, const std::string& fp, std::string* why) {
  return finished_result<FaultResult>(dir, kStage, fp, why).has_value();
}

FaultResult read_fault_result(const std::string& dir) {
  std::optional<record::Done<FaultResult>> d = read_stage_done<FaultResult>(dir, kStage);
  if (!d) throw InputError(dir + ": no finished fault run (no " + layout::kDone + ")");
  FaultResult r = std::move(d->result);
  r.dir = dir;
  r.skipped = true;
  r.fingerprint = d->header.fingerprint;
  return r;
}

namespace {

// What a fault run is, fixed at its start.
struct FaultPlan {
  double N = 0;                    // the g-level
  std::string stage;               // fault-<N>g, in messages
  std::string fp;                  // the stage fingerprint
  DepthStiffness law;              // Eq. 13 as calibrated: the bed's, on its way to N g
  DepthStiffness fault_law;        // while the block moves (fault_stiffness)
  double stiffness_scale = 1.0;    // fault_law over law; not 1: the bed settles to it at N g first
  bool stiffened() const { return stiffness_scale != 1.0; }
  double ux = 0, uy = 0;           // the block's direction of motion
  std::vector<CapturePlan> captures;
  std::vector<double> scan_x;      // the surface scan's samples
};

FaultPlan plan_fault(const ExperimentConfig& c, double N) {
  FaultPlan pl;
  pl.N = N;
  pl.stage = fault_dir_name(N);
  pl.fp = stage_fingerprint(c, Stage::Fault);
  pl.law = depth_stiffness_from(c.contact);
  pl.fault_law = fault_stiffness(c, N);
  pl.stiffness_scale = fault_stiffness_scale(c, N);
  block_direction(c.fault.dip_deg, c.fault.sense, pl.ux, pl.uy);
  pl.captures = capture_plan(c.fault);
  pl.scan_x = analysis::uniform_samples(c.fault.scan_x_min_m, c.fault.scan_x_max_m, c.fault.scan_spacing_m);
  return pl;
}

// The world and progress of the run: from its checkpoint, or its bed with wall 5 for this run's
// sense, dip and throw (the bed was made in a container of its own stages' making: reverse,
// and the dip and throw of whatever experiment generated it).
void load_or_resume(const ExperimentConfig& c, const FaultPlan& pl, const StageContext& ctx,
                    const Checkpointer& ckpt, FaultResult& r, FaultProgress& p, World& w) {
  if (auto payload = ckpt.load()) {
    p = resume_from<FaultProgress>(*payload, w, ctx.dir + "/fault.ckpt", kStage);
    r.resumed = true;
    ctx.event(pl.stage, "resumed at step " + std::to_string(w.step_count()) + ", phase " +
                            std::to_string(p.phase) + ", " + std::to_string(p.captures.size()) +
                            " captures done");
    return;
  }
  SpecimenInfo info;
  w = load_specimen(r.bed, &info);
  ctx.event(pl.stage, "bed " + r.bed + " (" + std::to_string(w.size()) + " disks, at " +
                          g_label(info.g_level) + " g)");
  p.from_g = info.g_level;
  p.bed_step = w.step_count();
  p.phase = std::fabs(info.g_level - pl.N) <= 1e-9 && !pl.stiffened() ? 2 : 1;
  ContainerGeometry g = container_from(c, 1.0);
  g.sense = c.fault.sense;
  install_fault_face(w, g);
}

// Checks at absolute multiples of this many steps (fixed at the start: saved in the payload).
long checks_every(const ExperimentConfig& c, const FaultOptions& o, const World& w) {
  long n = o.check_every > 0 ? o.check_every : 200;
  if (o.check_every <= 0 && c.contact.stiffness_refresh_s > 0) {
    World probe = w;  // dt() may refresh the time step: on a copy
    n = std::max(1L, std::lround(c.contact.stiffness_refresh_s / probe.dt()));
  }
  return n;
}

// The guard box: the container widened by the block's slip in every direction.
GuardLimits fault_guards(const ExperimentConfig& c, const World& w, double uy) {
  const double slip = c.fault.throw_m / std::fabs(uy);
  double wall_top = 0;
  for (const Wall& wl : w.walls()) wall_top = std::max({wall_top, wl.ay, wl.by});
  return guard_box(c.specimen.box_left_m - slip, c.specimen.box_right_m + slip, -slip, wall_top + slip);
}

// Phase 1: a bed of another g-level brought to N g through the consolidation's levels, and
// settled at N g with the fault run's stiffness when that is not Eq. 13's (the last level).
void bring_bed_to_g(const ExperimentConfig& c, const FaultPlan& pl, const StageContext& ctx,
                    const GuardLimits& guards, World& w, FaultProgress& p,
                    const std::function<void(long)>& save) {
  const std::vector<double> levels = path_to_g(c.consolidation.g_levels, p.from_g, pl.N);
  SettleOptions so = settle_options(c.specimen, pl.law, guards);
  so.check_every = p.check_every;
  for (; p.level < levels.size(); ++p.level) {
    const double g = levels[p.level];
    const bool last = p.level + 1 == levels.size();
    const DepthStiffness& law = last ? pl.fault_law : pl.law;
    so.stiffness = &law;
    if (w.settings().g_level != g) set_bed_g_level(w, g, law);
    else if (last && pl.stiffened()) apply_depth_stiffness(w, law);  // (again on a resume: the same)
    const std::string scaled =
        last && pl.stiffened() ? fmt::format(" with the stiffness x{:.4g} (fault.kappa_as_at_g)",
                                             pl.stiffness_scale)
                               : std::string();
    so.stage = pl.stage + ": settling at " + g_label(g) + " g" + scaled;
    if (ctx.progress) ctx.progress->begin(so.stage, w.step_count());
    const SettleResult sr = settle(w, so, ctx, save);
    p.steps_settle = w.step_count() - p.bed_step;
    if (ctx.progress) ctx.progress->end();
    ctx.event(pl.stage, "settled at " + g_label(g) + " g" + scaled + " in " + std::to_string(sr.steps) +
                            " steps (ratio " + num(sr.ratio) + ")");
  }
  p.phase = 2;
}

// The start of faulting: the bed at N g saved (the reference state of every displacement),
// the speed chosen.
void start_faulting(const ExperimentConfig& c, const FaultPlan& pl, const StageContext& ctx,
                    World& w, FaultProgress& p) {
  if (w.settings().g_level != pl.N)  // a bed recorded at N g whose world says otherwise
    set_bed_g_level(w, pl.N, pl.fault_law);
  if (c.fault.local_damping >= 0)
    for (std::size_t i = 0; i < w.size(); ++i) w.set_ball_damping(i, c.fault.local_damping);
  if (c.fault.wall_friction >= 0)  // the fault face and the bed's walls alike
    for (std::size_t k = 0; k < w.walls().size(); ++k) w.set_wall_friction(k, c.fault.wall_friction);
  save_specimen(ctx.dir + "/" + layout::kInitialSpecimen, w,
                fault_specimen_info(c, pl.stage + "-initial", pl.fp, pl.N, w));
  write_markers(ctx.dir + "/" + layout::markers_name(0.0), w, w);
  if (c.output.vtk) write_particles(ctx.dir + "/" + layout::particles_stem(0.0), w);
  p.speed = choose_fault_speed(c, w, pl.N);
  p.start_step = w.step_count();
  p.start_time = w.time();
  p.started = true;
  ctx.event(pl.stage, fmt::format("{} speed {:.4g} m/s ({}), inertial number {:.3g} (limit {:.3g}; "
                                  "p = {:.4g} kPa at mid-depth, shear rate {:.4g} 1/s over a "
                                  "{:.3g} mm band)",
                                  p.speed.automatic ? "automatic" : "configured", p.speed.speed_m_s,
                                  p.speed.limit, p.speed.inertial_number,
                                  c.fault.max_inertial_number, p.speed.mean_stress_Pa * 1e-3,
                                  p.speed.shear_rate_1_s, p.speed.band_width_m * 1e3));
  if (!p.speed.automatic && p.speed.inertial_number > c.fault.max_inertial_number && ctx.log)
    ctx.log->warning(pl.stage, "the configured speed gives an inertial number above "
                               "fault.max_inertial_number: the result may depend on the speed");
}

// Phase 2: the block moves at the chosen speed to the final throw.  Steps run to the next
// check (guards, the Eq. 13 refresh, a checkpoint) or to the next capture's throw, whichever
// is first; each capture scans the surface against the initial bed's and writes the markers.
void drive_block(const ExperimentConfig& c, const FaultPlan& pl, const StageContext& ctx,
                 const GuardLimits& guards, World& w, FaultProgress& p,
                 const std::function<void(long)>& save) {
  const World w0 = load_specimen(ctx.dir + "/" + layout::kInitialSpecimen);
  const analysis::ScanOptions scan_opt = scan_options(w0);
  const analysis::SurfaceScan s0 = analysis::scan_surface(w0.x(), w0.y(), w0.radius(), pl.scan_x, scan_opt);
  const double v = p.speed.speed_m_s, uy = pl.uy;
  w.set_group_velocity(kBlockGroup, v * pl.ux, v * uy);
  const double rate = v * std::fabs(uy);  // throw per second
  GuardHistory hist;
  if (ctx.progress)
    ctx.progress->begin(pl.stage + ": faulting at " + g_label(pl.N) + " g", w.step_count(),
                        current_throw(w, uy) / c.fault.throw_m);
  const std::vector<CapturePlan>& plan = pl.captures;
  auto capture = [&](std::size_t k) {
    const Profile::Scope timed(ctx.profile, "captures (surface scan, markers)");
    FaultCapture cap;
    cap.target_m = plan[k].throw_m;
    cap.throw_m = current_throw(w, uy);
    cap.step = w.step_count();
    cap.snapshot = plan[k].snapshot;
    w.group_reaction(kBlockGroup, cap.fx_N_per_m, cap.fy_N_per_m);
    const analysis::SurfaceScan sc = analysis::scan_surface(w.x(), w.y(), w.radius(), pl.scan_x, scan_opt);
    cap.dy_m = analysis::surface_change(sc, s0);
    write_markers(ctx.dir + "/" + layout::markers_name(cap.target_m), w0, w);
    if (cap.snapshot && c.output.vtk) write_particles(ctx.dir + "/" + layout::particles_stem(cap.target_m), w);
    p.captures.push_back(std::move(cap));
  };
  auto capture_reached = [&](double h) {
    while (p.captures.size() < plan.size() && h >= plan[p.captures.size()].throw_m - 1e-12)
      capture(p.captures.size());
    return p.captures.size() == plan.size();
  };
  const long check_every = p.check_every;
  for (;;) {
    if (capture_reached(current_throw(w, uy))) break;
    const long s = w.step_count();
    const long boundary = (s / check_every + 1) * check_every;
    const double remaining = plan[p.captures.size()].throw_m - current_throw(w, uy);
    const double per_step = rate * w.dt();
    const long need = std::max(1L, static_cast<long>(std::ceil(remaining / per_step)));
    w.step(std::min(boundary - s, need));
    if (w.step_count() != boundary) continue;
    {
      const Profile::Scope timed(ctx.profile, "guards");
      check_world(w, guards, pl.stage, &hist);
    }
    {
      const Profile::Scope timed(ctx.profile, "stiffness refresh (Eq. 13)");
      apply_depth_stiffness(w, pl.fault_law);
    }
    const double h = current_throw(w, uy);
    if (ctx.progress) ctx.progress->throw_m(w.step_count(), h, c.fault.throw_m, c.specimen.height_m);
    if (capture_reached(h)) break;
    save(w.step_count());
  }
  w.set_group_velocity(kBlockGroup, 0.0, 0.0);
  if (ctx.progress) ctx.progress->end();
}

void finish_result(FaultResult& r, const FaultProgress& p, const FaultPlan& pl, const World& w) {
  r.speed = p.speed;
  r.steps_settle = p.steps_settle;
  r.start_step = p.start_step;
  r.captures = p.captures;
  r.final_throw_m = current_throw(w, pl.uy);
  w.group_displacement(kBlockGroup, r.block_dx_m, r.block_dy_m);
  r.end_step = w.step_count();
  r.steps_fault = r.end_step - r.start_step;
  r.simulated_time_s = w.time() - p.start_time;
  r.state_hash = w.state_hash();
  r.fingerprint = pl.fp;
}

// profiles.csv (rows where every capture has a value: no gap), reaction.csv, particles.pvd.
void write_capture_outputs(const ExperimentConfig& c, const StageContext& ctx, const FaultResult& r) {
  {
    std::vector<std::string> cols = {"x_mm"};
    std::vector<std::vector<double>> data(1 + r.captures.size());
    for (const FaultCapture& k : r.captures) cols.push_back("dy_mm_at_" + throw_label(k.target_m));
    for (std::size_t i = 0; i < r.scan_x_m.size(); ++i) {
      bool ok = true;
      for (const FaultCapture& k : r.captures) ok = ok && std::isfinite(k.dy_m[i]);
      if (!ok) continue;
      data[0].push_back(r.scan_x_m[i] * 1e3);
      for (std::size_t k = 0; k < r.captures.size(); ++k)
        data[k + 1].push_back(r.captures[k].dy_m[i] * 1e3);
    }
    write_csv(ctx.dir + "/" + layout::kProfiles, cols, data);
  }
  {
    std::vector<double> t, fx, fy;
    for (const FaultCapture& k : r.captures) {
      t.push_back(k.throw_m * 1e3);
      fx.push_back(k.fx_N_per_m);
      fy.push_back(k.fy_N_per_m);
    }
    write_csv(ctx.dir + "/" + layout::kReaction, {"throw_mm", "fx_N_per_m", "fy_N_per_m"}, {t, fx, fy});
  }
  if (c.output.vtk) {
    const std::string p0 = layout::particles_stem(0.0);
    std::vector<PvdEntry> e = {{0.0, p0 + ".vtp", 0}, {0.0, p0 + "_walls.vtp", 1}};
    for (const FaultCapture& k : r.captures)
      if (k.snapshot) {
        const std::string stem = layout::particles_stem(k.target_m);
        e.push_back({k.throw_m * 1e3, stem + ".vtp", 0});
        e.push_back({k.throw_m * 1e3, stem + "_walls.vtp", 1});
      }
    write_pvd(ctx.dir + "/particles.pvd", e);
  }
}

}  // namespace

FaultResult run_fault(const ExperimentConfig& c, const FaultOptions& o, const StageContext& ctx) {
  const double t0 = wall_seconds();
  fs::create_directories(ctx.dir);
  const FaultPlan pl = plan_fault(c, o.g_level);
  std::string why;
  if (fault_finished(ctx.dir, pl.fp, &why) && o.specimen.empty()) {
    ctx.event(pl.stage, "already finished; nothing to do (delete " + ctx.dir + " to rerun)");
    return read_fault_result(ctx.dir);
  }
  if (forget_stage_done(ctx.dir))  // another experiment's run, an older scarp's, or a forced rerun
    ctx.event(pl.stage, "the finished run in " + ctx.dir + " is not reused (" +
                            (why.empty() ? std::string("another bed was given") : why) + "): rerunning");
  FaultResult r;
  r.g_level = pl.N;
  r.dir = ctx.dir;
  r.dip_deg = c.fault.dip_deg;
  r.sense = c.fault.sense;
  r.scan_x_m = pl.scan_x;
  r.bed = o.specimen.empty() ? find_fault_bed(c.output.dir, pl.N) : o.specimen;

  const StageProfiler prof(ctx, pl.stage);
  Checkpointer ckpt(ctx, kStage, kStage);
  World w;
  FaultProgress p;
  load_or_resume(c, pl, ctx, ckpt, r, p, w);
  w.set_threads(c.threads);
  w.set_profile(prof.get());
  r.disks = static_cast<long>(w.size());
  if (p.check_every <= 0) p.check_every = checks_every(c, o, w);
  r.check_every = p.check_every;
  const GuardLimits guards = fault_guards(c, w, pl.uy);
  auto payload_of = [&] { return checkpoint_payload(p, w); };
  auto save = [&](long step) { ckpt.maybe(payload_of, step); };

  if (p.phase == 1) bring_bed_to_g(c, pl, ctx, guards, w, p, save);
  if (!p.started) {
    start_faulting(c, pl, ctx, w, p);
    ckpt.maybe(payload_of, w.step_count(), true);
  }
  drive_block(c, pl, ctx, guards, w, p, save);

  const double t_outputs = wall_seconds();
  finish_result(r, p, pl, w);
  write_capture_outputs(c, ctx, r);
  save_specimen(ctx.dir + "/" + layout::kFinalSpecimen, w, fault_specimen_info(c, pl.stage, pl.fp, pl.N, w));
  r.seconds = wall_seconds() - t0;
  write_fault_summary(c, r);
  write_stage_done(ctx.dir, kStage, pl.fp, r);
  ckpt.remove();
  if (ctx.profile) ctx.profile->add("outputs (files, figures)", wall_seconds() - t_outputs);
  prof.finish();
  ctx.event(pl.stage, fmt::format("done: throw {:.3f} mm in {} steps ({:.4g} s simulated), {} captures",
                                  r.final_throw_m * 1e3, r.steps_fault, r.simulated_time_s,
                                  r.captures.size()));
  return r;
}

}  // namespace scarp
