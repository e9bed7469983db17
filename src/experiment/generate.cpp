#include "experiment/generate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "experiment/bed.h"
#include "experiment/container.h"
#include "experiment/done.h"
#include "experiment/layout.h"
#include "experiment/outputs.h"
#include "experiment/specimen.h"
#include "io/progress.h"
#include "io/record.h"

namespace scarp {

std::vector<long> counts_for(long n, const std::vector<double>& fractions) {
  std::vector<long> c(fractions.size());
  std::vector<std::pair<double, std::size_t>> rem;
  long used = 0;
  for (std::size_t k = 0; k < fractions.size(); ++k) {
    const double exact = fractions[k] * static_cast<double>(n);
    c[k] = static_cast<long>(std::floor(exact));
    used += c[k];
    rem.push_back({exact - std::floor(exact), k});
  }
  std::stable_sort(rem.begin(), rem.end(), [](auto a, auto b) { return a.first > b.first; });
  for (std::size_t q = 0; used < n && q < rem.size(); ++q, ++used) ++c[rem[q].second];
  return c;
}

int tag_marker_layers(World& w, double spacing_m, double thickness_m, double surface_m) {
  int layers = 0;
  for (int k = 1; k * spacing_m <= surface_m + 0.5 * thickness_m + 1e-12; ++k) layers = k;
  for (std::size_t i = 0; i < w.size(); ++i) {
    int tag = 0;
    for (int k = 1; k <= layers; ++k) {
      const double e = std::min(k * spacing_m, surface_m - 0.5 * thickness_m);
      if (std::fabs(w.y()[i] - e) <= 0.5 * thickness_m) tag = k;
    }
    w.set_tag(i, tag);
  }
  return layers;
}

namespace {

// Uniform in [0, 1) from the top 53 bits: the same numbers with every standard library.
double uniform01(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Random sequential placement of one layer's disks in [x0, x1] x [y0, y1], none overlapping
// (a cell grid keeps it O(n)); the largest disks go first.
void place_layer(World& w, const BallMaterial& mat, const std::vector<double>& radii,
                 const std::vector<long>& counts, double x0, double x1, double y0, double y1,
                 std::mt19937_64& rng, int layer) {
  struct P {
    double x, y, r;
  };
  std::vector<P> placed;
  const double rmax = *std::max_element(radii.begin(), radii.end());
  const double h = 2.0 * rmax;
  const auto gx = static_cast<std::size_t>((x1 - x0) / h) + 1;
  const auto gy = static_cast<std::size_t>((y1 - y0) / h) + 1;
  std::vector<std::vector<std::size_t>> grid(gx * gy);
  std::vector<std::size_t> order(radii.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](auto a, auto b) { return radii[a] > radii[b]; });
  for (std::size_t k : order) {
    const double r = radii[k];
    for (long n = 0; n < counts[k]; ++n) {
      bool ok = false;
      for (int attempt = 0; attempt < 200000 && !ok; ++attempt) {
        const double x = x0 + r + uniform01(rng) * (x1 - x0 - 2 * r);
        const double y = y0 + r + uniform01(rng) * (y1 - y0 - 2 * r);
        const auto cx = std::min(gx - 1, static_cast<std::size_t>((x - x0) / h));
        const auto cy = std::min(gy - 1, static_cast<std::size_t>((y - y0) / h));
        ok = true;
        for (std::size_t yy = cy > 0 ? cy - 1 : 0; ok && yy <= std::min(gy - 1, cy + 1); ++yy)
          for (std::size_t xx = cx > 0 ? cx - 1 : 0; ok && xx <= std::min(gx - 1, cx + 1); ++xx)
            for (std::size_t q : grid[yy * gx + xx]) {
              const double dx = placed[q].x - x, dy = placed[q].y - y, rr = placed[q].r + r;
              if (dx * dx + dy * dy < rr * rr) {
                ok = false;
                break;
              }
            }
        if (ok) {
          grid[cy * gx + cx].push_back(placed.size());
          placed.push_back({x, y, r});
        }
      }
      if (!ok) {
        std::ostringstream m;
        m << "generate: cannot place disk " << (n + 1) << " of radius " << r * 1e3
          << " mm in layer " << layer
          << " without overlap; lower specimen.disks_per_layer or raise specimen.layer_thickness_m";
        throw InputError(m.str());
      }
    }
  }
  for (const P& p : placed) w.add_ball(p.x, p.y, p.r, mat, 0);
}

}  // namespace

namespace {

constexpr const char* kStage = "generate";

// The stage's progress, saved in front of the World state in its checkpoint.
struct GenerateProgress {
  int phase = 1;           // 1: the deposit settles; 2: the trimmed bed; 3: at the target weight
  long landed = -1;        // GenerateResult::steps_to_landing
  long deposit_steps = 0;  // GenerateResult::steps_deposit
};

}  // namespace
}  // namespace scarp

// The generation stage's records (io/record.h), each described once.
template <>
struct scarp::record::Fields<scarp::GenerateProgress> {
  static constexpr const char* name = "generate-progress";
  static constexpr int version = 2;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("phase", r.phase);
    f("landed", r.landed);
    f("deposit_steps", r.deposit_steps);
  }
};
// All but the specimen's path, which is the folder's (it may have moved since).
template <>
struct scarp::record::Fields<scarp::GenerateResult> {
  static constexpr const char* name = "generate-result";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("disks", r.disks);
    f("solid_fraction", r.solid_fraction);
    f("unit_weight_kN_m3", r.unit_weight_kN_m3);
    f("height_m", r.height_m);
    f("coordination", r.coordination);
    f("seconds", r.seconds);
    f("steps", r.steps);
    f("steps_to_landing", r.steps_to_landing);
    f("steps_deposit", r.steps_deposit);
    f("steps_trimmed", r.steps_trimmed);
  }
};

namespace scarp {
namespace {

// The deposit: the container, and specimen.layers layers of disks placed without overlap,
// with the deposition's friction and damping and the Eq. 13 stiffness.
World new_deposit(const ExperimentConfig& c, const DepthStiffness& law, double stack_top) {
  const SpecimenConfig& sp = c.specimen;
  World::Settings s;
  s.g_level = 1.0;
  s.dt_safety = c.contact.dt_safety;
  s.threads = c.threads;
  s.skin = 0.5e-3;
  World w(s);
  add_container(w, container_from(c, stack_top * 1.2 + 0.05));
  BallMaterial mat;
  mat.density = sp.density_kg_m3;
  mat.kn = law.kn0;
  mat.ks = law.kn0 / law.kn_over_ks;
  mat.mu = sp.deposition_friction;
  mat.alpha = sp.deposition_damping;
  std::mt19937_64 rng(sp.seed);
  const std::vector<long> counts = counts_for(sp.disks_per_layer, sp.count_fractions);
  for (int layer = 0; layer < sp.layers; ++layer)
    place_layer(w, mat, sp.radii_m, counts, sp.box_left_m, sp.box_right_m,
                layer * sp.layer_thickness_m, (layer + 1) * sp.layer_thickness_m, rng, layer + 1);
  // Spatial neighbours near each other in memory: the pair loop's speed depends on it
  // (placed layer by layer and, in a layer, largest disks first, a ball's neighbours are
  // scattered over thousands of indices).
  w.reorder(w.spatial_order());
  apply_depth_stiffness(w, law);
  return w;
}

// Deletes the disks whose centre is above the bed height, numbers the rest in cell order
// again (the fall mixed the deposit's order) and gives them the working friction, rolling
// friction and damping.
void trim_deposit(World& w, const ExperimentConfig& c, const DepthStiffness& law) {
  std::vector<std::size_t> keep;
  for (const std::size_t i : w.spatial_order())
    if (!(w.y()[i] > c.specimen.height_m)) keep.push_back(i);
  w.reorder(keep);
  for (std::size_t i = 0; i < w.size(); ++i) {
    w.set_ball_friction(i, c.contact.friction);
    w.set_ball_damping(i, c.contact.local_damping);
  }
  w.set_rolling_friction(c.contact.rolling_friction);
  apply_depth_stiffness(w, law);
}

// One settling phase under the progress line; returns the steps taken.
long settle_phase(World& w, SettleOptions& so, const char* stage, const StageContext& ctx,
                  const std::function<void(long)>& save) {
  so.stage = stage;
  if (ctx.progress) ctx.progress->begin(so.stage, w.step_count());
  const long n = settle(w, so, ctx, save).steps;
  if (ctx.progress) ctx.progress->end();
  return n;
}

SpecimenInfo generated_info(const ExperimentConfig& c, const BedMeasure& bm) {
  SpecimenInfo info;
  info.stage = "generate";
  info.fingerprint = fingerprint(c);
  info.g_level = 1.0;
  info.height_m = c.specimen.height_m;
  info.box_left_m = c.specimen.box_left_m;
  info.box_right_m = c.specimen.box_right_m;
  info.surface_m = bm.surface_m;
  info.seed = c.specimen.seed;
  return info;
}

}  // namespace

GenerateResult run_generate(const ExperimentConfig& c, const StageContext& ctx) {
  const double t0 = wall_seconds();
  std::filesystem::create_directories(ctx.dir);
  const SpecimenConfig& sp = c.specimen;
  const DepthStiffness law = depth_stiffness_from(c.contact);
  const double stack_top = sp.layers * sp.layer_thickness_m;
  const BedWindow win = central_window(sp.box_left_m, sp.box_right_m, c.consolidation.central_fraction);
  const StageProfiler prof(ctx, "generate");
  Checkpointer ckpt(ctx, "generate", "generate");

  World w;
  GenerateProgress p;
  if (auto payload = ckpt.load()) {
    p = resume_from<GenerateProgress>(*payload, w, ctx.dir + "/generate.ckpt", kStage);
    w.set_threads(c.threads);
    ctx.event("generate", "resumed at step " + std::to_string(w.step_count()) + ", phase " +
                              std::to_string(p.phase));
  } else {
    w = new_deposit(c, law, stack_top);
    ctx.event("generate", "placed " + std::to_string(w.size()) + " disks in " +
                              std::to_string(sp.layers) + " layers");
  }
  w.set_profile(prof.get());
  auto payload = [&] { return checkpoint_payload(p, w); };
  auto save = [&](long) { ckpt.maybe(payload, w.step_count()); };
  SettleOptions so =
      settle_options(sp, law, guard_box(sp.box_left_m, sp.box_right_m, 0.0, stack_top * 1.2 + 0.05));
  long steps = 0;
  if (p.phase == 1) {
    so.landed_step = &p.landed;
    steps += settle_phase(w, so, "generate: settling the deposited layers", ctx, save);
    so.landed_step = nullptr;
    p.deposit_steps = w.step_count();
    trim_deposit(w, c, law);
    p.phase = 2;
    ckpt.maybe(payload, w.step_count(), true);
    ctx.event("generate", "the deposit landed at step " + std::to_string(p.landed) +
                              " and settled at step " + std::to_string(p.deposit_steps) +
                              "; trimmed to " + std::to_string(w.size()) + " disks");
  }
  if (p.phase == 2) {
    steps += settle_phase(w, so, "generate: settling the trimmed bed", ctx, save);
    // optional: the disk density that gives the target unit weight at this solid fraction
    if (sp.target_unit_weight_kN_m3 > 0.0) {
      const double rho = sp.target_unit_weight_kN_m3 * 1e3 / (9.81 * measure_bed(w, win).solid_fraction);
      for (std::size_t i = 0; i < w.size(); ++i) w.set_ball_density(i, rho);
      ctx.event("generate", "density set to " + std::to_string(rho) +
                                " kg/m^3 for the target unit weight; settling again");
      p.phase = 3;
    }
  }
  if (p.phase == 3) steps += settle_phase(w, so, "generate: settling at the target unit weight", ctx, save);

  const BedMeasure bm = measure_bed(w, win);
  tag_marker_layers(w, sp.marker_spacing_m, sp.marker_thickness_m, bm.surface_m);
  GenerateResult r;
  r.disks = bm.disks;
  r.solid_fraction = bm.solid_fraction;
  r.unit_weight_kN_m3 = bm.unit_weight_kN_m3;
  r.height_m = bm.surface_m;
  r.coordination = bm.coordination;
  r.steps = steps;
  r.steps_to_landing = p.landed;
  r.steps_deposit = p.deposit_steps;
  r.steps_trimmed = w.step_count() - p.deposit_steps;
  r.specimen_path = ctx.dir + "/" + layout::kSpecimen;
  save_specimen(r.specimen_path, w, generated_info(c, bm));
  r.seconds = wall_seconds() - t0;
  write_generate_outputs(c, ctx.dir, w, r);
  write_stage_done(ctx.dir, kStage, stage_fingerprint(c, Stage::Generate), r);
  ckpt.remove();
  prof.finish();
  ctx.event("generate", "done: " + std::to_string(r.disks) + " disks");
  return r;
}

std::optional<GenerateResult> finished_generate(const std::string& dir, const std::string& fingerprint,
                                                std::string* why) {
  std::optional<GenerateResult> r = finished_result<GenerateResult>(dir, kStage, fingerprint, why);
  if (r) r->specimen_path = dir + "/" + layout::kSpecimen;
  return r;
}

}  // namespace scarp
