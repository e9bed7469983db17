#include "experiment/consolidate.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <sstream>

#include "analysis/calibration.h"
#include "analysis/markers.h"
#include "analysis/stress.h"
#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "experiment/bed.h"
#include "experiment/done.h"
#include "experiment/records.h"
#include "experiment/generate.h"
#include "experiment/layout.h"
#include "experiment/outputs.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/progress.h"
#include "io/record.h"
#include "output/json.h"
#include "output/plot.h"

namespace scarp {

double force_across_line(const World& w, double x_m) {
  double f = 0;
  for (const ContactRecord& c : w.contacts()) {
    if (c.j < 0) continue;
    const double xi = w.x()[static_cast<std::size_t>(c.i)], xj = w.x()[static_cast<std::size_t>(c.j)];
    if ((xi < x_m) == (xj < x_m)) continue;
    const double fx = c.fn * c.nx - c.fs * c.ny;  // on j
    f += xj >= x_m ? fx : -fx;  // compression pushes the right-hand ball to the right
  }
  return f;
}

ColumnCut cut_column(World& w, double x_mid_m, double width_m, double top_m, double wall_kn_N_m,
                     double wall_ks_N_m, double wall_mu, double wall_mu_r) {
  const double lo = x_mid_m - 0.5 * width_m, hi = x_mid_m + 0.5 * width_m;
  ColumnCut cut;
  cut.target_left_N = force_across_line(w, lo);
  cut.target_right_N = force_across_line(w, hi);
  std::vector<char> remove(w.size(), 0);
  for (std::size_t i = 0; i < w.size(); ++i) {
    const double x = w.x()[i], r = w.radius()[i];
    remove[i] = (x - r < lo || x + r > hi) ? 1 : 0;
    cut.removed += remove[i];
  }
  w.remove_balls(remove);
  auto wall = [&](double x, int group, int label) {
    Wall wl;
    wl.ax = x, wl.ay = 0.0, wl.bx = x, wl.by = top_m;
    wl.kn = wall_kn_N_m, wl.ks = wall_ks_N_m, wl.mu = wall_mu, wl.mu_r = wall_mu_r;
    wl.group = group;
    wl.label = label;
    const std::size_t k = w.add_wall(wl);
    w.set_group_velocity(group, 0.0, 0.0);
    return k;
  };
  cut.left_wall = wall(lo, kColumnLeftGroup, 6);
  cut.right_wall = wall(hi, kColumnRightGroup, 7);
  return cut;
}

long servo_column_walls(World& w, const ColumnCut& cut, const ServoOptions& o,
                        const std::string& stage) {
  if (o.update_every <= 0) throw std::invalid_argument("servo: update_every must be > 0");
  const long start = w.step_count();
  const int wall_of[2] = {static_cast<int>(cut.left_wall), static_cast<int>(cut.right_wall)};
  const int group[2] = {kColumnLeftGroup, kColumnRightGroup};
  // a column on a frictionless base pushes both walls equally: one target, the mean
  const double mean_target = 0.5 * (cut.target_left_N + cut.target_right_N);
  const double target[2] = {mean_target, mean_target};
  const double inward[2] = {1.0, -1.0};
  for (;;) {
    // the force on each wall and the stiffness of its contacts (ball kn; the wall's 6e12 N/m
    // in series changes nothing)
    double f[2], k[2] = {0, 0};
    for (int s = 0; s < 2; ++s) {
      double fx = 0, fy = 0;
      w.group_reaction(group[s], fx, fy);
      f[s] = std::fabs(fx);
    }
    for (const ContactRecord& c : w.contacts())
      for (int s = 0; s < 2; ++s)
        if (c.j == -wall_of[s] - 1) k[s] += w.kn()[static_cast<std::size_t>(c.i)];
    bool done = w.step_count() > start && w.diagnostics().unbalanced_ratio < o.ratio_target;
    for (int s = 0; s < 2; ++s)
      done = done && std::fabs(f[s] - target[s]) <= o.tolerance * std::fabs(target[s]);
    if (done) break;
    if (w.step_count() - start >= o.max_steps) {
      std::ostringstream m;
      m << stage << ": the column walls did not reach their target forces (" << f[0] << ", "
        << f[1] << " N/m; targets " << target[0] << ", " << target[1] << ") after "
        << (w.step_count() - start) << " steps";
      throw RunError(m.str());
    }
    const long now = w.step_count();
    const long n = (now / o.update_every + 1) * o.update_every - now;
    const double h = w.dt() * static_cast<double>(n);
    for (int s = 0; s < 2; ++s) {
      double v = k[s] > 0 ? o.gain * (target[s] - f[s]) / (k[s] * h) : o.max_speed_m_s;
      v = std::clamp(v, -o.max_speed_m_s, o.max_speed_m_s);
      w.set_group_velocity(group[s], inward[s] * v, 0.0);
    }
    w.step(n);
  }
  for (int s = 0; s < 2; ++s) w.set_group_velocity(group[s], 0.0, 0.0);
  return w.step_count() - start;
}

namespace {

using analysis::kNaN;
using analysis::StressSample;

constexpr const char* kStage = "consolidate";

// The stage's progress, saved in the checkpoint in front of the World state.
struct LevelState {
  std::size_t next_level = 0;
  bool started = false;
  long level_start_step = 0;
  double level_seconds = 0;
  long column_removed = 0, column_servo_steps = 0;
  double column_target_N = 0;
  long rest_window_steps = 0;  // this level's rest window, fixed at its start
  double rest_last = kNaN;     // the surface at the last window end (RestCriterion::last)
  std::vector<LevelResult> records;
  std::vector<std::vector<StressSample>> profiles;
};

}  // namespace
}  // namespace scarp

// The consolidation stage's records (io/record.h), each described once.
template <>
struct scarp::record::Fields<scarp::LevelResult> {
  static constexpr const char* name = "consolidate-level";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("g_level", r.g_level);
    f("surface_m", r.surface_m);
    f("settlement_m", r.settlement_m);
    f("measured_m", r.measured_m);
    f("marker_y_m", r.marker_y_m);
    f("settlement_marker_m", r.settlement_marker_m);
    f("sigma_mid_kPa", r.sigma_mid_kPa);
    f("M_kPa", r.M_kPa);
    f("M_sigma_kPa", r.M_sigma_kPa);
    f("M_eq2_kPa", r.M_eq2_kPa);
    f("M_secant_kPa", r.M_secant_kPa);
    f("M_marker_kPa", r.M_marker_kPa);
    f("K0", r.K0);
    f("stress_error_rel", r.stress_error_rel);
    f("stress_error_kPa", r.stress_error_kPa);
    f("unit_weight_kN_m3", r.unit_weight_kN_m3);
    f("solid_fraction", r.solid_fraction);
    f("ratio", r.ratio);
    f("steps", r.steps);
    f("seconds", r.seconds);
    f("rest_change_m", r.rest_change_m);
  }
};
template <>
struct scarp::record::Fields<scarp::LevelState> {
  static constexpr const char* name = "consolidate-progress";
  static constexpr int version = 3;
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("next_level", r.next_level);
    f("started", r.started);
    f("level_start_step", r.level_start_step);
    f("level_seconds", r.level_seconds);
    f("column_removed", r.column_removed);
    f("column_servo_steps", r.column_servo_steps);
    f("column_target_N", r.column_target_N);
    f("rest_window_steps", r.rest_window_steps);
    f("rest_last", r.rest_last);
    f("records", r.records);
    f("profiles", r.profiles);
  }
};
template <>
struct scarp::record::Fields<scarp::ConsolidateResult> {
  static constexpr const char* name = "consolidate-result";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("levels", r.levels);
    f("profiles", r.profiles);
    f("disks", r.disks);
    f("gamma_kN_m3", r.gamma_kN_m3);
    f("height_m", r.height_m);
    f("eq2_B_kPa", r.eq2_B_kPa);
    f("eq2_m", r.eq2_m);
    f("error", r.error);
    f("modulus_fit", r.modulus_fit);
    f("eq2_modulus_fit", r.eq2_modulus_fit);
    f("column_width_m", r.column_width_m);
    f("column_x_m", r.column_x_m);
    f("column_removed", r.column_removed);
    f("column_target_N", r.column_target_N);
    f("column_servo_steps", r.column_servo_steps);
    f("stiffness", r.stiffness);
    f("specimens", r.specimens);
    f("final_state_hash", r.final_state_hash);
    f("steps", r.steps);
    f("seconds", r.seconds);
  }
};

namespace scarp {
namespace {

// ----- outputs -----

std::vector<double> col(const std::vector<LevelResult>& L, double LevelResult::*f,
                        double scale = 1.0) {
  std::vector<double> v;
  for (const LevelResult& r : L) v.push_back(r.*f * scale);
  return v;
}

// For the CSV (finite numbers only): an undefined value (the moduli at the first level, no
// increment yet; K0 without a circle deep enough) is written as 0.
std::vector<double> finite(std::vector<double> v) {
  for (double& x : v)
    if (!std::isfinite(x)) x = 0.0;
  return v;
}

// CSV files hold finite numbers only (docs/outputs.md): circles without contacts are left out.
void write_profile_csv(const std::string& path, const std::vector<StressSample>& s) {
  std::vector<double> d, sv, sh, g, k0, y, tau, nc;
  for (const StressSample& p : s) {
    if (!std::isfinite(p.K0) || !std::isfinite(p.sigma_v_kPa) || !std::isfinite(p.sigma_h_kPa))
      continue;
    d.push_back(p.depth_m * 1e3);
    sv.push_back(p.sigma_v_kPa);
    sh.push_back(p.sigma_h_kPa);
    g.push_back(p.geostatic_kPa);
    k0.push_back(p.K0);
    y.push_back(p.y_m * 1e3);
    tau.push_back(p.tau_kPa);
    nc.push_back(static_cast<double>(p.contacts));
  }
  write_csv(path,
            {"depth_mm", "sigma_v_kPa", "sigma_h_kPa", "gamma_N_D_kPa", "K0", "y_mm", "tau_kPa",
             "contacts"},
            {d, sv, sh, g, k0, y, tau, nc});
}

void write_level_csv(const std::string& path, const std::vector<LevelResult>& L) {
  std::vector<double> steps;
  for (const LevelResult& r : L) steps.push_back(static_cast<double>(r.steps));
  write_csv(path,
            {"g_level", "settlement_mm", "measured_eq2_mm", "surface_mm", "M_kPa", "sigma_mid_kPa",
             "K0", "steps", "seconds", "M_sigma_kPa", "M_eq2_kPa", "M_secant_kPa",
             "stress_error_rel", "unit_weight_kN_m3", "solid_fraction", "unbalanced_ratio",
             "settlement_marker_mm", "M_marker_kPa", "rest_change_um"},
            {col(L, &LevelResult::g_level), col(L, &LevelResult::settlement_m, 1e3),
             col(L, &LevelResult::measured_m, 1e3), col(L, &LevelResult::surface_m, 1e3),
             finite(col(L, &LevelResult::M_kPa)), col(L, &LevelResult::sigma_mid_kPa),
             finite(col(L, &LevelResult::K0)), steps, col(L, &LevelResult::seconds),
             finite(col(L, &LevelResult::M_sigma_kPa)), finite(col(L, &LevelResult::M_eq2_kPa)),
             finite(col(L, &LevelResult::M_secant_kPa)),
             finite(col(L, &LevelResult::stress_error_rel)),
             col(L, &LevelResult::unit_weight_kN_m3), col(L, &LevelResult::solid_fraction),
             col(L, &LevelResult::ratio), finite(col(L, &LevelResult::settlement_marker_m, 1e3)),
             finite(col(L, &LevelResult::M_marker_kPa)),
             finite(col(L, &LevelResult::rest_change_m, 1e6))});
}

plot::Style style(const std::string& label, plot::Marker mk, plot::Dash dash = plot::Dash::Solid,
                  std::optional<plot::Color> color = {}, bool hollow = false) {
  plot::Style s;
  s.label = label;
  s.marker = mk;
  s.dash = dash;
  s.color = color;
  s.hollow = hollow;
  return s;
}

void draw_settlement(const std::string& stem, const ConsolidateResult& r) {
  plot::Figure fig(480);
  plot::Axes& ax = fig.axes();
  ax.title("Surface settlement under self weight (cf. paper Figs. 15-16)")
      .xlabel("g-level N (g)")
      .ylabel("settlement since " + g_label(r.levels.front().g_level) + " g (mm)");
  const double g0 = r.levels.front().g_level, g1 = r.levels.back().g_level;
  std::vector<double> gf, sf;
  for (int k = 0; k <= 100; ++k) {
    const double g = g0 + (g1 - g0) * k / 100.0;
    gf.push_back(g);
    sf.push_back(1e3 * analysis::eq2_settlement_relative_m(g, r.gamma_kN_m3, r.height_m,
                                                            r.eq2_B_kPa, r.eq2_m, g0));
  }
  ax.line(gf, sf,
          style("measured, Eq. 2 (B " + g_label(r.eq2_B_kPa) + " kPa, m " + g_label(r.eq2_m) + ")",
                plot::Marker::None, plot::Dash::Dashed, plot::Color::gray(0.25)));
  std::ostringstream lab;
  lab << "DEM (Kn0 " << r.stiffness.kn0 / 1e7 << "e7 N/m, m " << r.stiffness.exponent << ")";
  ax.line(col(r.levels, &LevelResult::g_level), col(r.levels, &LevelResult::settlement_m, 1e3),
          style(lab.str(), plot::Marker::Circle));
  if (std::isfinite(r.levels.back().settlement_marker_m))
    ax.line(col(r.levels, &LevelResult::g_level),
            col(r.levels, &LevelResult::settlement_marker_m, 1e3),
            style("DEM, top marker layer", plot::Marker::Diamond, plot::Dash::Dotted));
  ax.ylim(0, NAN).legend(plot::Loc::UpperLeft);
  plot::save(fig, stem);
}

void draw_modulus(const std::string& stem, const ConsolidateResult& r) {
  std::vector<double> s, m, me, mm;
  double lo = 1e300, hi = 0;
  bool markers = false;
  for (std::size_t k = 1; k < r.levels.size(); ++k) {
    const LevelResult& L = r.levels[k];
    s.push_back(L.M_sigma_kPa);
    m.push_back(L.M_kPa);
    me.push_back(L.M_eq2_kPa);
    mm.push_back(L.M_marker_kPa);
    markers = markers || std::isfinite(L.M_marker_kPa);
    lo = std::min(lo, L.M_sigma_kPa);
    hi = std::max(hi, L.M_sigma_kPa);
  }
  plot::Figure fig(480);
  plot::Axes& ax = fig.axes();
  ax.title("Constrained modulus at mid-depth (cf. paper Fig. 7)")
      .xlabel("overburden at mid-depth σ′v (kPa)")
      .ylabel("constrained modulus M (kPa)")
      .xscale(plot::Scale::Log)
      .yscale(plot::Scale::Log);
  if (!(hi > 0)) lo = 1, hi = 10;
  lo = std::max(lo * 0.5, 1e-3);
  hi *= 2;
  std::vector<double> sl, ml, mt;
  for (int k = 0; k <= 60; ++k) {
    const double x = lo * std::pow(hi / lo, k / 60.0);
    sl.push_back(x);
    ml.push_back(analysis::eq2_modulus_kPa(x, r.eq2_B_kPa, r.eq2_m));
    mt.push_back(ml.back() / (1.0 - r.eq2_m));
  }
  ax.line(sl, ml, style("Eq. 2: M = B σ^m", plot::Marker::None, plot::Dash::Solid,
                        plot::Color::gray(0.25)));
  ax.line(sl, mt, style("Eq. 2 incremental: B σ^m / (1 − m)", plot::Marker::None,
                        plot::Dash::Dotted, plot::Color::gray(0.25)));
  ax.scatter(s, me, style("Eq. 2 curve, between g-levels", plot::Marker::Square,
                          plot::Dash::Solid, plot::Color::gray(0.45), true));
  ax.scatter(s, m, style("DEM surface, between g-levels", plot::Marker::Circle));
  if (markers)
    ax.scatter(s, mm, style("DEM top marker layer", plot::Marker::Diamond, plot::Dash::Solid, {},
                            true));
  ax.legend(plot::Loc::LowerRight);
  plot::save(fig, stem);
}

void draw_profiles(const std::string& stem, const ConsolidateResult& r,
                   const std::vector<std::size_t>& which, double K0_eq8) {
  plot::Figure fig(640, 0, 1, 2);
  plot::Axes& a = fig.axes(0, 0);
  plot::Axes& b = fig.axes(0, 1);
  a.title("Vertical stress in the central column").xlabel("σv (kPa)").ylabel("depth (mm)");
  b.title("K0 = σh / σv").xlabel("K0").ylabel("depth (mm)");
  double dmax = 0;
  for (std::size_t q = 0; q < which.size(); ++q) {
    const std::size_t k = which[q];
    const plot::Color c = plot::cycle_color(q);
    std::vector<double> d, sv, g, k0;
    for (const StressSample& p : r.profiles[k]) {
      d.push_back(p.depth_m * 1e3);
      sv.push_back(p.sigma_v_kPa);
      g.push_back(p.geostatic_kPa);
      k0.push_back(p.K0);
      dmax = std::max(dmax, p.depth_m * 1e3);
    }
    const std::string lab = g_label(r.levels[k].g_level) + " g";
    a.line(sv, d, style(lab + " DEM", plot::Marker::Circle, plot::Dash::Solid, c));
    a.line(g, d, style(lab + " γ N D", plot::Marker::None, plot::Dash::Dashed, c));
    b.line(k0, d, style(lab, plot::Marker::Circle, plot::Dash::Solid, c));
  }
  b.vline(K0_eq8, style("Eq. 8: 0.95 − sin φ′", plot::Marker::None, plot::Dash::Dashed));
  const double top = std::ceil((dmax + 1.0) / 5.0) * 5.0;
  a.ylim(top, 0).legend(plot::Loc::UpperRight);
  b.ylim(top, 0).xlim(0, NAN).legend(plot::Loc::LowerLeft);
  plot::save(fig, stem);
}

Json numbers(const std::vector<double>& v) { return Json::array(std::span<const double>(v)); }

void write_summary(const std::string& path, const ExperimentConfig& c, const ConsolidateResult& r,
                   const std::string& specimen_in, double K0_eq8) {
  const auto& L = r.levels;
  Json j = Json::object();
  j.set("stage", "consolidate");
  j.set("specimen_in", specimen_in);
  j.set("disks", r.disks);
  j.set("column_width_mm", r.column_width_m * 1e3);
  j.set("column_x_mm", r.column_x_m * 1e3);
  if (r.column_width_m > 0) {
    j.set("column_removed_disks", r.column_removed);
    j.set("column_wall_force_N_m", r.column_target_N);
    j.set("column_servo_steps", r.column_servo_steps);
  }
  Json st = Json::object();
  st.set("kn0_N_m", r.stiffness.kn0);
  st.set("m", r.stiffness.exponent);
  st.set("kn_over_ks", r.stiffness.kn_over_ks);
  st.set("stress_dependent", r.stiffness.stress_dependent);
  j.set("stiffness", st);
  j.set("g_levels", numbers(col(L, &LevelResult::g_level)));
  j.set("reference_g_level", L.front().g_level);
  j.set("unit_weight_1g_kN_m3", r.gamma_kN_m3);
  j.set("bed_height_mm", r.height_m * 1e3);
  Json e = Json::object();
  e.set("B_kPa", r.eq2_B_kPa);
  e.set("m", r.eq2_m);
  e.set("gamma_kN_m3", r.gamma_kN_m3);
  e.set("H_mm", r.height_m * 1e3);
  j.set("eq2", e);
  j.set("settlement_mm", numbers(col(L, &LevelResult::settlement_m, 1e3)));
  j.set("measured_eq2_settlement_mm", numbers(col(L, &LevelResult::measured_m, 1e3)));
  j.set("settlement_marker_mm", numbers(col(L, &LevelResult::settlement_marker_m, 1e3)));
  j.set("settlement_last_mm", L.back().settlement_m * 1e3);
  j.set("measured_eq2_last_mm", L.back().measured_m * 1e3);
  j.set("settlement_rms_error_mm", r.error.rms_mm);
  j.set("settlement_relative_error", r.error.relative);
  j.set("settlement_max_error_mm", r.error.max_abs_m * 1e3);
  j.set("surface_mm", numbers(col(L, &LevelResult::surface_m, 1e3)));
  j.set("sigma_mid_kPa", numbers(col(L, &LevelResult::sigma_mid_kPa)));
  j.set("M_kPa", numbers(col(L, &LevelResult::M_kPa)));
  j.set("M_sigma_kPa", numbers(col(L, &LevelResult::M_sigma_kPa)));
  j.set("M_eq2_kPa", numbers(col(L, &LevelResult::M_eq2_kPa)));
  j.set("M_secant_kPa", numbers(col(L, &LevelResult::M_secant_kPa)));
  j.set("M_marker_kPa", numbers(col(L, &LevelResult::M_marker_kPa)));
  j.set("modulus_fit_B_kPa", r.modulus_fit.B_kPa);
  j.set("modulus_fit_m", r.modulus_fit.m);
  j.set("eq2_modulus_fit_B_kPa", r.eq2_modulus_fit.B_kPa);
  j.set("eq2_modulus_fit_m", r.eq2_modulus_fit.m);
  j.set("K0", numbers(col(L, &LevelResult::K0)));
  j.set("K0_last", L.back().K0);
  j.set("K0_eq8", K0_eq8);
  j.set("stress_profile_min_depth_mm", kStressProfileMinDepth_m * 1e3);
  j.set("stress_profile_rms_error_rel", numbers(col(L, &LevelResult::stress_error_rel)));
  j.set("stress_profile_rms_error_kPa", numbers(col(L, &LevelResult::stress_error_kPa)));
  j.set("stress_profile_rms_error_rel_last", L.back().stress_error_rel);
  j.set("measure_radius_mm", c.consolidation.measure_radius_m * 1e3);
  j.set("unit_weight_kN_m3", numbers(col(L, &LevelResult::unit_weight_kN_m3)));
  j.set("solid_fraction", numbers(col(L, &LevelResult::solid_fraction)));
  j.set("unbalanced_ratio", numbers(col(L, &LevelResult::ratio)));
  j.set("rest_change_um", numbers(col(L, &LevelResult::rest_change_m, 1e6)));
  std::vector<long> steps;
  for (const LevelResult& x : L) steps.push_back(x.steps);
  j.set("steps", Json::array(std::span<const long>(steps)));
  j.set("seconds", numbers(col(L, &LevelResult::seconds)));
  j.set("specimens", Json::array(r.specimens));
  j.set("total_steps", r.steps);
  j.set("wall_time_s", r.seconds);
  j.set("threads", c.threads);
  write_json(path, j);
}

}  // namespace

namespace {

// What a run works with, fixed at its start: the bed's box (or the column's), the central
// window that measures the surface, the stress-profile circles and the levels that get
// particle files.
struct ConsolidatePlan {
  std::string specimen_path;
  SpecimenInfo info;
  double left = 0, right = 0, top = 0;  // the guard box
  BedWindow win;
  std::vector<double> profile_x;        // the stress-profile circles' centres
  std::set<double> particle_levels;     // fault.g_levels
  double K0_eq8 = 0;
};

// Loads the 1 g bed into `bed`, sets the result's Eq. 2 basis, column and stiffness, and
// checks that the profile circles fit the central part of the bed.
ConsolidatePlan plan_consolidation(const ExperimentConfig& c, const ConsolidateOptions& o,
                                   ConsolidateResult& r, World& bed) {
  const ConsolidationConfig& cc = c.consolidation;
  ConsolidatePlan pl;
  pl.specimen_path =
      o.specimen_path.empty() ? layout::generated_specimen(c.output.dir) : o.specimen_path;
  bed = load_specimen(pl.specimen_path, &pl.info);
  r.stiffness = o.stiffness ? *o.stiffness : depth_stiffness_from(c.contact);
  r.eq2_B_kPa = c.calibration.B_kPa;
  r.eq2_m = c.calibration.m;
  const BedMeasure m0 = measure_bed(
      bed, central_window(pl.info.box_left_m, pl.info.box_right_m, cc.central_fraction));
  r.gamma_kN_m3 = o.eq2_gamma_kN_m3 > 0 ? o.eq2_gamma_kN_m3 : m0.unit_weight_kN_m3;
  r.height_m = o.eq2_height_m > 0 ? o.eq2_height_m : m0.surface_m;
  pl.left = pl.info.box_left_m, pl.right = pl.info.box_right_m;
  r.column_x_m = 0.5 * (pl.left + pl.right);
  r.column_width_m = o.column_width_m;
  if (o.column_width_m > 0) {
    pl.left = r.column_x_m - 0.5 * o.column_width_m;
    pl.right = r.column_x_m + 0.5 * o.column_width_m;
  }
  pl.win = central_window(pl.left, pl.right, cc.central_fraction);
  // the stress-profile columns: profile_columns circles, one diameter apart, centred
  for (int k = 0; k < cc.profile_columns; ++k)
    pl.profile_x.push_back(r.column_x_m +
                           (k - 0.5 * (cc.profile_columns - 1)) * 2.0 * cc.measure_radius_m);
  if (2.0 * cc.measure_radius_m * cc.profile_columns > cc.central_fraction * (pl.right - pl.left) * (1 + 1e-12))
    throw InputError("consolidation.profile_columns = " + std::to_string(cc.profile_columns) +
                     " circles of consolidation.measure_radius_m = " + g_label(cc.measure_radius_m) +
                     " m are wider than the central part of the bed (" +
                     g_label(cc.central_fraction * (pl.right - pl.left)) +
                     " m, consolidation.central_fraction of its width); use fewer or smaller");
  pl.top = 3.0 * pl.info.height_m + 0.05;
  pl.particle_levels = std::set<double>(c.fault.g_levels.begin(), c.fault.g_levels.end());
  pl.K0_eq8 = analysis::k0_from_friction_angle(c.calibration.phi_deg);
  return pl;
}

// A resumed run must be the same run: the levels done so far are the configured ones.
void check_resumed(const LevelState& p, const ConsolidationConfig& cc, const std::string& where,
                   const std::string& dir) {
  if (p.records.size() != p.next_level || p.next_level > cc.g_levels.size())
    throw RunError(where + ": consolidate checkpoint does not match consolidation.g_levels");
  for (std::size_t k = 0; k < p.records.size(); ++k)
    if (p.records[k].g_level != cc.g_levels[k])
      throw RunError(where + ": consolidate checkpoint was made with other g-levels; delete " +
                     dir + " to start over");
}

// The calibration's column: cut from the middle of the bed, walls servoed to the forces the
// cut removed, at the first level.
void cut_and_servo_column(const ExperimentConfig& c, const ConsolidateOptions& o,
                          const ConsolidateResult& r, const ConsolidatePlan& pl, World& w,
                          LevelState& p, const StageContext& ctx) {
  const ColumnCut cut = cut_column(w, r.column_x_m, o.column_width_m, pl.top, c.contact.wall_kn_N_m,
                                   c.contact.wall_ks_N_m, c.contact.wall_friction,
                                   c.contact.wall_rolling_friction);
  if (w.size() < 20)
    throw InputError("calibration.column_width_m = " + g_label(o.column_width_m) + " m leaves " +
                     std::to_string(w.size()) + " disks in the column; make it wider");
  w.set_g_level(c.consolidation.g_levels.front());
  apply_depth_stiffness(w, r.stiffness);
  ServoOptions sv;
  sv.ratio_target = c.specimen.settle_ratio;
  sv.max_steps = c.specimen.settle_max_steps;
  const long steps = servo_column_walls(w, cut, sv, o.stage + " column walls");
  p.column_removed = cut.removed;
  p.column_servo_steps = steps;
  p.column_target_N = 0.5 * (cut.target_left_N + cut.target_right_N);
  std::ostringstream m;
  m.precision(4);
  m << "column " << o.column_width_m * 1e3 << " mm wide: removed " << cut.removed << " disks, "
    << w.size() << " left; walls servoed to " << cut.target_left_N << " and "
    << cut.target_right_N << " N/m in " << steps << " steps";
  ctx.event(o.stage, m.str());
}

// The start of a level: the bed to g, and the level's rest window in steps (a multiple of the
// ratio checks, from this level's first dt), fixed here and kept in the checkpoint.
void start_level(World& w, double g, const ConsolidateResult& r, const SettleOptions& so,
                 const ConsolidationConfig& cc, LevelState& p) {
  set_bed_g_level(w, g, r.stiffness);
  p.started = true;
  p.level_start_step = w.step_count();
  p.rest_window_steps = 0;
  p.rest_last = kNaN;
  if (cc.rest_window_s > 0) {
    const double checks = std::ceil(cc.rest_window_s / (w.dt() * double(so.check_every)));
    p.rest_window_steps = so.check_every * std::max(1L, static_cast<long>(checks));
  }
}

// One level measured at rest: the surface and its settlement, the moduli since the previous
// level (Eq. 1), the stress profile and what it says (K0, the match to gamma N D).
struct LevelMeasure {
  LevelResult L;
  std::vector<StressSample> profile;
};
LevelMeasure measure_level(const ExperimentConfig& c, const ConsolidateResult& r,
                           const ConsolidatePlan& pl, const World& w, double g,
                           const LevelState& p, const SettleResult& sr, double rest_change_m) {
  const ConsolidationConfig& cc = c.consolidation;
  const double H = r.height_m, G = r.gamma_kN_m3;
  const BedMeasure bm = measure_bed(w, pl.win);
  LevelMeasure m;
  LevelResult& L = m.L;
  L.g_level = g;
  L.surface_m = bm.surface_m;
  L.settlement_m = p.records.empty() ? 0.0 : p.records.front().surface_m - bm.surface_m;
  L.marker_y_m = analysis::top_marker_mean_y(w.x(), w.y(), w.tag(), pl.win.x_min_m, pl.win.x_max_m);
  L.settlement_marker_m = p.records.empty() ? 0.0 : p.records.front().marker_y_m - L.marker_y_m;
  L.measured_m = analysis::eq2_settlement_relative_m(g, G, H, r.eq2_B_kPa, r.eq2_m, cc.g_levels.front());
  L.sigma_mid_kPa = analysis::overburden_kPa(G, g, 0.5 * H);
  L.M_kPa = L.M_sigma_kPa = L.M_eq2_kPa = L.M_secant_kPa = L.M_marker_kPa = kNaN;
  if (!p.records.empty()) {
    const auto state = [](const LevelResult& x) {
      return analysis::LevelState{x.sigma_mid_kPa, x.settlement_m, x.measured_m,
                                  x.settlement_marker_m};
    };
    const analysis::LevelModuli mod =
        analysis::level_moduli(state(p.records.front()), state(p.records.back()), state(L), H);
    L.M_sigma_kPa = mod.sigma_kPa;
    L.M_kPa = mod.M_kPa;
    L.M_eq2_kPa = mod.M_eq2_kPa;
    L.M_marker_kPa = mod.M_marker_kPa;
    L.M_secant_kPa = mod.M_secant_kPa;
  }
  L.unit_weight_kN_m3 = bm.unit_weight_kN_m3;
  L.solid_fraction = bm.solid_fraction;
  L.ratio = sr.ratio;
  L.steps = w.step_count() - p.level_start_step;
  L.rest_change_m = p.rest_window_steps > 0 ? rest_change_m : kNaN;

  const std::vector<ContactRecord> contacts = w.contacts();
  const std::vector<double> ys =
      analysis::profile_elevations(bm.surface_m, cc.measure_radius_m, cc.profile_points);
  m.profile = analysis::vertical_stress_profile(
      contacts, w.x(), w.y(), w.radius(), pl.profile_x, ys, cc.measure_radius_m, bm.surface_m,
      bm.unit_weight_kN_m3, g, analysis::StressMethod::PfcCircle);
  const analysis::ProfileSummary ps = analysis::summarize_profile(m.profile, kStressProfileMinDepth_m);
  L.K0 = ps.K0;
  L.stress_error_rel = ps.error_rel;
  L.stress_error_kPa = ps.error_kPa;
  return m;
}

// A level's files: its stress profile, its bed, its particles (at the fault's g-levels and
// the last level), and its line in the log.
void write_level_outputs(const ExperimentConfig& c, const ConsolidateOptions& o,
                         const StageContext& ctx, const ConsolidatePlan& pl, const World& w,
                         const LevelMeasure& m, bool last, long rest_window_steps) {
  const LevelResult& L = m.L;
  const std::string lab = g_label(L.g_level);
  write_profile_csv(ctx.dir + "/stress_profile_" + lab + "g.csv", m.profile);
  if (o.save_specimens) {
    SpecimenInfo si = pl.info;
    si.stage = "consolidate-" + lab + "g";
    si.fingerprint = fingerprint(c);
    si.g_level = L.g_level;
    si.surface_m = L.surface_m;
    save_specimen(ctx.dir + "/" + layout::consolidated_specimen_name(L.g_level), w, si);
  }
  if (o.particles && c.output.vtk && (last || pl.particle_levels.count(L.g_level)))
    write_particles(ctx.dir + "/" + layout::consolidated_particles_stem(L.g_level), w);
  std::ostringstream msg;
  msg.precision(4);
  msg << lab << " g: settlement " << L.settlement_m * 1e3 << " mm (Eq. 2 " << L.measured_m * 1e3
      << " mm), K0 " << L.K0 << ", " << L.steps << " steps";
  if (rest_window_steps > 0)
    msg << " (surface moved " << L.rest_change_m * 1e6 << " um over the last "
        << rest_window_steps << ")";
  ctx.event(o.stage, msg.str());
}

// The run's result from its levels: the settlement curve against Eq. 2 and the power laws
// through the incremental moduli.
void finish_result(ConsolidateResult& r, const LevelState& p, const ConsolidateOptions& o,
                   const World& w) {
  r.levels = p.records;
  r.column_removed = p.column_removed;
  r.column_servo_steps = p.column_servo_steps;
  r.column_target_N = p.column_target_N;
  r.profiles = p.profiles;
  for (const LevelResult& L : r.levels) {
    r.steps += L.steps;
    if (o.save_specimens) r.specimens.push_back(layout::consolidated_specimen_name(L.g_level));
  }
  r.final_state_hash = w.state_hash();
  std::vector<double> num, meas, s, m, me;
  for (std::size_t k = 1; k < r.levels.size(); ++k) {
    num.push_back(r.levels[k].settlement_m);
    meas.push_back(r.levels[k].measured_m);
    s.push_back(r.levels[k].M_sigma_kPa);
    m.push_back(r.levels[k].M_kPa);
    me.push_back(r.levels[k].M_eq2_kPa);
  }
  r.error = analysis::settlement_error(num, meas);
  r.modulus_fit = analysis::fit_modulus_power_law(s, m);
  r.eq2_modulus_fit = analysis::fit_modulus_power_law(s, me);
}

void write_run_outputs(const ExperimentConfig& c, const ConsolidateOptions& o,
                       const StageContext& ctx, const ConsolidatePlan& pl,
                       const ConsolidateResult& r, const World& w) {
  write_level_csv(ctx.dir + "/consolidation.csv", r.levels);
  if (o.figures && c.output.figures) {
    draw_settlement(ctx.dir + "/settlement", r);
    if (r.levels.size() > 1) draw_modulus(ctx.dir + "/modulus", r);
    std::vector<std::size_t> which;
    for (std::size_t k = 0; k < r.levels.size(); ++k)
      if (k == 0 || k + 1 == r.levels.size() || pl.particle_levels.count(r.levels[k].g_level))
        which.push_back(k);
    draw_profiles(ctx.dir + "/stress_profile", r, which, pl.K0_eq8);
  }
  if (o.particles && c.output.vtk)
    draw_bed(ctx.dir + "/bed_" + g_label(r.levels.back().g_level) + "g", w,
             "Bed at " + g_label(r.levels.back().g_level) + " g (" + std::to_string(w.size()) +
                 " disks), marker layers");
}

}  // namespace

ConsolidateResult run_consolidate(const ExperimentConfig& c, const StageContext& ctx,
                                  const ConsolidateOptions& o) {
  const double t0 = wall_seconds();
  std::filesystem::create_directories(ctx.dir);
  const ConsolidationConfig& cc = c.consolidation;
  if (cc.g_levels.empty()) throw InputError("consolidation.g_levels is empty");
  ConsolidateResult r;
  World bed;
  const ConsolidatePlan pl = plan_consolidation(c, o, r, bed);
  const std::string where = ctx.dir + "/" + o.stage;

  const StageProfiler profiler(ctx, o.stage);
  Checkpointer ckpt(ctx, kStage, kStage);
  LevelState p;
  World w;
  if (auto payload = ckpt.load()) {
    p = resume_from<LevelState>(*payload, w, ctx.dir + "/consolidate.ckpt", kStage);
    check_resumed(p, cc, where, ctx.dir);
    ctx.event(o.stage, "resumed at step " + std::to_string(w.step_count()) + ", level " +
                           std::to_string(p.next_level + 1) + " of " + std::to_string(cc.g_levels.size()));
  } else {
    w = std::move(bed);
    if (o.column_width_m > 0) cut_and_servo_column(c, o, r, pl, w, p, ctx);
  }
  w.set_threads(c.threads);
  w.set_profile(profiler.get());
  r.disks = static_cast<long>(w.size());

  SettleOptions so = settle_options(c.specimen, r.stiffness, guard_box(pl.left, pl.right, 0.0, pl.top));
  double level_t0 = wall_seconds() - p.level_seconds;
  auto save_now = [&](bool force) {
    ckpt.maybe([&] {
      p.level_seconds = wall_seconds() - level_t0;
      return checkpoint_payload(p, w);
    }, w.step_count(), force);
  };
  for (std::size_t k = p.next_level; k < cc.g_levels.size(); ++k) {
    const double g = cc.g_levels[k];
    if (!p.started) {
      const Profile::Scope timed(ctx.profile, "level start (g, Eq. 13)");
      start_level(w, g, r, so, cc, p);
      level_t0 = wall_seconds();
    }
    // at rest by the unbalanced-force ratio and, when asked, by the surface over a window
    RestCriterion rest;
    rest.window_steps = p.rest_window_steps;
    rest.tol = cc.rest_tol_m;
    rest.measure = [&pl](const World& ww) { return mean_surface_m(ww, pl.win); };
    rest.last = p.rest_last;
    so.rest = &rest;
    so.stage = o.stage + " " + g_label(g) + " g";
    if (ctx.progress) ctx.progress->begin(so.stage, w.step_count());
    const SettleResult sr = settle(w, so, ctx, [&](long) {
      p.rest_last = rest.last;
      save_now(false);
    });
    if (ctx.progress) ctx.progress->end();
    so.rest = nullptr;
    p.rest_last = rest.last;

    LevelMeasure m = [&] {
      const Profile::Scope timed(ctx.profile, "level measurements (surface, stresses)");
      return measure_level(c, r, pl, w, g, p, sr, rest.change);
    }();
    m.L.seconds = wall_seconds() - level_t0;
    {
      const Profile::Scope timed(ctx.profile, "level files (bed, stress profile)");
      write_level_outputs(c, o, ctx, pl, w, m, k + 1 == cc.g_levels.size(), p.rest_window_steps);
    }
    p.records.push_back(m.L);
    p.profiles.push_back(std::move(m.profile));
    p.next_level = k + 1;
    p.started = false;
    p.level_seconds = 0;
    save_now(true);
  }
  finish_result(r, p, o, w);
  {
    const Profile::Scope timed(ctx.profile, "outputs (files, figures)");
    write_run_outputs(c, o, ctx, pl, r, w);
  }
  r.seconds = wall_seconds() - t0;
  write_summary(ctx.dir + "/summary.json", c, r, pl.specimen_path, pl.K0_eq8);
  // the experiment's own consolidation (not a calibration point, a column or another bed)
  // says it is finished, for the study to reuse
  if (!o.stiffness && o.column_width_m <= 0 && o.specimen_path.empty())
    write_stage_done(ctx.dir, kStage, stage_fingerprint(c, Stage::Consolidate), r);
  ckpt.remove();
  profiler.finish();
  ctx.event(o.stage, "done");
  return r;
}

std::optional<ConsolidateResult> finished_consolidate(const std::string& dir,
                                                      const std::string& fingerprint, std::string* why) {
  return finished_result<ConsolidateResult>(dir, kStage, fingerprint, why);
}

}  // namespace scarp
