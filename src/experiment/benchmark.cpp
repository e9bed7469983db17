#include "experiment/benchmark.h"

#include <sys/resource.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "config/experiment.h"
#include "engine/errors.h"
#include "engine/stiffness.h"
#include "engine/world.h"
#include "experiment/container.h"
#include "experiment/fault.h"
#include "experiment/bed.h"
#include "experiment/generate.h"
#include "experiment/layout.h"
#include "experiment/specimen.h"
#include "experiment/stage.h"
#include "io/csv.h"

namespace scarp {

namespace {

BenchResult run_fault_benchmark(const BenchOptions& opt);

// The shared bed (x_m, y_m, r_m), refused when empty.
CsvTable read_bed(const std::string& path) {
  CsvTable t = read_csv(path, {"x_m", "y_m", "r_m"});
  if (t.rows.empty()) throw InputError(t.path + ": no disks (a header but no data rows)");
  return t;
}

// Its disks into the world, of one material; a radius <= 0 is refused with its line.
void add_bed(World& w, const CsvTable& t, const BallMaterial& mat) {
  const std::size_t cx = t.column("x_m"), cy = t.column("y_m"), cr = t.column("r_m");
  for (std::size_t k = 0; k < t.rows.size(); ++k) {
    const auto& row = t.rows[k];
    if (!(row[cr] > 0))
      throw InputError(t.path + ":" + std::to_string(t.line_of_row[k]) + ": radius must be > 0");
    w.add_ball(row[cx], row[cy], row[cr], mat);
  }
}

}  // namespace

BenchResult run_benchmark(const BenchOptions& opt) {
  if (opt.kind == "fault") return run_fault_benchmark(opt);
  if (opt.kind != "bed") throw InputError("--case must be bed or fault, not " + opt.kind);
  if (opt.steps <= 0) throw InputError("--steps must be > 0");
  if (!(opt.dt > 0)) throw InputError("--dt must be > 0");
  if (opt.threads < 1) throw InputError("--threads must be >= 1");
  const CsvTable t = read_bed(opt.bed_csv);
  World::Settings s;
  s.g_level = opt.g_level;
  s.fixed_dt = opt.dt;
  s.threads = opt.threads;
  s.skin = opt.skin;
  World w(s);
  BallMaterial mat;
  mat.density = 1850;
  mat.kn = 2.0e7;          // ball stiffness: contact Kn = 1e7 in series
  mat.ks = 2.0e7 / 3.0;    // contact Ks = Kn / 3
  mat.mu = 0.73;
  mat.alpha = 0.7;
  add_bed(w, t, mat);
  w.set_rolling_friction(opt.rolling_friction);
  // Walls: floor y = 0 and sides x = +-0.5; wall kn = ball kn so the contact is 2e7 N/m in
  // series with 6e12 ~ the README's 2e7 (we use the 6e12 wall in series, as PFC does).
  Wall floor{-0.5, 0.0, 0.5, 0.0};
  floor.mu = 0.0;
  w.add_wall(floor);
  w.add_wall(Wall{-0.5, 0.0, -0.5, 0.45});
  w.add_wall(Wall{0.5, 0.45, 0.5, 0.0});
  w.step(1);  // build lists outside the timed loop, as LAMMPS's setup is not timed
  Profile prof;
  w.set_profile(&prof);
  const auto t0 = std::chrono::steady_clock::now();
  w.step(opt.steps - 1);
  const auto t1 = std::chrono::steady_clock::now();
  w.set_profile(nullptr);
  BenchResult r;
  r.particles = w.size();
  r.steps = opt.steps;
  r.threads = opt.threads;
  r.seconds = std::chrono::duration<double>(t1 - t0).count();
  r.particle_steps_per_s =
      static_cast<double>(r.particles) * static_cast<double>(opt.steps - 1) / r.seconds;
  const Diagnostics d = w.diagnostics();
  r.mean_contacts = d.coordination;
  r.unbalanced_ratio = d.unbalanced_ratio;
  r.rebuilds = w.rebuild_count();
  r.candidate_pairs = w.pair_capacity();
  r.cross_pairs = w.cross_pairs();
  r.lane_balls = w.lane_sizes();
  r.profile = prof.table("the bed case", r.seconds);
  // the governor's settled count, not a probe's the run may have ended in (step() keeps the
  // governor's maximum at the world's, and an ungoverned world never leaves it)
  r.threads_in_use = w.thread_governor().settled();
  r.thread_switches = w.thread_governor().switches();
  r.thread_probes = w.thread_governor().probes();
  r.thread_probe_steps = w.thread_governor().probe_steps();
  r.thread_probe_seconds = w.thread_governor().probe_seconds();
  r.governor_overhead = w.thread_governor().overhead();
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  r.peak_rss_bytes_per_particle =
      static_cast<double>(ru.ru_maxrss) * 1024.0 / static_cast<double>(r.particles);
  return r;
}

namespace {

BenchResult run_fault_benchmark(const BenchOptions& opt) {
  if (!(opt.throw_m > 0)) throw InputError("--throw must be > 0");
  if (opt.threads < 1) throw InputError("--threads must be >= 1");
  const CsvTable t = read_bed(opt.bed_csv);
  // the study's defaults in the shared bed's box
  ExperimentConfig c;
  c.threads = opt.threads;
  c.specimen.box_left_m = -0.5;
  c.specimen.box_right_m = 0.5;
  c.specimen.height_m = 0.19;
  c.fault.g_levels = {opt.g_level};
  c.fault.throw_m = opt.throw_m;
  c.fault.profile_every_m = opt.throw_m / 4.0;
  c.fault.snapshot_throws_m.clear();
  c.output.vtk = false;
  c.output.checkpoint_every_s = 60;
  const DepthStiffness law = depth_stiffness_from(c.contact);

  World::Settings s;
  s.g_level = opt.g_level;
  s.dt_safety = c.contact.dt_safety;
  s.threads = opt.threads;
  s.skin = 0.5e-3;  // the stages' skin
  World w(s);
  add_container(w, container_from(c, 0.3));
  BallMaterial mat;
  mat.density = c.specimen.density_kg_m3;
  mat.kn = law.kn0;
  mat.ks = law.kn0 / law.kn_over_ks;
  mat.mu = c.contact.friction;
  mat.alpha = c.contact.local_damping;
  add_bed(w, t, mat);
  apply_depth_stiffness(w, law);
  w.set_rolling_friction(opt.rolling_friction);
  c.contact.rolling_friction = opt.rolling_friction;
  w.step(1);  // (a world saved before its first step has no lists, and load_state refuses it)

  // the stage reads its bed from a specimen file and writes a stage folder: a scratch folder
  char tmpl[] = "/tmp/scarp-bench-XXXXXX";
  if (!mkdtemp(tmpl)) throw RunError("bench: cannot create a scratch folder in /tmp");
  const std::string dir = tmpl;
  struct Cleanup {
    std::string d;
    ~Cleanup() {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
    }
  } cleanup{dir};
  SpecimenInfo info;
  info.stage = "bench";
  info.g_level = opt.g_level;  // faulting starts at once: the bed meets 80 g during the run
  info.height_m = c.specimen.height_m;
  info.box_left_m = c.specimen.box_left_m;
  info.box_right_m = c.specimen.box_right_m;
  save_specimen(dir + "/bed.scarp", w, info);

  Profile prof;
  StageContext ctx;
  ctx.dir = dir + "/fault";
  ctx.threads = opt.threads;
  ctx.checkpoint_every_s = c.output.checkpoint_every_s;
  ctx.profile = &prof;
  ctx.print_profile = false;
  FaultOptions fo;
  fo.g_level = opt.g_level;
  fo.specimen = dir + "/bed.scarp";
  const FaultResult f = run_fault(c, fo, ctx);

  BenchResult r;
  r.kind = "fault";
  r.particles = static_cast<std::size_t>(f.disks);
  r.steps = f.steps_fault;
  r.threads = opt.threads;
  r.seconds = f.seconds - prof.seconds_of("outputs (files, figures)");
  r.particle_steps_per_s = static_cast<double>(r.particles) * static_cast<double>(r.steps) / r.seconds;
  r.rebuilds = prof.count_of("neighbour lists");
  r.profile = prof.table("the fault case", f.seconds);
  const World end = load_specimen(ctx.dir + "/" + layout::kFinalSpecimen);
  const Diagnostics d = end.diagnostics();
  r.mean_contacts = d.coordination;
  r.unbalanced_ratio = d.unbalanced_ratio;
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  r.peak_rss_bytes_per_particle =
      static_cast<double>(ru.ru_maxrss) * 1024.0 / static_cast<double>(r.particles);
  return r;
}

}  // namespace

std::string to_json(const BenchResult& r) {
  std::ostringstream o;
  o.precision(6);
  o << "{\"case\": \"" << r.kind << "\", \"particles\": " << r.particles << ", \"steps\": " << r.steps
    << ", \"threads\": " << r.threads << ", \"seconds\": " << r.seconds
    << ", \"particle_steps_per_s\": " << r.particle_steps_per_s
    << ", \"mean_contacts\": " << r.mean_contacts
    << ", \"peak_rss_bytes_per_particle\": " << r.peak_rss_bytes_per_particle
    << ", \"rebuilds\": " << r.rebuilds << ", \"unbalanced_ratio\": " << r.unbalanced_ratio
    << ", \"threads_in_use\": " << r.threads_in_use
    << ", \"thread_switches\": " << r.thread_switches << ", \"thread_probes\": " << r.thread_probes
    << ", \"thread_probe_steps\": " << r.thread_probe_steps
    << ", \"thread_probe_seconds\": " << r.thread_probe_seconds << ", \"governor_overhead\": ";
  if (std::isfinite(r.governor_overhead))
    o << r.governor_overhead;
  else
    o << "null";
  o << ", \"lane_balls\": [";
  for (std::size_t L = 0; L < r.lane_balls.size(); ++L) o << (L ? ", " : "") << r.lane_balls[L];
  o << "]}";
  return o.str();
}

}  // namespace scarp
