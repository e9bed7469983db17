#include "experiment/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "engine/profile.h"
#include "engine/world.h"
#include "experiment/bed_measure.h"
#include "experiment/biaxial.h"
#include "experiment/calibrate.h"
#include "experiment/consolidate.h"
#include "experiment/layout.h"
#include "experiment/specimen.h"
#include "io/atomic_file.h"
#include "io/progress.h"
#include "output/report.h"

namespace scarp {

namespace fs = std::filesystem;

namespace {

StageContext sub_context(const StageContext& base, const std::string& sub) {
  StageContext c = base;
  c.dir = base.dir + "/" + sub;
  fs::create_directories(c.dir);
  return c;
}

// One stage of the study: its folder, and what to do when it is finished for this experiment
// (read its result back from its done-manifest) or not (run it).  Each fills its part of the
// StudyResult; `reuse` returns false when the stage must run.
struct StudyStage {
  std::string name;                  // folder under output.dir, and its name in messages
  std::string what;                  // what running it means, for the stage line
  std::function<bool(std::string& why)> reuse;  // why: a manifest there not reused
  std::function<void(const StageContext&)> run;
};

std::vector<StudyStage> study_stages(const ExperimentConfig& c, const std::string& root,
                                     StudyResult& r) {
  std::vector<StudyStage> st;
  st.push_back({layout::kGenerate, "generate", [&c, root, &r](std::string& why) {
                  const std::string dir = layout::stage_dir(root, layout::kGenerate);
                  auto g = finished_generate(dir, stage_fingerprint(c, Stage::Generate), &why);
                  if (g) r.generate = *g;
                  return r.generate_reused = g.has_value();
                },
                [&c, &r](const StageContext& ctx) { r.generate = run_generate(c, ctx); }});
  st.push_back({layout::kConsolidate, "consolidate", [&c, root, &r](std::string& why) {
                  const std::string dir = layout::stage_dir(root, layout::kConsolidate);
                  auto k = finished_consolidate(dir, stage_fingerprint(c, Stage::Consolidate), &why);
                  if (k) r.consolidate = *k;
                  return r.consolidate_reused = k.has_value();
                },
                [&c, &r](const StageContext& ctx) {
                  r.consolidate = run_consolidate(c, ctx);
                  r.consolidate_ran = true;
                }});
  if (c.calibration.enabled)
    st.push_back({layout::kCalibrate, "calibrate", [&c, root, &r](std::string& why) {
                    const std::string dir = layout::stage_dir(root, layout::kCalibrate);
                    auto k = finished_calibrate(dir, calibrate_fingerprint(c), &why);
                    if (k) r.calibrate = *k;
                    return k.has_value();
                  },
                  [&c, &r](const StageContext& ctx) {
                    r.calibrate = run_calibrate(c, ctx);
                    r.calibrate_ran = true;
                  }});
  // faulting at each g-level, from the consolidated bed at that level (or, for a g-level the
  // consolidation did not visit, the 1 g bed brought to N g by the fault stage)
  r.faults.resize(c.fault.g_levels.size());
  for (std::size_t k = 0; k < c.fault.g_levels.size(); ++k) {
    const double g = c.fault.g_levels[k];
    st.push_back({fault_dir_name(g), fault_dir_name(g) + ": faulting at " + g_label(g) + " g", [&c, root, &r, k, g](std::string& why) {
                    const std::string dir = layout::fault_dir(root, g);
                    if (!fault_finished(dir, stage_fingerprint(c, Stage::Fault), &why)) return false;
                    r.faults[k] = read_fault_result(dir);
                    return true;
                  },
                  [&c, &r, k, g](const StageContext& ctx) {
                    FaultOptions fo;
                    fo.g_level = g;
                    r.faults[k] = run_fault(c, fo, ctx);
                  }});
  }
  return st;
}

}  // namespace

StudyResult run_study(const ExperimentConfig& c, const StageContext& base) {
  const double t0 = wall_seconds();
  StudyResult r;
  std::vector<StudyStage> stages = study_stages(c, base.dir, r);
  const std::size_t n = stages.size() + 1;  // and the analysis
  auto announce = [&](std::size_t k, const std::string& what) {
    base.event("run", "stage " + std::to_string(k) + "/" + std::to_string(n) + ": " + what);
  };
  for (std::size_t k = 0; k < stages.size(); ++k) {
    StudyStage& s = stages[k];
    std::string why;
    if (s.reuse(why)) {
      announce(k + 1, s.name + " (finished before)");
      continue;
    }
    announce(k + 1, s.what + (why.empty() ? "" : " (not reused: " + why + ")"));
    s.run(sub_context(base, s.name));
  }
  announce(n, "analyze and report");
  r.analysis = analyze_study(c, sub_context(base, layout::kAnalyze));
  r.seconds = wall_seconds() - t0;
  r.report_path = write_study_report(c, r);
  base.event("run", "report: " + r.report_path);
  return r;
}

// ---------------------------------------------------------------------------------------------
// the report

namespace {

void embed(HtmlReport& rep, const std::string& stem, const std::string& caption, bool png) {
  if (png) {
    if (fs::exists(stem + ".png")) rep.png(read_file(stem + ".png"), caption);
  } else if (fs::exists(stem + ".svg")) {
    rep.svg(read_file(stem + ".svg"), caption);
  } else if (fs::exists(stem + ".png")) {
    rep.png(read_file(stem + ".png"), caption);
  }
}

std::string yesno(bool b) { return b ? "agrees" : "departs"; }

// The experiment in one table.
void overview_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const bool normal = c.fault.sense == "normal";
  rep.section("Overview");
  rep.paragraph(
      "A 2D discrete-element reproduction of Chang et al., \"Use of centrifuge experiments and "
      "discrete element analysis to model the reverse fault slip\": a bed of disks is generated "
      "by layered pluviation, brought to each centrifuge acceleration, and faulted by moving the "
      "hanging-wall block " +
      std::string(normal ? "(walls 1 and 4) down the fault plane (normal slip; wall 5 is the "
                           "footwall's face it uncovers)"
                         : "(walls 1, 4, 5) up the fault plane (reverse slip)") +
      " to the vertical throw. Lengths are at model scale (mm) unless marked prototype (x N, m). "
      "x = 0 at the fault tip, hanging wall at x < 0, y up from the base of the sand.");
  std::vector<std::pair<std::string, Cell>> kv = {
      {"experiment", c.name},
      {"fault dip (°)", c.fault.dip_deg},
      {"sense", c.fault.sense},
      {"bed height H (mm)", c.specimen.height_m * 1e3},
      {"box (mm)", format_number(c.specimen.box_left_m * 1e3) + " .. " +
                       format_number(c.specimen.box_right_m * 1e3)},
      {"vertical throw (mm)", c.fault.throw_m * 1e3},
      {"g-levels", [&] {
         std::string s;
         for (double g : c.fault.g_levels) s += (s.empty() ? "" : ", ") + g_label(g) + " g";
         return s;
       }()},
      {"Kn0 (N/m), m (Eq. 13)", format_number(c.contact.kn0_N_m) + ", " +
                                    format_number(c.contact.stiffness_exponent)},
      {"disk-disk friction", c.contact.friction},
      {"threads", c.threads},
  };
  if (r.seconds > 0) kv.push_back({"wall time of this run (s)", r.seconds});
  rep.key_values(kv, "The experiment");

}

// The generated bed against the paper's.
void specimen_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const std::string root = c.output.dir;
  rep.section("Specimen");
  {
    Comparison cmp;
    cmp.caption = "The generated bed against the paper's (Sec. 3.2, MODEL.md section 4)";
    cmp.rows.push_back({.quantity = "disks", .unit = "",
                        .simulated = static_cast<double>(r.generate.disks), .reference = 28759,
                        .note = "scales with the box width and the disk sizes"});
    cmp.rows.push_back({.quantity = "solid fraction", .unit = "",
                        .simulated = r.generate.solid_fraction, .reference = 0.846,
                        .tolerance = 0.02});
    cmp.rows.push_back({.quantity = "unit weight at 1 g", .unit = "kN/m³",
                        .simulated = r.generate.unit_weight_kN_m3, .reference = 15.35,
                        .rel_tolerance = 3});
    cmp.rows.push_back({.quantity = "bed height", .unit = "mm",
                        .simulated = r.generate.height_m * 1e3,
                        .reference = c.specimen.height_m * 1e3, .tolerance = 3});
    rep.comparison(cmp);
    embed(rep, root + "/generate/bed", "The generated bed, coloured by marker layer", true);
  }

}

// The consolidation and calibration stages (run in this call or read back from their manifests).
void consolidation_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const std::string root = c.output.dir;
  rep.section("Consolidation and calibration");
  if (!r.consolidate.levels.empty()) {
    Table t;
    t.caption = "Self-weight consolidation: surface settlement relative to the first level, "
                "simulated and Eq. 2 (M = B sigma^m, the centrifuge's fit)";
    t.header = {"g-level (g)", "settlement (mm)", "Eq. 2 (mm)", "sigma mid-depth (kPa)", "K0",
                "steps"};
    for (const LevelResult& L : r.consolidate.levels)
      t.add_row({L.g_level, L.settlement_m * 1e3, L.measured_m * 1e3, L.sigma_mid_kPa, L.K0,
                 L.steps});
    rep.table(t);
  }
  {
    bool any = false;
    const std::pair<const char*, const char*> figs[] = {
        {"consolidate/settlement",
         "Surface settlement relative to 1 g against the g-level, with Eq. 2 (cf. Figs. 6, 15)"},
        {"consolidate/modulus", "Constrained modulus against the overburden at mid-depth (cf. Fig. 7)"},
        {"consolidate/stress_profile", "Vertical stress and K0 against depth"},
        {"calibrate/settlement_kn0", "Calibration: the Kn0 sweep (cf. Fig. 15)"},
        {"calibrate/settlement_m", "Calibration: the m sweep (cf. Fig. 16)"},
        {"calibrate/measured_fit", "Calibration: the measured settlements and their Eq. 2 fit"}};
    for (const auto& [f, caption] : figs) {
      const std::string stem = root + "/" + f;
      if (fs::exists(stem + ".svg") || fs::exists(stem + ".png")) {
        embed(rep, stem, caption, false);
        any = true;
      }
    }
    if (!any)
      rep.paragraph(
          "No consolidation figures in this folder: each fault stage brought the 1 g bed to its "
          "g-level itself (the g-level raised through consolidation.g_levels, each level settled "
          "to the unbalanced-force ratio " + format_number(c.specimen.settle_ratio) +
          ", the Eq. 13 stiffness refreshed).");
  }

}

// The disk material's strength, measured by biaxial tests, beside the sand's (issue 11): from
// the calibration's strength part (this run's, or a `scarp calibrate` in this folder), else from
// a `scarp biaxial` in this folder made with this experiment's material, else said missing.
void material_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const std::string root = c.output.dir;
  const double mu = c.contact.friction, mur = c.contact.rolling_friction;
  rep.section("Material strength");
  const StrengthCalibration* s = r.calibrate.strength.ran ? &r.calibrate.strength : nullptr;
  std::optional<CalibrateResult> earlier;
  if (!s) {  // a `scarp calibrate` (both parts, or the strength part) of this experiment
    const std::string dir = layout::stage_dir(root, layout::kCalibrate);
    CalibrateOptions strength_only;
    strength_only.stiffness = false;
    earlier = finished_calibrate(dir, calibrate_fingerprint(c));
    if (!earlier || !earlier->strength.ran)
      earlier = finished_calibrate(dir, calibrate_fingerprint(c, strength_only));
    if (earlier && earlier->strength.ran) s = &earlier->strength;
  }
  // the measured strength of this experiment's own disks, when measured
  double phi = NAN, psi = NAN, phi_cs = NAN;
  std::string source;
  if (s) {
    Table t;
    t.caption = "Biaxial tests of the disk material (scarp calibrate's strength part; means over "
                "sigma3 = " + [&] {
                  std::string v;
                  for (double x : s->confining_kPa) v += (v.empty() ? "" : ", ") + format_number(x);
                  return v;
                }() + " kPa)";
    t.header = {"friction μ", "rolling friction μr", "peak φ (°)", "critical-state φ (°)",
                "dilation ψ (°)", "envelope φ (°)", "envelope c (kPa)", "picked"};
    for (std::size_t k = 0; k < s->points.size(); ++k) {
      const StrengthPointResult& p = s->points[k];
      t.add_row({p.friction, p.rolling_friction, p.mean_peak_friction_deg,
                 p.mean_critical_friction_deg, p.mean_dilation_deg, p.envelope_friction_deg,
                 p.envelope_cohesion_kPa, std::string(s->found && k == s->best ? "yes" : "")});
      if (p.friction == mu && p.rolling_friction == mur) {
        phi = p.mean_peak_friction_deg, psi = p.mean_dilation_deg, phi_cs = p.mean_critical_friction_deg;
        source = "the calibration's point μ = " + format_number(mu) + ", μr = " + format_number(mur);
      }
    }
    rep.table(t);
    rep.paragraph((s->found ? "Picked: " : "None picked: ") + s->why + ".");
    embed(rep, layout::stage_dir(root, layout::kCalibrate) + "/strength/strength",
          "Friction and dilation angles against the rolling friction, with the sand's targets",
          false);
  }
  if (!std::isfinite(phi)) {
    if (const auto b = finished_biaxial(c, root + "/biaxial")) {
      StrengthPointResult p;
      fill_strength_point(*b, p);
      phi = p.mean_peak_friction_deg, psi = p.mean_dilation_deg, phi_cs = p.mean_critical_friction_deg;
      source = "scarp biaxial in this folder (" + std::to_string(b->tests.size()) +
               " tests; Mohr-Coulomb envelope φ " + format_number(b->peak_envelope.friction_deg, 3) +
               "°, c " + format_number(b->peak_envelope.cohesion_Pa * 1e-3, 3) + " kPa)";
    }
  }
  Comparison cmp;
  cmp.caption = "This experiment's disks (μ = " + format_number(mu) + ", μr = " + format_number(mur) +
                ") against the sand";
  cmp.reference_label = "sand (paper)";
  cmp.rows.push_back({.quantity = "peak friction angle φ′", .unit = "°", .simulated = phi,
                      .reference = c.calibration.phi_deg, .tolerance = c.calibration.strength_tolerance_deg,
                      .note = "the paper's Eq. 8 (calibration.phi_deg)"});
  cmp.rows.push_back({.quantity = "dilation angle ψ at the peak", .unit = "°", .simulated = psi,
                      .reference = c.calibration.target_dilation_deg,
                      .note = "calibration.target_dilation_deg"});
  cmp.rows.push_back({.quantity = "critical-state friction angle", .unit = "°", .simulated = phi_cs,
                      .note = "the last 5 % of axial strain"});
  rep.comparison(cmp);
  rep.paragraph(std::isfinite(phi)
                    ? "Measured by " + source + "; each angle is the mean of the tests' secant angles."
                    : "This experiment's disk material has not been measured in this folder (shown "
                      "as \u2014): `scarp biaxial` with this experiment file, or `scarp calibrate` "
                      "with calibration.strength_rolling_friction_grid holding its rolling "
                      "friction, measures it (docs/biaxial.md).");
}

// One fault run: its figures, its distortion zone by layer, its headline results.
void fault_run_section(HtmlReport& rep, const ExperimentConfig& c, const RunAnalysis& a) {
  const bool normal = c.fault.sense == "normal";
  const std::string plateau_word = normal ? "subsidence plateau (mm, below zero)" : "uplift plateau (mm)";
  const std::string g = g_label(a.g_level);
  const std::string d = a.dir + "/";
  rep.section(g + " g", 3);
  embed(rep, d + "analysis/fig8_profiles", "Surface deformation profiles dy(x) at every capture, " + g + " g (cf. Fig. 8)", false);
  embed(rep, d + "analysis/fig17_profiles_snapshots", "Surface profiles at the snapshot throws, measured dashed where given (cf. Fig. 17)", false);
  embed(rep, d + "analysis/fig19_markers_zone", "Marker layers after faulting with the distortion-zone bounds (cf. Figs. 18, 19)", true);
  embed(rep, d + "analysis/bed_layers", "Faulted bed coloured by marker layer", true);
  embed(rep, d + "analysis/bed_shear_strain", "Shear strain since the start of faulting (Falk-Langer)", true);
  embed(rep, d + "analysis/bed_rotation", "Disk rotation since the start of faulting", true);
  embed(rep, d + "analysis/surface_metrics",
        std::string("Surface deformation zone and ") + (normal ? "subsidence" : "uplift") +
            " vs throw", false);
  embed(rep, d + "analysis/reaction", "Force of the sand on the block vs throw", false);
  const double N = a.g_level;
  Table z;
  z.caption = "Distortion zone at each marker layer, " + g + " g (model mm; prototype m = x " + g + ")";
  z.header = {"layer", "elevation (mm)", "upper x (mm)", "lower x (mm)", "width (mm)",
              "centre x (mm)", "band width (mm)", "width, prototype (m)",
              "centre x, prototype (m)"};
  for (const analysis::ZoneLevel& l : a.zone.levels)
    z.add_row({l.tag, l.elevation_m * 1e3, l.upper_x_m * 1e3, l.lower_x_m * 1e3,
               l.width_m * 1e3, l.centre_x_m * 1e3, l.band_width_m * 1e3, l.width_m * N,
               l.centre_x_m * N});
  rep.table(z);
  const analysis::SurfaceMetrics& m = a.final_metrics;
  if (!a.not_measured.empty())
    rep.paragraph("Surface metrics not measured at " + g + " g (shown as \u2014): " +
                  a.not_measured + ".");
  rep.key_values(
      {{"final throw (mm) / prototype (m)", format_number(a.final_throw_m * 1e3) + " / " + format_number(a.final_throw_m * N)},
       {"deformation begins at x (mm)", m.zone_start_x_m * 1e3},
       {"footwall edge of the zone x (mm)", m.zone_end_x_m * 1e3},
       {"surface zone width (mm) / prototype (m)", format_number(m.zone_width_m * 1e3) + " / " + format_number(m.zone_width_m * N)},
       {plateau_word, m.plateau_uplift_m * 1e3},
       {"scarp at x (mm)", m.scarp_x_m * 1e3},
       {"max surface slope (°)", m.max_slope_deg},
       {"angular distortion", m.angular_distortion},
       {"max horizontal extension / shortening", format_number(a.max_extension) + " / " + format_number(a.max_shortening)},
       {"mean band width (mm) / prototype (m)", format_number(a.zone.mean_band_width_m * 1e3) + " / " + format_number(a.zone.mean_band_width_m * N)},
       {"near-surface dip of the rupture (°)", a.zone.near_surface_dip_deg},
       {"rupture reaches the surface at throw (mm)", a.outcrop.throw_m * 1e3},
       {"max shear strain", a.max_shear_strain}},
      "Headline results at " + g + " g");
  if (!a.measured.empty()) {
    Table mt;
    mt.caption = "Simulated vs measured surface profiles, " + g + " g";
    mt.header = {"throw (mm)", "RMS difference (mm)", "max |difference| (mm)", "points"};
    for (const MeasuredComparison& mc : a.measured)
      mt.add_row({mc.throw_m * 1e3, mc.rms_m * 1e3, mc.max_abs_m * 1e3, static_cast<long>(mc.points)});
    rep.table(mt);
  }
}

// The fault runs, then each run on its own.
void faulting_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  rep.section("Faulting");
  {
    Table t;
    t.caption = "Fault runs: block speed (automatic: the largest whose inertial number stays "
                "below fault.max_inertial_number), steps and time";
    t.header = {"g-level (g)", "bed", "speed (m/s)", "speed set by", "inertial number",
                "p mid-depth (kPa)", "steps to N g", "fault steps", "simulated (s)",
                "throw reached (mm)", "wall time (s)"};
    for (const FaultResult& f : r.faults)
      t.add_row({f.g_level, fs::path(f.bed).filename().string(), f.speed.speed_m_s,
                 f.speed.limit, f.speed.inertial_number, f.speed.mean_stress_Pa * 1e-3,
                 f.steps_settle, f.steps_fault, f.simulated_time_s, f.final_throw_m * 1e3,
                 f.seconds});
    rep.table(t);
  }
  for (const RunAnalysis& a : r.analysis.runs) fault_run_section(rep, c, a);
}

// The g-levels side by side.
void compared_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const std::string root = c.output.dir;
  const StudyAnalysis& S = r.analysis;
  if (S.runs.size() >= 2) {
    rep.section("The g-levels compared");
    for (const std::string& f : S.figures) embed(rep, root + "/" + f, f, false);
    Table t;
    t.caption = "Headline results by g-level";
    t.header = {"g-level (g)", "deformation begins x (mm)", "max slope (°)",
                "mean band width (mm)", "band width, prototype (m)", "near-surface dip (°)",
                "outcrop throw (mm)"};
    for (const RunAnalysis& a : S.runs)
      t.add_row({a.g_level, a.final_metrics.zone_start_x_m * 1e3, a.final_metrics.max_slope_deg,
                 a.zone.mean_band_width_m * 1e3, a.zone.mean_band_width_m * a.g_level,
                 a.zone.near_surface_dip_deg, a.outcrop.throw_m * 1e3});
    rep.table(t);
  }

}

// The paper's text-stated results beside the simulated ones (MODEL.md section 9).
void against_paper_section(HtmlReport& rep, const ExperimentConfig& c, const StudyResult& r) {
  const StudyAnalysis& S = r.analysis;
  const bool normal = c.fault.sense == "normal";
  rep.section("Against the paper");
  if (normal) {
    rep.paragraph(
        "The paper studied reverse faulting only: its statements (where the uplift begins, the "
        "rupture curving out over the footwall, the band's trend with g) are not compared with "
        "a normal fault's results.");
    return;
  }
  rep.paragraph(
      "The paper's figures are not available; these are the results its text states (MODEL.md "
      "section 9), beside the simulated ones.");
  {
    Comparison cmp;
    cmp.caption = "Quantities the paper states";
    for (const RunAnalysis& a : S.runs) {
      const std::string g = g_label(a.g_level);
      cmp.rows.push_back({.quantity = "surface deformation begins, " + g + " g", .unit = "mm",
                          .simulated = a.final_metrics.zone_start_x_m * 1e3, .reference = -60,
                          .tolerance = 15,
                          .note = "the paper: about x = -60 mm (80gRtest23)"});
      cmp.rows.push_back({.quantity = "near-surface dip of the rupture, " + g + " g", .unit = "°",
                          .simulated = a.zone.near_surface_dip_deg, .reference = c.fault.dip_deg,
                          .note = "the paper: starts along the dip, curves out over the footwall "
                                  "(below the dip)"});
    }
    rep.comparison(cmp);
  }
  std::vector<std::string> b;
  for (const RunAnalysis& a : S.runs) {
    const std::string g = g_label(a.g_level);
    b.push_back("Uplift starts about x = -60 mm (" + g + " g): simulated " +
                format_number(a.final_metrics.zone_start_x_m * 1e3, 3) + " mm - " +
                yesno(std::fabs(a.final_metrics.zone_start_x_m * 1e3 + 60) <= 15) + ".");
    bool grows = true;
    for (std::size_t k = 1; k < a.metrics.size(); ++k)
      grows = grows && !(a.metrics[k].plateau_uplift_m < a.metrics[k - 1].plateau_uplift_m - 1e-4);
    b.push_back("Uplift grows with the throw (" + g + " g): " + yesno(grows) + ".");
    b.push_back("The rupture curves out over the footwall (" + g + " g): near-surface dip " +
                format_number(a.zone.near_surface_dip_deg, 3) + "° vs the fault's " +
                format_number(c.fault.dip_deg, 3) + "° - " + yesno(a.curves_over_footwall) + ".");
  }
  if (S.runs.size() >= 2) {
    std::string order;
    for (const RunAnalysis& a : S.runs)
      order += (order.empty() ? "" : ", ") + g_label(a.g_level) + " g: " +
               format_number(a.zone.mean_band_width_m * 1e3, 3) + " mm";
    b.push_back("The orderings below are of one bed (seed " + std::to_string(c.specimen.seed) +
                "), not a finding: on the full bed the seed-to-seed scatter of the band width is "
                "as large as its change with g (docs/fidelity.md). A seed ensemble "
                "(scarp sweep, examples/fidelity/baseline.toml) judges them with 95 % intervals "
                "on paired differences.");
    b.push_back("The shear band is widest at the lowest g-level (1 g in the paper): " +
                yesno(S.widest_band_at_lowest_g) + " (" + order + ").");
    b.push_back("The shear band is narrowest at the highest g-level (80 g in the paper): " +
                yesno(S.narrowest_band_at_highest_g) + ".");
    b.push_back("Steeper surface slopes at the lowest g-level: " +
                yesno(S.steepest_slope_at_lowest_g) + ".");
  } else {
    b.push_back("The trends between g-levels (1 g widest band and steepest slopes, 80 g "
                "narrowest band) need runs at several g-levels: this study has " +
                std::to_string(S.runs.size()) + ".");
  }
  b.push_back("The paper's DEM band was about 20 mm wider (1.6 m prototype at 80 g) and 15 mm "
              "(1.2 m) toward the footwall compared with the centrifuge's; the centrifuge bands are "
              "only in the paper's figures, so that offset cannot be checked here. With measured "
              "profiles (output.measured_profiles_csv) the surface profiles are compared above.");
  b.push_back("At 1 g the paper's DEM missed the centrifuge (capillary forces, which the DEM "
              "does not model): a 1 g run is not expected to match a 1 g test.");
  b.push_back("The paper's disks are 20 times the sand's size, which widens the band; a run with "
              "larger disks (a reduced example) widens it further.");
  rep.bullets(b);
}

}  // namespace

std::string write_study_report(const ExperimentConfig& c, const StudyResult& r) {
  HtmlReport rep("scarp: " + c.name + " - " + c.fault.sense + " fault (dip " +
                 format_number(c.fault.dip_deg) + "°) through " +
                 format_number(c.specimen.height_m * 1e3) + " mm of sand");
  overview_section(rep, c, r);
  specimen_section(rep, c, r);
  consolidation_section(rep, c, r);
  material_section(rep, c, r);
  faulting_section(rep, c, r);
  compared_section(rep, c, r);
  against_paper_section(rep, c, r);
  rep.section("Configuration");
  rep.preformatted(dump_experiment(c));
  rep.footer("scarp " SCARP_VERSION ", fingerprint " + fingerprint(c));
  const std::string path = c.output.dir + "/report.html";
  rep.write(path);
  return path;
}

}  // namespace scarp
