#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/commands.h"
#include "cli/validators.h"
#include "cli/measured.h"
#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "experiment/analyze.h"
#include "experiment/fault.h"
#include "experiment/layout.h"
#include "experiment/study.h"
#include "output/json.h"

namespace scarp::cli {

namespace {

void print_run(const RunAnalysis& a) {
  const auto& m = a.final_metrics;
  std::printf("%s\n", fmt::format("{}: {} g, throw {:.2f} mm: deformation begins at x = {}, "
                                  "scarp at {}, max slope {}; band width {} ({:.2f} m "
                                  "prototype) over {} layers, near-surface dip {}; rupture at "
                                  "the surface at throw {}",
                                  a.dir, g_label(a.g_level), a.final_throw_m * 1e3,
                                  mm_text(m.zone_start_x_m), mm_text(m.scarp_x_m),
                                  deg_text(m.max_slope_deg, "not measured"), mm_text(a.zone.mean_band_width_m),
                                  a.zone.mean_band_width_m * a.g_level, a.zone.levels.size(),
                                  deg_text(a.zone.near_surface_dip_deg, "not found"),
                                  mm_text(a.outcrop.throw_m))
                           .c_str());
  if (!a.not_measured.empty())
    std::printf("%s: surface metrics not measured: %s\n", a.dir.c_str(), a.not_measured.c_str());
}

}  // namespace

void register_analyze(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto no_figures = std::make_shared<bool>(false);
  auto compare = std::make_shared<std::string>();
  auto grain = std::make_shared<double>(0.0);
  auto slip_window = std::make_shared<double>(0.0);
  auto slip_fraction = std::make_shared<double>(0.0);
  auto* c = app.add_subcommand(
      "analyze",
      "Analyse saved fault runs: surface metrics, distortion zone, outcrop throw, figures");
  c->add_option("path", *path,
                "a fault run folder (<out>/fault-<N>g), a results folder, or an experiment file")
      ->required();
  c->add_option("--out", *out, "results folder (overrides output.dir of an experiment file)");
  c->add_flag("--no-figures", *no_figures, "summary.json only");
  c->add_option("--compare", *compare,
                "another fault run folder (e.g. at half the speed): the RMS difference of the "
                "profiles at the common throws");
  c->add_option("--grain-m", *grain,
                "one fault run: set the analysis's lengths (smoothing 3.36 grains, hinge grid a "
                "third, strain neighbourhood two) from this grain, m, instead of the run's largest "
                "disk diameter, to measure runs of other disk sizes at one resolution; replaces "
                "the run's analysis/")
      ->check(positive());
  c->add_option("--slip-half-window-m", *slip_window,
                "one fault run: the half-width, m, of the window across the band over which the "
                "slip is read (band_from_slip; default half the bed's height); replaces the run's "
                "analysis/")
      ->check(positive());
  c->add_option("--slip-end-fraction", *slip_fraction,
                "one fault run: the outer strips that give the two sides' slip levels, a fraction "
                "of that window, in (0, 0.5) (default 0.25); replaces the run's analysis/")
      ->check(open_interval(0.0, 0.5));
  c->callback([path, out, no_figures, compare, grain, slip_window, slip_fraction] {
    namespace fs = std::filesystem;
    const std::string p = *path;
    if (fs::is_directory(p) && fs::exists(p + "/profiles.csv")) {  // one run
      ExperimentConfig cfg = config_for_run(p);
      if (*no_figures) cfg.output.figures = false;
      const RunAnalysis a = analyze_fault_run(cfg, p, cfg.output.figures, nullptr,
                                              {.grain_m = *grain, .slip_half_window_m = *slip_window,
                                               .slip_end_fraction = *slip_fraction});
      print_run(a);
      std::printf("summary: %s/analysis/summary.json\n", p.c_str());
      if (!compare->empty()) {
        const ProfileSet other = read_profiles(*compare);
        const double h = a.windows.metrics.smoothing_half_width_m;
        const std::vector<ProfileDifference> d = compare_profiles(a.profiles, other, h);
        std::printf("profiles smoothed over +-%.1f mm, compared at the common throws:\n", h * 1e3);
        if (d.empty()) throw InputError(*compare + ": no throw in common with " + p);
        bool all = true;
        Json arr = Json::array();
        for (const ProfileDifference& e : d) {
          std::printf("  throw %7.3f mm: RMS difference %.4f mm, max %.4f mm over %zu samples%s\n",
                      e.throw_m * 1e3, e.rms_m * 1e3, e.max_abs_m * 1e3, e.points,
                      e.within ? "" : "  (above the tolerance)");
          all = all && e.within;
          arr.push(Json::object({{"throw_mm", e.throw_m * 1e3}, {"rms_mm", e.rms_m * 1e3},
                                 {"max_abs_mm", e.max_abs_m * 1e3},
                                 {"points", static_cast<long>(e.points)}, {"within", e.within}}));
        }
        std::printf("profiles %s %.0f %% of the throw (RMS)\n",
                    all ? "agree within" : "differ by more than", 100 * kSpeedTolerance);
        Json j = Json::object({{"run", p}, {"other", *compare}, {"smoothing_half_width_mm", h * 1e3},
                               {"tolerance_fraction_of_throw", kSpeedTolerance},
                               {"agree", all}, {"throws", std::move(arr)}});
        write_json(p + "/analysis/compare.json", j);
      }
      return;
    }
    if (*grain > 0 || *slip_window > 0 || *slip_fraction > 0)
      throw InputError(p + ": --grain-m, --slip-half-window-m and --slip-end-fraction apply to one "
                           "fault run folder (<out>/fault-<N>g), not to a study");
    ExperimentConfig cfg;
    if (fs::is_directory(p)) {
      if (!fs::exists(p + "/experiment.toml"))
        throw InputError(p + ": neither a fault run (no profiles.csv) nor a results folder (no "
                             "experiment.toml)");
      cfg = load_experiment(p + "/experiment.toml");
      cfg.output.dir = p;
    } else {
      cfg = load_experiment(p);
    }
    if (!out->empty()) cfg.output.dir = *out;
    if (*no_figures) cfg.output.figures = false;
    StageContext ctx;
    ctx.dir = layout::stage_dir(cfg.output.dir, layout::kAnalyze);
    const StudyAnalysis s = analyze_study(cfg, ctx);
    if (s.runs.empty())
      throw InputError(cfg.output.dir + ": no finished fault run (fault-<N>g) to analyse");
    for (const RunAnalysis& a : s.runs) print_run(a);
    StudyResult r;
    r.analysis = s;
    const std::string gdir = layout::stage_dir(cfg.output.dir, layout::kGenerate);
    if (auto g = finished_generate(gdir, "")) r.generate = *g;
    for (const RunAnalysis& a : s.runs) r.faults.push_back(read_fault_result(a.dir));
    std::printf("summary: %s/analyze/summary.json\nreport: %s\n", cfg.output.dir.c_str(),
                write_study_report(cfg, r).c_str());
  });
}

}  // namespace scarp::cli
