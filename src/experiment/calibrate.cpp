#include "experiment/calibrate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <sstream>
#include <fmt/format.h>

#include "analysis/bulk.h"
#include "analysis/calibration.h"
#include "analysis/profile.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "config/experiment_toml.h"
#include "experiment/consolidate.h"
#include "experiment/done.h"
#include "experiment/records.h"
#include "experiment/bed.h"
#include "experiment/generate.h"
#include "experiment/layout.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/csv.h"
#include "io/measured_data.h"
#include "output/json.h"
#include "output/plot.h"

// The calibration stage's records (io/record.h), each described once.
namespace scarp {
namespace {
// A finished pair's consolidation, as pair_result.csv gives it (settlements in mm, so that a
// pair read back gives the numbers a fresh one gives, bit for bit).
struct PairRecord {
  std::vector<double> g_level, settlement_mm, steps, seconds, settlement_marker_mm;
};
}  // namespace
}  // namespace scarp

template <>
struct scarp::record::Fields<scarp::PairRecord> {
  static constexpr const char* name = "calibrate-pair";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("g_level", r.g_level);
    f("settlement_mm", r.settlement_mm);
    f("steps", r.steps);
    f("seconds", r.seconds);
    f("settlement_marker_mm", r.settlement_marker_mm);
  }
};
template <>
struct scarp::record::Fields<scarp::AnalyticCalibration> {
  static constexpr const char* name = "calibrate-analytic";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("phi_deg", r.phi_deg);
    f("K0_eq8", r.K0_eq8);
    f("nu_eq9", r.nu_eq9);
    f("kn_over_ks_eq7", r.kn_over_ks_eq7);
    f("kn_over_ks_used", r.kn_over_ks_used);
    f("nu_used", r.nu_used);
    f("K0_used", r.K0_used);
    f("mean_radius_m", r.mean_radius_m);
    f("coordination", r.coordination);
    f("area_per_disk_m2", r.area_per_disk_m2);
    f("contact_kn_N_m", r.contact_kn_N_m);
    f("E_kPa", r.E_kPa);
    f("G_kPa", r.G_kPa);
    f("M_eq1_kPa", r.M_eq1_kPa);
    f("M_eq10_kPa", r.M_eq10_kPa);
    f("sigma_ref_kPa", r.sigma_ref_kPa);
    f("M_eq2_ref_kPa", r.M_eq2_ref_kPa);
    f("lines", r.lines);
  }
};
template <>
struct scarp::record::Fields<scarp::analysis::Eq2Fit> {
  static constexpr const char* name = "eq2-fit";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("ok", r.ok);
    f("B_kPa", r.B_kPa);
    f("m", r.m);
    f("rms_m", r.rms_m);
  }
};
template <>
struct scarp::record::Fields<scarp::CalibrationPair> {
  static constexpr const char* name = "calibration-pair";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("kn0_N_m", r.kn0_N_m);
    f("m", r.m);
    f("kn0_sweep", r.kn0_sweep);
    f("m_sweep", r.m_sweep);
    f("dir", r.dir);
    f("g_levels", r.g_levels);
    f("settlement_m", r.settlement_m);
    f("settlement_marker_m", r.settlement_marker_m);
    f("steps", r.steps);
    f("seconds", r.seconds);
    f("reused", r.reused);
    f("error", r.error);
    f("marker_error", r.marker_error);
  }
};
template <>
struct scarp::record::Fields<scarp::CalibrateResult> {
  static constexpr const char* name = "calibrate-result";
  template <class S, class F>
  static void each(S& r, F&& f) {
    f("stiffness", r.stiffness);
    f("analytic", r.analytic);
    f("measured_source", r.measured_source);
    f("measured_g", r.measured_g);
    f("measured_settlement_m", r.measured_settlement_m);
    f("fit", r.fit);
    f("gamma_kN_m3", r.gamma_kN_m3);
    f("height_m", r.height_m);
    f("column_width_m", r.column_width_m);
    f("pairs", r.pairs);
    f("best", r.best);
    f("best_by_marker", r.best_by_marker);
    f("strength", r.strength);
    f("seconds", r.seconds);
  }
};

namespace scarp {

AnalyticCalibration analytic_calibration(const ExperimentConfig& c, double mean_radius_m,
                                         double coordination, double area_per_disk_m2,
                                         double gamma_kN_m3) {
  namespace A = analysis;
  AnalyticCalibration a;
  a.phi_deg = c.calibration.phi_deg;
  a.K0_eq8 = A::k0_from_friction_angle(a.phi_deg);
  a.nu_eq9 = A::poisson_from_k0(a.K0_eq8);
  a.kn_over_ks_eq7 = A::stiffness_ratio_from_poisson(a.nu_eq9);
  a.kn_over_ks_used = c.contact.kn_over_ks;
  a.nu_used = A::poisson_from_stiffness_ratio(a.kn_over_ks_used);
  a.K0_used = A::k0_from_poisson(a.nu_used);
  a.mean_radius_m = mean_radius_m;
  a.coordination = coordination;
  a.area_per_disk_m2 = area_per_disk_m2;
  a.contact_kn_N_m = 0.5 * c.contact.kn0_N_m;
  const double ks = a.contact_kn_N_m / a.kn_over_ks_used;
  const double V = area_per_disk_m2 * 1.0;  // unit thickness
  a.E_kPa = 1e-3 * A::yimsiri_soga_E_Pa(mean_radius_m, coordination, V, a.contact_kn_N_m, ks);
  a.G_kPa = 1e-3 * A::yimsiri_soga_G_Pa(mean_radius_m, coordination, V, a.contact_kn_N_m, ks);
  a.M_eq1_kPa = A::constrained_modulus_from_E(a.E_kPa, a.nu_used);
  a.M_eq10_kPa = A::paper_numerical_modulus(a.E_kPa, a.nu_used);
  a.sigma_ref_kPa = A::overburden_kPa(gamma_kN_m3, 1.0, c.contact.reference_depth_m);
  a.M_eq2_ref_kPa = A::eq2_modulus_kPa(a.sigma_ref_kPa, c.calibration.B_kPa, c.calibration.m);

  auto& L = a.lines;
  L.push_back("Analytic calibration (paper Eqs. 5-10, MODEL.md section 7)");
  L.push_back("  Eq. 8    K0 = 0.95 - sin(phi') = 0.95 - sin(" + fmt::format("{:g}", a.phi_deg) +
              " deg) = " + fmt::format("{:.4f}", a.K0_eq8) + "   (paper: 0.294)");
  L.push_back("  Eq. 9-b  nu = K0 / (1 + K0) = " + fmt::format("{:.4f}", a.nu_eq9) + "   (paper: 0.227)");
  L.push_back("  Eq. 7    Kn/Ks = (1 + 3 nu) / (1 - 2 nu) = " + fmt::format("{:.3f}", a.kn_over_ks_eq7) +
              "   (paper: 3.07, rounded to 3)");
  L.push_back("  in use   contact.kn_over_ks = " + fmt::format("{:g}", a.kn_over_ks_used) +
              "  ->  nu = " + fmt::format("{:.4f}", a.nu_used) + " (Eq. 7), K0 = nu / (1 - nu) = " +
              fmt::format("{:.4f}", a.K0_used) + " (Eq. 9-a)");
  if (coordination > 0 && area_per_disk_m2 > 0) {
    L.push_back("  Eqs. 5, 6 (Yimsiri & Soga) for the bed: mean radius " +
                fmt::format("{:.3f}", mean_radius_m * 1e3) + " mm, coordination " +
                fmt::format("{:.2f}", coordination) + ", area per disk " +
                fmt::format("{:.2f}", area_per_disk_m2 * 1e6) + " mm^2, contact Kn = Kn0/2 = " +
                fmt::format("{:.3g}", a.contact_kn_N_m) + " N/m:");
    L.push_back("           E = " + fmt::format("{:.0f}", a.E_kPa) + " kPa, G = " + fmt::format("{:.0f}", a.G_kPa) +
                " kPa, M = " + fmt::format("{:.0f}", a.M_eq1_kPa) + " kPa (Eq. 1), " +
                fmt::format("{:.0f}", a.M_eq10_kPa) + " kPa (Eq. 10)");
    L.push_back("           measured (Eq. 2) at the reference stress " +
                fmt::format("{:.3f}", a.sigma_ref_kPa) + " kPa (1 g, depth " +
                fmt::format("{:g}", c.contact.reference_depth_m * 1e3) + " mm): M = " +
                fmt::format("{:.0f}", a.M_eq2_ref_kPa) + " kPa");
  }
  return a;
}

std::vector<CalibrationPair> calibration_pairs(const CalibrationConfig& cal) {
  std::vector<CalibrationPair> out;
  auto add = [&](double kn0, double m, bool kn0_sweep) {
    for (CalibrationPair& p : out)
      if (p.kn0_N_m == kn0 && p.m == m) {
        (kn0_sweep ? p.kn0_sweep : p.m_sweep) = true;
        return;
      }
    CalibrationPair p;
    p.kn0_N_m = kn0;
    p.m = m;
    p.kn0_sweep = kn0_sweep;
    p.m_sweep = !kn0_sweep;
    p.dir = "pairs/kn0_" + g_label(kn0 / 1e6) + "MN_m_" + g_label(m);
    out.push_back(p);
  };
  for (double k : cal.kn0_grid_N_m) add(k, cal.m_for_kn0_sweep, true);
  for (double m : cal.m_grid) add(cal.kn0_for_m_sweep, m, false);
  return out;
}

namespace {

constexpr const char* kStage = "calibrate";
constexpr const char* kPairStage = "calibrate-pair";

// What a pair's consolidation depends on: the bed, the consolidation's settings, the
// calibration's column and the pair (not what it is compared with: the measured curve).
std::string pair_fingerprint(const ExperimentConfig& c, const CalibrationPair& p) {
  ExperimentConfig k = c;
  k.calibration = CalibrationConfig{};
  k.calibration.column_width_m = c.calibration.column_width_m;
  return stage_fingerprint(k, Stage::Consolidate) + fmt::format(" kn0 {} m {}", p.kn0_N_m, p.m);
}

// The pair's numbers from its record (mm to m as they were read from pair_result.csv).
void fill_pair(const PairRecord& q, CalibrationPair& p) {
  p.g_levels = q.g_level;
  p.settlement_m.clear();
  for (double s : q.settlement_mm) p.settlement_m.push_back(s * 1e-3);
  p.settlement_marker_m.clear();
  for (double s : q.settlement_marker_mm) p.settlement_marker_m.push_back(s * 1e-3);
  p.steps = 0;
  p.seconds = 0;
  for (double s : q.steps) p.steps += static_cast<long>(s);
  for (double s : q.seconds) p.seconds += s;
}

// Writes pair_result.csv (for the reader) and the pair's done-manifest (for a rerun).
PairRecord pair_record(const ConsolidateResult& r) {
  PairRecord q;
  bool markers = true;
  for (const LevelResult& L : r.levels) {
    q.g_level.push_back(L.g_level);
    q.settlement_mm.push_back(L.settlement_m * 1e3);
    q.steps.push_back(static_cast<double>(L.steps));
    q.seconds.push_back(L.seconds);
    q.settlement_marker_mm.push_back(L.settlement_marker_m * 1e3);
    markers = markers && std::isfinite(L.settlement_marker_m);
  }
  if (!markers) q.settlement_marker_mm.clear();
  return q;
}
void write_pair_result(const std::string& path, const PairRecord& q) {
  if (!q.settlement_marker_mm.empty())
    write_csv(path, {"g_level", "settlement_mm", "steps", "seconds", "settlement_marker_mm"},
              {q.g_level, q.settlement_mm, q.steps, q.seconds, q.settlement_marker_mm});
  else
    write_csv(path, {"g_level", "settlement_mm", "steps", "seconds"},
              {q.g_level, q.settlement_mm, q.steps, q.seconds});
}

// The DEM curve at the measured g-levels after the reference (inside its range).
analysis::CurveError compare(const std::vector<double>& g, const std::vector<double>& s,
                             const std::vector<double>& mg, const std::vector<double>& ms,
                             double g_ref) {
  std::vector<double> num, meas;
  if (s.size() != g.size()) return analysis::settlement_error(num, meas);
  for (std::size_t k = 0; k < mg.size(); ++k) {
    if (!(mg[k] > g_ref + 1e-9)) continue;
    const double v = analysis::interpolate(g, s, mg[k]);
    if (!std::isfinite(v)) continue;
    num.push_back(v);
    meas.push_back(ms[k]);
  }
  return analysis::settlement_error(num, meas);
}

plot::Style style(const std::string& label, plot::Marker mk, plot::Dash dash = plot::Dash::Solid,
                  std::optional<plot::Color> color = {}) {
  plot::Style s;
  s.label = label;
  s.marker = mk;
  s.dash = dash;
  s.color = color;
  return s;
}

std::string kn0_text(double kn0) { return fmt::format("{:.3g}", kn0 / 1e7) + "e7 N/m"; }

void draw_sweep(const std::string& stem, const CalibrateResult& r, bool kn0_sweep,
                const std::string& title, const ExperimentConfig& c) {
  plot::Figure fig(480);
  plot::Axes& ax = fig.axes();
  const double g0 = c.consolidation.g_levels.front();
  ax.title(title).xlabel("g-level N (g)").ylabel("settlement since " + g_label(g0) + " g (mm)");
  std::vector<double> mmm;
  for (double s : r.measured_settlement_m) mmm.push_back(s * 1e3);
  if (r.measured_source == "eq2") {
    ax.line(r.measured_g, mmm,
            style("measured (Eq. 2, B " + g_label(c.calibration.B_kPa) + " kPa, m " +
                      g_label(c.calibration.m) + ")",
                  plot::Marker::None, plot::Dash::Dashed, plot::Color::gray(0.15)));
  } else {
    plot::Style s = style("measured", plot::Marker::Square, plot::Dash::Solid,
                          plot::Color::gray(0.15));
    s.marker_size = 6;
    ax.scatter(r.measured_g, mmm, s);
  }
  std::vector<std::size_t> order;  // the sweep's pairs by the swept parameter
  for (std::size_t k = 0; k < r.pairs.size(); ++k)
    if (kn0_sweep ? r.pairs[k].kn0_sweep : r.pairs[k].m_sweep) order.push_back(k);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return kn0_sweep ? r.pairs[a].kn0_N_m < r.pairs[b].kn0_N_m : r.pairs[a].m < r.pairs[b].m;
  });
  for (std::size_t k : order) {
    const CalibrationPair& p = r.pairs[k];
    std::vector<double> s;
    for (double v : p.settlement_m) s.push_back(v * 1e3);
    std::string lab = kn0_sweep ? "Kn0 " + kn0_text(p.kn0_N_m) : "m " + g_label(p.m);
    if (k == r.best) lab += " (best)";
    plot::Style st = style(lab, plot::Marker::Circle);
    if (k == r.best) st.width = 2.5;
    ax.line(p.g_levels, s, st);
  }
  ax.ylim(0, NAN).legend(plot::Loc::UpperLeft);
  plot::save(fig, stem);
}

void draw_measured_fit(const std::string& stem, const CalibrateResult& r, double g0) {
  plot::Figure fig(720, 0, 1, 2);
  plot::Axes& a = fig.axes(0, 0);
  plot::Axes& b = fig.axes(0, 1);
  const double G = r.gamma_kN_m3, H = r.height_m;
  a.title("Measured settlement (cf. paper Fig. 6)")
      .xlabel("overburden at mid-depth σ′v (kPa)")
      .ylabel("settlement since " + g_label(g0) + " g (mm)");
  b.title("Constrained modulus (cf. paper Fig. 7)")
      .xlabel("σ′v (kPa)")
      .ylabel("M (kPa)")
      .xscale(plot::Scale::Log)
      .yscale(plot::Scale::Log);
  std::vector<double> sx, sy, Ms;
  const double s_ref = analysis::eq2_settlement_m(g0, G, H, r.fit.B_kPa, r.fit.m);
  for (std::size_t k = 0; k < r.measured_g.size(); ++k) {
    const double sig = analysis::overburden_kPa(G, r.measured_g[k], 0.5 * H);
    sx.push_back(sig);
    sy.push_back(r.measured_settlement_m[k] * 1e3);
    // Eq. 1 with the strain since zero stress: the measured part plus the fit's part up to g0
    Ms.push_back(sig / ((r.measured_settlement_m[k] + s_ref) / H));
  }
  a.scatter(sx, sy, style("measured", plot::Marker::Square, plot::Dash::Solid,
                          plot::Color::gray(0.15)));
  b.scatter(sx, Ms, style("measured, ε from the data + the fit below " + g_label(g0) + " g",
                          plot::Marker::Square, plot::Dash::Solid, plot::Color::gray(0.15)));
  if (r.fit.ok) {
    std::vector<double> fx, fy, mx, my;
    const double gmax = r.measured_g.empty() ? g0 : r.measured_g.back();
    for (int k = 0; k <= 100; ++k) {
      const double g = g0 + (gmax - g0) * k / 100.0;
      fx.push_back(analysis::overburden_kPa(G, g, 0.5 * H));
      fy.push_back(1e3 * analysis::eq2_settlement_relative_m(g, G, H, r.fit.B_kPa, r.fit.m, g0));
      mx.push_back(fx.back());
      my.push_back(analysis::eq2_modulus_kPa(fx.back(), r.fit.B_kPa, r.fit.m));
    }
    const std::string lab =
        "Eq. 2 fit: B " + fmt::format("{:.0f}", r.fit.B_kPa) + " kPa, m " + fmt::format("{:.3f}", r.fit.m);
    a.line(fx, fy, style(lab, plot::Marker::None, plot::Dash::Dashed));
    b.line(mx, my, style(lab, plot::Marker::None, plot::Dash::Dashed));
  }
  a.ylim(0, NAN).legend(plot::Loc::UpperLeft);
  b.legend(plot::Loc::LowerRight);
  plot::save(fig, stem);
}

Json numbers(const std::vector<double>& v, double scale = 1.0) {
  std::vector<double> s;
  for (double x : v) s.push_back(x * scale);
  return Json::array(std::span<const double>(s));
}

}  // namespace

namespace {

// The bed's unit weight and height (the Eq. 2 basis) and the analytic calibration (Eqs. 5-10)
// from its disks.
void measure_bed_basis(const ExperimentConfig& c, const std::string& spath, CalibrateResult& r) {
  SpecimenInfo info;
  const World bed = load_specimen(spath, &info);
  const BedMeasure bm = measure_bed(
      bed, central_window(info.box_left_m, info.box_right_m, c.consolidation.central_fraction));
  r.gamma_kN_m3 = bm.unit_weight_kN_m3;
  r.height_m = bm.surface_m;
  double rs = 0, area = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    rs += bed.radius()[i];
    area += std::numbers::pi * bed.radius()[i] * bed.radius()[i];
  }
  const double n = static_cast<double>(bed.size());
  const double a_per = bm.solid_fraction > 0 && n > 0 ? area / n / bm.solid_fraction : 0.0;
  r.analytic = analytic_calibration(c, n > 0 ? rs / n : 0.0, bm.coordination, a_per,
                                    r.gamma_kN_m3);
}

// The curve the pairs are compared with: Eq. 2 with calibration.B_kPa and m, or the measured
// CSV (and Eq. 2 fitted to it).
void measured_curve(const ExperimentConfig& c, CalibrateResult& r) {
  const CalibrationConfig& cal = c.calibration;
  const std::vector<double>& G = c.consolidation.g_levels;
  const double g0 = G.front();
  if (cal.measured_csv.empty()) {
    r.measured_source = "eq2";
    r.measured_g = G;
    for (double g : G)
      r.measured_settlement_m.push_back(analysis::eq2_settlement_relative_m(
          g, r.gamma_kN_m3, r.height_m, cal.B_kPa, cal.m, g0));
  } else {
    r.measured_source = cal.measured_csv;
    const MeasuredSettlements m = read_measured_settlements(cal.measured_csv);
    r.measured_g = m.g_level;
    for (double s : m.settlement_mm) r.measured_settlement_m.push_back(s * 1e-3);
    r.fit = analysis::fit_eq2(r.measured_g, r.measured_settlement_m, r.gamma_kN_m3, r.height_m, g0);
  }
}

// One pair: read back when its manifest says it was made for this bed and consolidation, else
// a consolidation of the bed (or its column) with the pair's Eq. 13 law.
void run_pair(const ExperimentConfig& c, const StageContext& ctx, const std::string& spath,
              const CalibrateResult& r, std::size_t k, CalibrationPair& p) {
  StageContext pc = ctx;
  pc.dir = ctx.dir + "/" + p.dir;
  const std::string what = "pair " + std::to_string(k + 1) + "/" + std::to_string(r.pairs.size()) +
                           ": Kn0 " + kn0_text(p.kn0_N_m) + ", m " + g_label(p.m);
  const std::string pfp = pair_fingerprint(c, p);
  if (const auto done = finished_result<PairRecord>(pc.dir, kPairStage, pfp)) {
    fill_pair(*done, p);
    p.reused = true;
    ctx.event("calibrate", what + ": finished earlier, read back");
    return;
  }
  ctx.event("calibrate", what);
  ConsolidateOptions co;
  co.specimen_path = spath;
  DepthStiffness law = depth_stiffness_from(c.contact);
  law.kn0 = p.kn0_N_m;
  law.exponent = p.m;
  co.stiffness = law;
  co.column_width_m = c.calibration.column_width_m;
  co.eq2_gamma_kN_m3 = r.gamma_kN_m3;
  co.eq2_height_m = r.height_m;
  co.save_specimens = false;
  co.figures = false;
  co.particles = false;
  co.stage = "calibrate " + p.dir.substr(6);
  const PairRecord q = pair_record(run_consolidate(c, pc, co));
  write_pair_result(pc.dir + "/pair_result.csv", q);
  write_stage_done(pc.dir, kPairStage, pfp, q);
  fill_pair(q, p);
  p.seconds = 0;
  for (double sec : q.seconds) p.seconds += sec;
}

// The best pair by the surface's RMS error and, when every pair has marker layers, by the top
// marker layer's (the first of equals wins).
void pick_best(CalibrateResult& r) {
  for (std::size_t k = 1; k < r.pairs.size(); ++k)
    if (r.pairs[k].error.rms_m < r.pairs[r.best].error.rms_m) r.best = k;
  r.best_by_marker = r.best;
  bool markers = true;
  for (const CalibrationPair& p : r.pairs) markers = markers && p.marker_error.points > 0;
  if (!markers) return;
  r.best_by_marker = 0;
  for (std::size_t k = 1; k < r.pairs.size(); ++k)
    if (r.pairs[k].marker_error.rms_m < r.pairs[r.best_by_marker].marker_error.rms_m)
      r.best_by_marker = k;
}

void write_sweep_csv(const std::string& path, const CalibrateResult& r, const std::vector<double>& G) {
  std::vector<std::string> cols = {"kn0_N_m",      "m",         "kn0_sweep",
                                   "m_sweep",      "rms_error_mm", "relative_error",
                                   "max_error_mm", "steps",     "seconds",
                                   "rms_error_marker_mm"};
  std::vector<std::vector<double>> data(cols.size());
  for (double g : G) cols.push_back("settlement_" + g_label(g) + "g_mm");
  data.resize(cols.size());
  for (const CalibrationPair& p : r.pairs) {
    data[0].push_back(p.kn0_N_m);
    data[1].push_back(p.m);
    data[2].push_back(p.kn0_sweep ? 1 : 0);
    data[3].push_back(p.m_sweep ? 1 : 0);
    data[4].push_back(p.error.rms_mm);
    data[5].push_back(p.error.relative);
    data[6].push_back(p.error.max_abs_m * 1e3);
    data[7].push_back(static_cast<double>(p.steps));
    data[8].push_back(p.seconds);
    data[9].push_back(p.marker_error.rms_mm);
    for (std::size_t q = 0; q < G.size(); ++q) data[10 + q].push_back(p.settlement_m[q] * 1e3);
  }
  write_csv(path, cols, data);
}

// The stiffness part's keys of summary.json (docs/outputs.md).
void stiffness_summary_json(Json& j, const ExperimentConfig& c, const CalibrateResult& r,
                            const std::string& spath) {
  const CalibrationConfig& cal = c.calibration;
  const std::vector<double>& G = c.consolidation.g_levels;
  const AnalyticCalibration& a = r.analytic;
  j.set("specimen_in", spath);
  Json an = Json::object();
  an.set("phi_deg", a.phi_deg);
  an.set("K0_eq8", a.K0_eq8);
  an.set("nu_eq9b", a.nu_eq9);
  an.set("kn_over_ks_eq7", a.kn_over_ks_eq7);
  an.set("kn_over_ks_used", a.kn_over_ks_used);
  an.set("nu_from_used_ratio", a.nu_used);
  an.set("K0_from_used_ratio", a.K0_used);
  an.set("mean_radius_mm", a.mean_radius_m * 1e3);
  an.set("coordination", a.coordination);
  an.set("area_per_disk_mm2", a.area_per_disk_m2 * 1e6);
  an.set("contact_kn_N_m", a.contact_kn_N_m);
  an.set("E_eq5_kPa", a.E_kPa);
  an.set("G_eq6_kPa", a.G_kPa);
  an.set("M_eq1_kPa", a.M_eq1_kPa);
  an.set("M_eq10_kPa", a.M_eq10_kPa);
  an.set("sigma_ref_kPa", a.sigma_ref_kPa);
  an.set("M_eq2_at_sigma_ref_kPa", a.M_eq2_ref_kPa);
  j.set("analytic", an);
  Json me = Json::object();
  me.set("source", r.measured_source);
  me.set("g_levels", numbers(r.measured_g));
  me.set("settlement_mm", numbers(r.measured_settlement_m, 1e3));
  me.set("gamma_kN_m3", r.gamma_kN_m3);
  me.set("H_mm", r.height_m * 1e3);
  if (r.measured_source == "eq2") {
    me.set("B_kPa", cal.B_kPa);
    me.set("m", cal.m);
  } else {
    me.set("fit_ok", r.fit.ok);
    me.set("fit_B_kPa", r.fit.B_kPa);
    me.set("fit_m", r.fit.m);
    me.set("fit_rms_mm", r.fit.rms_m * 1e3);
  }
  j.set("measured", me);
  j.set("column_width_mm", r.column_width_m * 1e3);
  j.set("bed", r.column_width_m > 0
                   ? "a column " + g_label(r.column_width_m * 1e3) +
                         " mm wide cut from the middle of the bed, between walls"
                   : std::string("the full bed"));
  j.set("g_levels", numbers(G));
  Json ps = Json::array();
  for (const CalibrationPair& p : r.pairs) {
    Json q = Json::object();
    q.set("kn0_N_m", p.kn0_N_m);
    q.set("m", p.m);
    q.set("kn0_sweep", p.kn0_sweep);
    q.set("m_sweep", p.m_sweep);
    q.set("dir", p.dir);
    q.set("settlement_mm", numbers(p.settlement_m, 1e3));
    q.set("rms_error_mm", p.error.rms_mm);
    q.set("relative_error", p.error.relative);
    q.set("max_error_mm", p.error.max_abs_m * 1e3);
    q.set("points", static_cast<long>(p.error.points));
    q.set("settlement_marker_mm", numbers(p.settlement_marker_m, 1e3));
    q.set("rms_error_marker_mm", p.marker_error.rms_mm);
    q.set("steps", p.steps);
    q.set("seconds", p.seconds);
    q.set("reused", p.reused);
    ps.push(q);
  }
  j.set("pairs", ps);
  const CalibrationPair& b = r.pairs[r.best];
  Json best = Json::object();
  best.set("kn0_N_m", b.kn0_N_m);
  best.set("m", b.m);
  best.set("rms_error_mm", b.error.rms_mm);
  best.set("relative_error", b.error.relative);
  j.set("best", best);
  const CalibrationPair& bm = r.pairs[r.best_by_marker];
  j.set("best_by_marker", Json::object({{"kn0_N_m", bm.kn0_N_m},
                                        {"m", bm.m},
                                        {"rms_error_marker_mm", bm.marker_error.rms_mm}}));
  j.set("paper_best", Json::object({{"kn0_N_m", 0.5e7}, {"m", 0.4}}));
}

Json strength_summary_json(const StrengthCalibration& s) {
  Json j = Json::object();
  j.set("target_peak_friction_deg", s.target_peak_deg);
  j.set("target_dilation_deg", s.target_dilation_deg);
  j.set("tolerance_deg", s.tolerance_deg);
  j.set("confining_kPa", numbers(s.confining_kPa));
  Json ps = Json::array();
  for (const StrengthPointResult& p : s.points) {
    Json q = Json::object();
    q.set("friction", p.friction).set("rolling_friction", p.rolling_friction).set("dir", p.dir);
    q.set("disks", p.disks).set("solid_fraction", p.solid_fraction);
    q.set("peak_friction_deg", p.mean_peak_friction_deg);
    q.set("critical_friction_deg", p.mean_critical_friction_deg);
    q.set("dilation_deg", p.mean_dilation_deg);
    q.set("peak_friction_deg_by_test", numbers(p.peak_friction_deg));
    q.set("critical_friction_deg_by_test", numbers(p.critical_friction_deg));
    q.set("dilation_deg_by_test", numbers(p.dilation_deg));
    q.set("envelope_friction_deg", p.envelope_friction_deg);
    q.set("envelope_cohesion_kPa", p.envelope_cohesion_kPa);
    q.set("seconds", p.seconds).set("reused", p.reused);
    if (!p.missing.empty()) q.set("missing", Json::array(p.missing));
    ps.push(q);
  }
  j.set("points", ps);
  if (s.found) {
    const StrengthPointResult& b = s.points[s.best];
    j.set("picked", Json::object({{"friction", b.friction},
                                  {"rolling_friction", b.rolling_friction},
                                  {"peak_friction_deg", b.mean_peak_friction_deg},
                                  {"dilation_deg", b.mean_dilation_deg},
                                  {"within_tolerance", s.within_tolerance}}));
  } else {
    j.set("picked", Json());
  }
  j.set("rule", s.why);
  Json in = Json::array();
  for (std::size_t k = 0; k < s.interpolated_friction.size(); ++k) {
    Json q = Json::object();
    q.set("friction", s.interpolated_friction[k]);
    q.set("rolling_friction_for_target", s.interpolated_rolling_friction[k]);
    if (!s.interpolated_missing[k].empty()) q.set("missing", s.interpolated_missing[k]);
    in.push(q);
  }
  j.set("rolling_friction_for_target_peak", in);
  j.set("wall_time_s", s.seconds);
  return j;
}

Json calibrate_summary_json(const ExperimentConfig& c, const CalibrateResult& r,
                            const std::string& spath) {
  Json j = Json::object();
  j.set("stage", "calibrate");
  std::vector<std::string> parts;
  if (r.stiffness) parts.push_back("stiffness");
  if (r.strength.ran) parts.push_back("strength");
  j.set("parts", Json::array(parts));
  if (r.stiffness) stiffness_summary_json(j, c, r, spath);
  if (r.strength.ran) j.set("strength", strength_summary_json(r.strength));
  j.set("wall_time_s", r.seconds);
  j.set("threads", c.threads);
  return j;
}

}  // namespace

namespace {

// The stiffness part: the analytic chain, then the Kn0 and m sweeps against the measured curve.
void run_stiffness(const ExperimentConfig& c, const StageContext& ctx, const std::string& spath,
                   bool figures, CalibrateResult& r) {
  const CalibrationConfig& cal = c.calibration;
  const std::vector<double>& G = c.consolidation.g_levels;
  const double g0 = G.front();
  r.stiffness = true;
  r.column_width_m = cal.column_width_m;
  measure_bed_basis(c, spath, r);
  {
    std::string text;
    for (const std::string& l : r.analytic.lines) text += l + "\n";
    write_file_atomic(ctx.dir + "/analytic.txt", text);
  }
  measured_curve(c, r);
  {
    std::vector<double> s;
    for (double v : r.measured_settlement_m) s.push_back(v * 1e3);
    write_csv(ctx.dir + "/measured.csv", {"g_level", "settlement_mm"}, {r.measured_g, s});
  }
  r.pairs = calibration_pairs(cal);
  for (std::size_t k = 0; k < r.pairs.size(); ++k) {
    CalibrationPair& p = r.pairs[k];
    run_pair(c, ctx, spath, r, k, p);
    p.error = compare(p.g_levels, p.settlement_m, r.measured_g, r.measured_settlement_m, g0);
    p.marker_error =
        compare(p.g_levels, p.settlement_marker_m, r.measured_g, r.measured_settlement_m, g0);
  }
  pick_best(r);
  write_sweep_csv(ctx.dir + "/sweep.csv", r, G);
  if (figures) {
    draw_sweep(ctx.dir + "/settlement_kn0", r, true,
               "Kn0 sweep at m " + g_label(cal.m_for_kn0_sweep) + " (cf. paper Fig. 15)", c);
    draw_sweep(ctx.dir + "/settlement_m", r, false,
               "m sweep at Kn0 " + kn0_text(cal.kn0_for_m_sweep) + " (cf. paper Fig. 16)", c);
    if (r.measured_source != "eq2") draw_measured_fit(ctx.dir + "/measured_fit", r, g0);
  }
  const CalibrationPair& b = r.pairs[r.best];
  ctx.event("calibrate", "best: Kn0 " + kn0_text(b.kn0_N_m) + ", m " + g_label(b.m) + ", RMS " +
                             fmt::format("{:.4f}", b.error.rms_mm) + " mm");
}

}  // namespace

std::string calibrate_fingerprint(const ExperimentConfig& c, const CalibrateOptions& o) {
  const std::string fp = stage_fingerprint(c, Stage::Calibrate);
  // (without a strength grid, "both" runs the stiffness part alone: the same calibration)
  if (c.calibration.strength_rolling_friction_grid.empty() || (o.stiffness && o.strength)) return fp;
  return fp + (o.stiffness ? " part stiffness" : " part strength");
}

CalibrateResult run_calibrate(const ExperimentConfig& c, const StageContext& ctx,
                              const CalibrateOptions& o) {
  const double t0 = wall_seconds();
  if (c.consolidation.g_levels.empty()) throw InputError("consolidation.g_levels is empty");
  const bool strength = o.strength && !c.calibration.strength_rolling_friction_grid.empty();
  if (!o.stiffness && !strength)
    throw InputError(o.strength ? "calibration.strength_rolling_friction_grid is empty: the "
                                  "strength part has nothing to calibrate"
                                : "calibrate: neither part asked for");
  std::filesystem::create_directories(ctx.dir);
  const std::string spath =
      o.specimen_path.empty() ? layout::generated_specimen(c.output.dir) : o.specimen_path;
  CalibrateResult r;
  if (o.stiffness) run_stiffness(c, ctx, spath, o.figures && c.output.figures, r);
  if (strength) r.strength = run_strength_calibration(c, ctx, o.figures);
  r.seconds = wall_seconds() - t0;
  write_json(ctx.dir + "/summary.json", calibrate_summary_json(c, r, spath));
  write_stage_done(ctx.dir, kStage, calibrate_fingerprint(c, o), r);
  return r;
}

std::optional<CalibrateResult> finished_calibrate(const std::string& dir,
                                                  const std::string& fingerprint, std::string* why) {
  return finished_result<CalibrateResult>(dir, kStage, fingerprint, why);
}

}  // namespace scarp
