#include "experiment/calibrate_strength.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include "analysis/strength_calibration.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "experiment/biaxial.h"
#include "experiment/layout.h"
#include "io/csv.h"
#include "output/plot.h"

namespace scarp {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::vector<double> frictions(const ExperimentConfig& c) {
  return c.calibration.strength_friction_grid.empty()
             ? std::vector<double>{c.contact.friction}
             : c.calibration.strength_friction_grid;
}

// The mean of one measure over a point's tests: NaN, with the reason, when a test lacks it.
double mean_over_tests(const std::vector<double>& v, const std::vector<double>& sigma3_kPa,
                       const char* what, std::vector<std::string>& missing) {
  double s = 0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (!std::isfinite(v[k])) {
      missing.push_back(fmt::format("{}: not measured at sigma3 = {:g} kPa (its summary.json says "
                                    "why)",
                                    what, sigma3_kPa[k]));
      return kNaN;
    }
    s += v[k];
  }
  return v.empty() ? kNaN : s / static_cast<double>(v.size());
}

}  // namespace

void fill_strength_point(const BiaxialResult& b, StrengthPointResult& p) {
  p.disks = b.disks;
  p.solid_fraction = b.solid_fraction;
  p.confining_kPa.clear(), p.peak_friction_deg.clear(), p.critical_friction_deg.clear(),
      p.dilation_deg.clear(), p.missing.clear();
  for (const BiaxialTestResult& t : b.tests) {
    p.confining_kPa.push_back(t.confining_Pa * 1e-3);
    p.peak_friction_deg.push_back(t.peak_friction_deg);
    p.critical_friction_deg.push_back(t.critical_friction_deg);
    p.dilation_deg.push_back(t.dilation_deg_at_peak);
  }
  p.mean_peak_friction_deg =
      mean_over_tests(p.peak_friction_deg, p.confining_kPa, "peak friction angle", p.missing);
  p.mean_critical_friction_deg = mean_over_tests(p.critical_friction_deg, p.confining_kPa,
                                                 "critical-state friction angle", p.missing);
  p.mean_dilation_deg =
      mean_over_tests(p.dilation_deg, p.confining_kPa, "dilation angle", p.missing);
  p.envelope_friction_deg = b.peak_envelope.friction_deg;
  p.envelope_cohesion_kPa = b.peak_envelope.cohesion_Pa * 1e-3;
  if (!b.peak_envelope.missing.empty()) p.missing.push_back("envelope: " + b.peak_envelope.missing);
  p.seconds = b.seconds;
  p.reused = b.specimen_reused && b.tests_reused == static_cast<int>(b.tests.size());
}

namespace {

void write_strength_csv(const std::string& path, const StrengthCalibration& s) {
  std::vector<std::string> cols = {"friction",        "rolling_friction", "phi_peak_deg",
                                   "phi_critical_deg", "dilation_deg",    "envelope_phi_deg",
                                   "envelope_c_kPa",  "solid_fraction",   "disks",
                                   "seconds",         "picked"};
  const std::size_t fixed = cols.size();
  for (double s3 : s.confining_kPa) {
    cols.push_back(fmt::format("phi_peak_{:g}kPa_deg", s3));
    cols.push_back(fmt::format("dilation_{:g}kPa_deg", s3));
  }
  std::vector<std::vector<double>> d(cols.size());
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const StrengthPointResult& p = s.points[k];
    const double row[] = {p.friction,
                          p.rolling_friction,
                          p.mean_peak_friction_deg,
                          p.mean_critical_friction_deg,
                          p.mean_dilation_deg,
                          p.envelope_friction_deg,
                          p.envelope_cohesion_kPa,
                          p.solid_fraction,
                          static_cast<double>(p.disks),
                          p.seconds,
                          s.found && k == s.best ? 1.0 : 0.0};
    for (std::size_t q = 0; q < fixed; ++q) d[q].push_back(row[q]);
    for (std::size_t t = 0; t < s.confining_kPa.size(); ++t) {
      d[fixed + 2 * t].push_back(t < p.peak_friction_deg.size() ? p.peak_friction_deg[t] : kNaN);
      d[fixed + 2 * t + 1].push_back(t < p.dilation_deg.size() ? p.dilation_deg[t] : kNaN);
    }
  }
  write_csv(path, cols, d);
}

// The peak, critical-state and dilation angles against mu_r, one line per friction, with the
// targets (and the peak target's tolerance) and the pick.
void draw_strength(const std::string& stem, const StrengthCalibration& s) {
  plot::Figure fig(480, 0, 2, 1);
  fig.share_x();
  plot::Axes& top = fig.axes(0);
  plot::Axes& bot = fig.axes(1);
  top.title(fmt::format("Strength calibration: biaxial tests at σ3 = {} kPa", [&] {
        std::string t;
        for (double v : s.confining_kPa) t += (t.empty() ? "" : ", ") + fmt::format("{:g}", v);
        return t;
      }()))
      .ylabel("friction angle (°), mean over σ3");
  bot.xlabel("rolling friction μr").ylabel("dilation angle at the peak (°)");
  std::vector<double> mus;
  for (const StrengthPointResult& p : s.points)
    if (std::find(mus.begin(), mus.end(), p.friction) == mus.end()) mus.push_back(p.friction);
  for (std::size_t m = 0; m < mus.size(); ++m) {
    const double mu = mus[m];
    std::vector<const StrengthPointResult*> line;
    for (const StrengthPointResult& p : s.points)
      if (p.friction == mu) line.push_back(&p);
    std::stable_sort(line.begin(), line.end(), [](auto* a, auto* b) {
      return a->rolling_friction < b->rolling_friction;
    });
    std::vector<double> x, peak, cs, psi;
    for (const StrengthPointResult* p : line) {
      x.push_back(p->rolling_friction);
      peak.push_back(p->mean_peak_friction_deg);
      cs.push_back(p->mean_critical_friction_deg);
      psi.push_back(p->mean_dilation_deg);
    }
    const plot::Color col = plot::cycle_color(m);
    top.line(x, peak, {.label = fmt::format("peak, μ = {:g}", mu), .color = col,
                       .marker = plot::Marker::Circle});
    top.line(x, cs, {.label = fmt::format("critical state, μ = {:g}", mu), .color = col,
                     .dash = plot::Dash::Dashed, .marker = plot::Marker::Square});
    bot.line(x, psi, {.label = fmt::format("μ = {:g}", mu), .color = col,
                      .marker = plot::Marker::Circle});
  }
  const plot::Color ref = plot::Color::gray(0.2);
  top.hline(s.target_peak_deg, {.label = fmt::format("target φ′ = {:g}° ± {:g}°", s.target_peak_deg,
                                                     s.tolerance_deg),
                                .color = ref, .dash = plot::Dash::Dotted});
  bot.hline(s.target_dilation_deg, {.label = fmt::format("target ψ = {:g}°", s.target_dilation_deg),
                                    .color = ref, .dash = plot::Dash::Dotted});
  if (s.found) {
    const StrengthPointResult& b = s.points[s.best];
    const std::vector<double> x = {b.rolling_friction}, y = {b.mean_peak_friction_deg},
                              z = {b.mean_dilation_deg};
    const plot::Style pick{.label = "picked", .color = ref, .marker = plot::Marker::Diamond,
                           .marker_size = 10, .hollow = true};
    top.scatter(x, y, pick);
    bot.scatter(x, z, pick);
  }
  top.legend(plot::Loc::LowerRight);
  bot.legend(plot::Loc::LowerRight);
  plot::save(fig, stem);
}

}  // namespace

std::vector<StrengthPointResult> strength_points(const ExperimentConfig& c) {
  std::vector<StrengthPointResult> out;
  for (const double mu : frictions(c))
    for (const double mur : c.calibration.strength_rolling_friction_grid) {
      StrengthPointResult p;
      p.friction = mu;
      p.rolling_friction = mur;
      p.dir = "strength/mu_" + g_label(mu) + "_mur_" + g_label(mur);
      out.push_back(p);
    }
  return out;
}

ExperimentConfig strength_point_config(const ExperimentConfig& c, double friction,
                                       double rolling_friction) {
  ExperimentConfig p = c;
  p.contact.friction = friction;
  p.contact.rolling_friction = rolling_friction;
  p.biaxial.confining_kPa = c.calibration.strength_confining_kPa;
  return p;
}

StrengthCalibration run_strength_calibration(const ExperimentConfig& c, const StageContext& ctx,
                                             bool figures) {
  figures = figures && c.output.figures;
  const CalibrationConfig& cal = c.calibration;
  if (cal.strength_rolling_friction_grid.empty())
    throw InputError("calibration.strength_rolling_friction_grid is empty: no strength to calibrate");
  const double t0 = wall_seconds();
  StrengthCalibration s;
  s.ran = true;
  s.target_peak_deg = cal.phi_deg;
  s.target_dilation_deg = cal.target_dilation_deg;
  s.tolerance_deg = cal.strength_tolerance_deg;
  s.confining_kPa = cal.strength_confining_kPa;
  s.points = strength_points(c);
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    StrengthPointResult& p = s.points[k];
    ctx.event("calibrate", fmt::format("strength point {}/{}: friction {:g}, rolling friction {:g}",
                                       k + 1, s.points.size(), p.friction, p.rolling_friction));
    StageContext pc = ctx;
    pc.dir = ctx.dir + "/" + p.dir;
    ExperimentConfig pcfg = strength_point_config(c, p.friction, p.rolling_friction);
    pcfg.output.figures = figures;
    try {
      fill_strength_point(run_biaxial(pcfg, pc), p);
    } catch (const RunError& e) {
      p.mean_peak_friction_deg = p.mean_critical_friction_deg = p.mean_dilation_deg = kNaN;
      p.envelope_friction_deg = p.envelope_cohesion_kPa = kNaN;
      p.missing = {std::string("the point's biaxial tests did not finish: ") + e.what()};
      ctx.event("calibrate", "strength point " + p.dir + ": " + p.missing.front());
    }
  }
  std::vector<analysis::StrengthPoint> pts;
  for (const StrengthPointResult& p : s.points)
    pts.push_back({p.friction, p.rolling_friction, p.mean_peak_friction_deg, p.mean_dilation_deg});
  const analysis::StrengthPick pick =
      analysis::pick_strength(pts, s.target_peak_deg, s.target_dilation_deg, s.tolerance_deg);
  s.found = pick.found;
  s.best = pick.index;
  s.within_tolerance = pick.within_tolerance;
  s.why = pick.why;
  for (const double mu : frictions(c)) {
    const analysis::Interpolated r = analysis::rolling_friction_for_peak(pts, mu, s.target_peak_deg);
    s.interpolated_friction.push_back(mu);
    s.interpolated_rolling_friction.push_back(r.value);
    s.interpolated_missing.push_back(r.missing);
  }
  std::filesystem::create_directories(ctx.dir + "/strength");
  write_strength_csv(ctx.dir + "/strength/strength.csv", s);
  if (figures) draw_strength(ctx.dir + "/strength/strength", s);
  s.seconds = wall_seconds() - t0;
  ctx.event("calibrate", "strength: " + (s.found ? "picked " + s.why : s.why));
  return s;
}

}  // namespace scarp
