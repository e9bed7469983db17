#include "experiment/analyze.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include <fmt/format.h>

#include "analysis/markers.h"
#include "analysis/statistics.h"
#include "analysis/strain.h"
#include "analysis/surface.h"
#include "config/experiment_toml.h"
#include "engine/errors.h"
#include "engine/world.h"
#include "experiment/container.h"
#include "experiment/fault.h"
#include "experiment/layout.h"
#include "experiment/outputs.h"
#include "experiment/specimen.h"
#include "io/csv.h"
#include "output/json.h"
#include "output/plot.h"

namespace scarp {

namespace fs = std::filesystem;
using analysis::kNaN;

// ---------------------------------------------------------------------------------------------
// inputs

ProfileSet read_profiles(const std::string& dir) {
  const CsvTable t = read_csv(dir + "/" + layout::kProfiles, {"x_mm"});
  ProfileSet p;
  p.x_m = t.values("x_mm");
  for (double& x : p.x_m) x *= 1e-3;
  const std::string pre = "dy_mm_at_";
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const std::string& name = t.columns[c];
    if (name.rfind(pre, 0) != 0) continue;
    std::string lab = name.substr(pre.size());
    double target = kNaN;
    try {
      std::string v = lab;
      if (v.size() > 2 && v.substr(v.size() - 2) == "mm") v.resize(v.size() - 2);
      target = std::stod(v) * 1e-3;
    } catch (const std::exception&) {
      throw InputError(dir + "/" + layout::kProfiles + ":1: column '" + name + "' does not name a throw");
    }
    p.labels.push_back(lab);
    p.target_m.push_back(target);
    std::vector<double> dy = t.values(name);
    for (double& v : dy) v *= 1e-3;
    p.dy_m.push_back(std::move(dy));
  }
  p.throw_m = p.target_m;
  if (fs::exists(dir + "/" + layout::kReaction)) {
    const CsvTable r = read_csv(dir + "/" + layout::kReaction, {"throw_mm"});
    const std::vector<double> h = r.values("throw_mm");
    if (h.size() == p.target_m.size())
      for (std::size_t k = 0; k < h.size(); ++k) p.throw_m[k] = h[k] * 1e-3;
  }
  return p;
}

std::vector<ProfileDifference> compare_profiles(const ProfileSet& a, const ProfileSet& b,
                                                double h) {
  std::vector<ProfileDifference> out;
  for (std::size_t k = 0; k < a.target_m.size(); ++k)
    for (std::size_t q = 0; q < b.target_m.size(); ++q) {
      if (std::fabs(a.target_m[k] - b.target_m[q]) > 1e-9) continue;
      ProfileDifference d;
      d.throw_m = a.target_m[k];
      const std::vector<double> ya = h > 0 ? analysis::smooth(a.x_m, a.dy_m[k], a.x_m, h) : a.dy_m[k];
      const std::vector<double> yb = h > 0 ? analysis::smooth(b.x_m, b.dy_m[q], b.x_m, h) : b.dy_m[q];
      const analysis::ProfileMisfit m = analysis::profile_misfit(a.x_m, ya, b.x_m, yb);
      d.rms_m = m.rms_m;
      d.max_abs_m = m.max_abs_m;
      d.points = m.points;
      d.within = d.points > 0 && d.rms_m <= kSpeedTolerance * d.throw_m;
      out.push_back(d);
      break;
    }
  return out;
}

ExperimentConfig config_for_run(const std::string& run_dir) {
  const fs::path parent = fs::absolute(fs::path(run_dir)).lexically_normal().parent_path();
  const std::string toml = (parent / "experiment.toml").string();
  ExperimentConfig c;
  if (fs::exists(toml)) c = load_experiment(toml);
  c.output.dir = parent.string();
  return c;
}

analysis::FaultGeometry fault_geometry(const ExperimentConfig& c) {
  analysis::FaultGeometry g;
  g.height_m = c.specimen.height_m;
  g.dip_deg = c.fault.dip_deg;
  g.normal = c.fault.sense == "normal";
  g.throw_m = c.fault.throw_m;
  g.box_left_m = c.specimen.box_left_m;
  g.box_right_m = c.specimen.box_right_m;
  return g;
}

std::string box_shortfall(const ExperimentConfig& c) {
  const analysis::FaultGeometry g = fault_geometry(c);
  const analysis::BoxNeed need = analysis::box_needed(g);
  std::string s;
  if (c.specimen.box_right_m < need.box_right_m - 1e-12)
    s = fmt::format("specimen.box_right_m = {:.3f} leaves no far-field window beyond this fault's "
                    "emergence (suggested: box_right_m = {:.3f})",
                    c.specimen.box_right_m, need.box_right_m);
  if (c.specimen.box_left_m > need.box_left_m + 1e-12)
    s += fmt::format("{}specimen.box_left_m = {:.3f} leaves no plateau window on the hanging wall "
                     "(suggested: box_left_m = {:.3f})",
                     s.empty() ? "" : "; ", c.specimen.box_left_m, need.box_left_m);
  if (s.empty()) return s;
  return fmt::format("the box is too short for fault.dip_deg = {:g}, fault.sense = {}: {}; the "
                     "surface metrics would be reported as not measured",
                     c.fault.dip_deg, c.fault.sense, s);
}

AnalysisWindows analysis_windows(const ExperimentConfig& c, double dmax) {
  AnalysisWindows w;
  const double H = c.specimen.height_m;
  const double L = c.specimen.box_left_m, R = c.specimen.box_right_m;
  const double h = 3.36 * dmax;
  w.metrics.smoothing_half_width_m = h;
  w.geometry = fault_geometry(c);
  w.placed = analysis::place_windows(w.geometry);
  w.metrics = analysis::with_windows(w.metrics, w.placed);
  double ux = 0, uy = 0;
  block_direction(c.fault.dip_deg, c.fault.sense, ux, uy);
  const double slip = c.fault.throw_m / std::fabs(uy);
  const double wall4 = L + std::max(0.0, slip * ux);
  w.hinges.half_width_m = h;
  w.hinges.x_min_m = std::max(wall4, c.fault.scan_x_min_m) + h;
  w.hinges.x_max_m = std::min(R, c.fault.scan_x_max_m) - h;
  w.interior_x_min_m = wall4 + h;
  w.interior_x_max_m = R - h;
  w.hinges.left_hinge_concave_down = c.fault.sense != "normal";
  // An increment of 2.5 mm is as small as the grain-scale bumps of the surface (disks up to
  // 3 mm): smoothed over only 3.4 D50 its slopes are the bumps', which made every run "reach
  // the surface" at the first increment.  Over H/10 a buried fault's increment (spread over
  // about H) stays wide and an outcropping band's (tens of mm) still falls under H/4.
  w.outcrop.metrics = w.metrics;
  w.outcrop.metrics.smoothing_half_width_m = std::max(h, 0.1 * H);
  w.outcrop.max_width_m = 0.25 * H;
  w.hinge_grid_m = std::max(1e-4, std::min(0.001, dmax / 3.0));
  w.strain_cutoff_m = 2.0 * dmax;
  return w;
}

namespace {

double finite_or(double v, double d) { return std::isfinite(v) ? v : d; }

// Sets key_mm (model) and prototype.key_m (x N) for a length in m.
void set_length(Json& j, const std::string& key, double v_m, double N) {
  j.set(key + "_mm", v_m * 1e3);
  j["prototype"].set(key + "_m", v_m * N);
}

// A band section's per-slab entries (`levels`: the elevation, the measure's own keys from fill,
// the reason it is not measured or null) and its thickness per slab (`band_thickness_mm`).
template <class Slice, class Fill>
void band_levels(Json& section, const std::vector<Slice>& slices, double N, Fill fill) {
  Json lv = Json::array();
  std::vector<double> t;
  for (const Slice& s : slices) {
    Json e = Json::object();
    set_length(e, "elevation", s.elevation_m, N);
    fill(e, s);
    if (s.not_measured.empty())
      e.set("not_measured", Json());
    else
      e.set("not_measured", s.not_measured);
    lv.push(std::move(e));
    t.push_back(s.thickness_m * 1e3);
  }
  section.set("levels", std::move(lv));
  section.set("band_thickness_mm", Json::array(t));
}

Json metrics_json(const analysis::SurfaceMetrics& m, double N) {
  Json j = Json::object();
  set_length(j, "footwall_level", m.footwall_level_m, N);
  set_length(j, "plateau_uplift", m.plateau_uplift_m, N);
  set_length(j, "scarp_x", m.scarp_x_m, N);
  j.set("max_slope", m.max_slope);
  j.set("max_slope_deg", m.max_slope_deg);
  j.set("angular_distortion", m.angular_distortion);
  set_length(j, "zone_start_x", m.zone_start_x_m, N);
  set_length(j, "zone_end_x", m.zone_end_x_m, N);
  set_length(j, "zone_width", m.zone_width_m, N);
  set_length(j, "slope_zone_start_x", m.slope_zone_start_x_m, N);
  set_length(j, "slope_zone_end_x", m.slope_zone_end_x_m, N);
  set_length(j, "equivalent_width", m.equivalent_width_m, N);
  return j;
}

// far_field_reached, plateau_reached, the windows' levels and, where a window was not reached,
// not_measured: the reason (the metrics beside it are null).
void windows_json(Json& j, const analysis::Windows& w, const std::string& reason, double N) {
  j.set("far_field_reached", w.far_field.reached);
  j.set("plateau_reached", w.plateau.reached);
  set_length(j, "far_field_level", w.far_field.level_m, N);
  set_length(j, "plateau_level", w.plateau.level_m, N);
  if (reason.empty())
    j.set("not_measured", Json());
  else
    j.set("not_measured", reason);
}

std::vector<double> mm(const std::vector<double>& v) {
  std::vector<double> o(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) o[i] = v[i] * 1e3;
  return o;
}

double percentile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double a) { return !std::isfinite(a); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1));
  return v[k];
}

struct Matched {
  std::vector<double> x0, y0, th0, x1, y1, th1, r;
  std::vector<int> tag;
};

// The disks of both states matched by id (in the order of the final state).
Matched match_states(const World& w0, const World& w1) {
  std::map<long, std::size_t> idx0;
  for (std::size_t i = 0; i < w0.size(); ++i) idx0[w0.id()[i]] = i;
  Matched m;
  for (std::size_t i = 0; i < w1.size(); ++i) {
    const auto it = idx0.find(w1.id()[i]);
    if (it == idx0.end()) continue;
    const std::size_t j = it->second;
    m.x0.push_back(w0.x()[j]);
    m.y0.push_back(w0.y()[j]);
    m.th0.push_back(w0.theta()[j]);
    m.tag.push_back(w0.tag()[j]);
    m.x1.push_back(w1.x()[i]);
    m.y1.push_back(w1.y()[i]);
    m.th1.push_back(w1.theta()[i]);
    m.r.push_back(w1.radius()[i]);
  }
  return m;
}

// x range of the close-up pictures: the hanging wall and 1.5 H of the footwall.
std::pair<double, double> closeup_mm(const ExperimentConfig& c) {
  return {c.specimen.box_left_m * 1e3,
          std::min(c.specimen.box_right_m, 1.5 * c.specimen.height_m) * 1e3};
}

plot::Style line_style(std::string label, plot::Color color, double width = 1.4) {
  plot::Style s;
  s.label = std::move(label);
  s.color = color;
  s.width = width;
  return s;
}

// "2.5 mm": a length in mm for figure labels.
std::string throw_text(double m) {
  std::string s = throw_label(m);
  return s.substr(0, s.size() - 2) + " mm";
}

// Capture k's profile smoothed as the metrics smooth it (the raw scan is dominated by the
// grain-scale bumps of the surface disks).
std::vector<double> smoothed(const RunAnalysis& a, std::size_t k) {
  return analysis::smooth(a.profiles.x_m, a.profiles.dy_m[k], a.profiles.x_m,
                          a.windows.metrics.smoothing_half_width_m);
}

void draw_measured(plot::Axes& ax, const std::vector<MeasuredProfile>& meas, double throw_m,
                   bool label) {
  for (const MeasuredProfile& m : meas) {
    if (std::fabs(m.throw_m - throw_m) > 1e-4) continue;
    plot::Style s = line_style(label ? "measured" : "", plot::Color::gray(0.15), 1.2);
    s.dash = plot::Dash::Dashed;
    ax.line(mm(m.x_m), mm(m.dy_m), s);
  }
}

// Surface profiles at every capture (the paper's Fig. 8), measured ones dashed.
void fig_profiles(const std::string& stem, const RunAnalysis& a, const ExperimentConfig& c,
                  bool snapshots_only) {
  plot::Figure fig(640, 380);
  plot::Axes& ax = fig.axes();
  const std::string g = g_label(a.g_level);
  const std::string sm = " (smoothed over ±" + throw_text(a.windows.metrics.smoothing_half_width_m) + ")";
  ax.title(snapshots_only ? "Surface profiles at the snapshot throws, " + g + " g (cf. Fig. 17)"
                          : "Surface deformation profiles, " + g + " g (cf. Fig. 8)" + sm);
  ax.xlabel("x (mm)").ylabel("dy (mm)");
  const auto [x0, x1] = closeup_mm(c);
  ax.xlim(x0, x1);
  const std::size_t n = a.profiles.dy_m.size();
  bool labelled_meas = false;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = a.profiles.target_m[k];
    bool snap = false;
    for (double s : c.fault.snapshot_throws_m) snap = snap || std::fabs(s - t) < 1e-9;
    snap = snap || k + 1 == n;
    if (snapshots_only && !snap) continue;
    const plot::Color col =
        plot::colormap(plot::Colormap::Viridis, n > 1 ? 0.9 * static_cast<double>(k) / static_cast<double>(n - 1) : 0.0);
    const plot::Style s = line_style(snap ? "h = " + throw_text(t) : "", col, snap ? 1.6 : 0.8);
    if (snapshots_only) {  // the raw scan as symbols under the smoothed line
      plot::Style raw = line_style("", col.with_alpha(0.6), 0.8);
      raw.marker = plot::Marker::Circle;
      raw.marker_size = 2.5;
      raw.hollow = true;
      ax.scatter(mm(a.profiles.x_m), mm(a.profiles.dy_m[k]), raw);
    }
    ax.line(mm(a.profiles.x_m), mm(smoothed(a, k)), s);
    if (snap) {
      const bool before = labelled_meas;
      for (const MeasuredProfile& m : a.measured_profiles)
        labelled_meas = labelled_meas || std::fabs(m.throw_m - t) <= 1e-4;
      draw_measured(ax, a.measured_profiles, t, !before && labelled_meas);
    }
  }
  ax.vline(0.0, line_style("", plot::Color::gray(0.5), 0.8));
  ax.legend(plot::Loc::UpperRight);
  plot::save(fig, stem);
}

// Marker layers after faulting with the distortion zone bounds (Figs. 18, 19).
void fig_markers(const std::string& stem, const RunAnalysis& a, const Matched& m,
                 const World& w1, const ExperimentConfig& c) {
  const auto [x0, x1] = closeup_mm(c);
  const double ymax = (c.specimen.height_m + c.fault.throw_m) * 1e3 + 10;
  plot::Figure fig(820, 0);
  plot::Axes& ax = fig.axes();
  ax.title("Marker layers after h = " + throw_text(a.final_throw_m) + " at " +
           g_label(a.g_level) + " g, with the major distortion zone (cf. Figs. 18, 19)");
  ax.xlabel("x (mm)").ylabel("y (mm)").equal_aspect().grid(false);
  ax.xlim(x0, x1).ylim(-5, ymax);
  plot::DiskLayer d;
  for (std::size_t i = 0; i < m.x1.size(); ++i) {
    if (m.tag[i] <= 0) continue;
    d.x.push_back(m.x1[i] * 1e3);
    d.y.push_back(m.y1[i] * 1e3);
    d.r.push_back(m.r[i] * 1e3);
    d.category.push_back(m.tag[i]);
  }
  ax.disks(std::move(d));
  for (const analysis::LayerHinges& h : a.hinges) {
    plot::Style s = line_style("", plot::Color::gray(0.6), 0.6);
    s.dash = plot::Dash::Dotted;
    const double xs[2] = {x0, x1}, ys[2] = {h.elevation_m * 1e3, h.elevation_m * 1e3};
    ax.line(xs, ys, s);
  }
  std::vector<double> ux, uy, lx, ly;
  for (const analysis::ZoneLevel& z : a.zone.levels) {
    ux.push_back(z.upper_x_m * 1e3), uy.push_back(z.upper_y_m * 1e3);
    lx.push_back(z.lower_x_m * 1e3), ly.push_back(z.lower_y_m * 1e3);
  }
  plot::Style up = line_style("upper bound (hanging-wall hinges)", plot::Color::gray(0.05), 1.8);
  up.dash = plot::Dash::Dashed;
  up.marker = plot::Marker::Square;
  up.marker_size = 4;
  plot::Style lo = line_style("lower bound (footwall hinges)", plot::Color::hex(0xd62728), 1.8);
  lo.dash = plot::Dash::Dashed;
  lo.marker = plot::Marker::Circle;
  lo.marker_size = 4;
  if (!ux.empty()) ax.line(ux, uy, up);
  if (!lx.empty()) ax.line(lx, ly, lo);
  for (const Wall& wl : w1.walls()) {
    const double xs[2] = {wl.ax * 1e3, wl.bx * 1e3}, ys[2] = {wl.ay * 1e3, wl.by * 1e3};
    ax.line(xs, ys, line_style("", plot::Color::gray(0.2), 2.0));
  }
  ax.legend(plot::Loc::UpperRight);
  plot::save(fig, stem);
}

// Disks coloured by a value (shear strain, rotation).
using WallLines = std::vector<std::array<double, 4>>;
WallLines wall_lines_mm(const World& w) {
  WallLines out;
  for (const Wall& wl : w.walls()) out.push_back({wl.ax * 1e3, wl.ay * 1e3, wl.bx * 1e3, wl.by * 1e3});
  return out;
}

void fig_disk_values(const std::string& stem, const std::string& title, const Matched& m,
                     const std::vector<double>& value, const std::string& label, bool signed_,
                     const ExperimentConfig& c, const WallLines& walls_mm) {
  const auto [x0, x1] = closeup_mm(c);
  const double ymax = (c.specimen.height_m + c.fault.throw_m) * 1e3 + 10;
  plot::Figure fig(820, 0);
  plot::Axes& ax = fig.axes();
  ax.title(title).xlabel("x (mm)").ylabel("y (mm)").equal_aspect().grid(false);
  ax.xlim(x0, x1).ylim(-5, ymax);
  plot::DiskLayer d;
  std::vector<double> mag;
  for (std::size_t i = 0; i < m.x1.size(); ++i) {
    const double xm = m.x1[i] * 1e3;
    if (xm < x0 - 5 || xm > x1 + 5) continue;
    d.x.push_back(xm);
    d.y.push_back(m.y1[i] * 1e3);
    d.r.push_back(m.r[i] * 1e3);
    d.value.push_back(value[i]);
    mag.push_back(std::fabs(value[i]));
  }
  const double top = finite_or(percentile(mag, 0.98), 1.0);
  d.cmap = signed_ ? plot::Colormap::Diverging : plot::Colormap::Viridis;
  if (signed_) {
    d.vmin = -std::max(top, 1e-12);
    d.vmax = std::max(top, 1e-12);
  } else {
    d.vmin = 0.0;
    d.vmax = std::max(top, 1e-12);
  }
  d.colorbar_label = label;
  ax.disks(std::move(d));
  for (const auto& [xa, ya, xb, yb] : walls_mm) {
    const double xs[2] = {xa, xb}, ys[2] = {ya, yb};
    ax.line(xs, ys, line_style("", plot::Color::gray(0.2), 2.0));
  }
  plot::save(fig, stem);
}

// The slip across the band, slab by slab (band_slip.h): each disk's displacement along the
// centreline against its distance across it, the monotone fit and the 10 % / 90 % crossings.
bool fig_band_slip(const std::string& stem, const RunAnalysis& a) {
  std::vector<const analysis::SlipZoneSlice*> measured, shown;
  for (const analysis::SlipZoneSlice& s : a.band_slip.slices)
    if (std::isfinite(s.thickness_m)) measured.push_back(&s);
  if (measured.empty()) return false;
  constexpr std::size_t kMaxShown = 9;  // evenly spaced through the measured slabs beyond that
  for (std::size_t k = 0; k < std::min(kMaxShown, measured.size()); ++k)
    shown.push_back(measured[measured.size() <= kMaxShown ? k : k * (measured.size() - 1) / (kMaxShown - 1)]);
  const int cols = 2, panels = static_cast<int>(shown.size()) + 1, rows = (panels + 1) / 2;
  plot::Figure fig(620, 170.0 * rows, rows, cols);
  {  // first: the thicknesses by elevation, beside the strain field's
    plot::Axes& ax = fig.axes(0, 0);
    ax.title("The band's thickness by elevation, " + g_label(a.g_level) + " g");
    ax.xlabel("thickness, perpendicular (mm)").ylabel("elevation (mm)");
    std::vector<double> y, t90, t75, ys, ts;
    for (const analysis::SlipZoneSlice& s : a.band_slip.slices)
      if (std::isfinite(s.thickness_m)) {
        y.push_back(s.elevation_m * 1e3);
        t90.push_back(s.thickness_m * 1e3);
        t75.push_back(s.core_thickness_m * 1e3);
      }
    for (const analysis::BandSlice& s : a.band.slices)
      if (std::isfinite(s.thickness_m)) ys.push_back(s.elevation_m * 1e3), ts.push_back(s.thickness_m * 1e3);
    plot::Style s1 = line_style("slip, 10-90 %", plot::cycle_color(0));
    s1.marker = plot::Marker::Circle, s1.marker_size = 3;
    plot::Style s2 = line_style("slip, 25-75 %", plot::cycle_color(1));
    s2.marker = plot::Marker::Square, s2.marker_size = 3;
    plot::Style s3 = line_style("strain field, FWHM", plot::cycle_color(2));
    s3.marker = plot::Marker::Circle, s3.marker_size = 3, s3.dash = plot::Dash::Dashed;
    ax.line(t90, y, s1).line(t75, y, s2);
    if (!ys.empty()) ax.line(ts, ys, s3);
    ax.legend(plot::Loc::Best);
  }
  for (std::size_t k = 0; k < shown.size(); ++k) {
    const analysis::SlipZoneSlice& s = *shown[k];
    const int p = static_cast<int>(k) + 1;
    plot::Axes& ax = fig.axes(p / cols, p % cols);
    ax.title(fmt::format("y = {:.0f} mm: 10-90 % {:.1f} mm, 25-75 % {:.1f} mm", s.elevation_m * 1e3,
                         s.thickness_m * 1e3, s.core_thickness_m * 1e3));
    ax.xlabel("distance across the band s (mm; hanging wall < 0)").ylabel("slip along it (mm)");
    plot::Style dots;
    dots.marker = plot::Marker::Circle;
    dots.marker_size = 1.5;
    dots.color = plot::cycle_color(0);
    ax.scatter(mm(s.profile_s_m), mm(s.profile_u_m), dots);
    plot::Style fit = line_style(k == 0 ? "monotone fit" : "", plot::cycle_color(1));
    ax.line(mm(s.profile_s_m), mm(s.profile_fit_m), fit);
    plot::Style mark = line_style(k == 0 ? "10 % and 90 % of the slip" : "", plot::Color::gray(0.3));
    mark.dash = plot::Dash::Dashed;
    mark.width = 1.0;
    ax.vline(s.s10_m * 1e3, mark);
    mark.label.clear();
    ax.vline(s.s90_m * 1e3, mark);
    if (k == 0) ax.legend(plot::Loc::Best);
  }
  if (panels % 2) {  // the grid's last cell: what the panels show
    plot::TextStyle ts;
    ts.axes_coords = true;
    ts.size = 8;
    plot::Axes& ax = fig.axes(rows - 1, 1);
    ax.title("How the slip is read");
    ax.text(0.03, 0.80, "dots: each disk in a 10 mm slab, its displacement along", ts);
    ax.text(0.03, 0.68, "the band's centreline since faulting began", ts);
    ax.text(0.03, 0.52, "levels: medians over the window's outer quarters", ts);
    ax.text(0.03, 0.36, "fit: isotonic (monotone), no smoothing length", ts);
    ax.text(0.03, 0.20, "thickness: between 10 % and 90 % of the slip", ts);
  }
  plot::save(fig, stem);
  return true;
}

void fig_reaction(const std::string& stem, const RunAnalysis& a) {
  plot::Figure fig(560, 340);
  plot::Axes& ax = fig.axes();
  ax.title("Force of the sand on the block, " + g_label(a.g_level) + " g");
  ax.xlabel("throw h (mm)").ylabel("force (kN per m)");
  std::vector<double> fx, fy;
  for (double v : a.reaction_fx) fx.push_back(v * 1e-3);
  for (double v : a.reaction_fy) fy.push_back(v * 1e-3);
  plot::Style sx = line_style("horizontal Fx", plot::cycle_color(0));
  sx.marker = plot::Marker::Circle;
  sx.marker_size = 3;
  plot::Style sy = line_style("vertical Fy", plot::cycle_color(1));
  sy.marker = plot::Marker::Square;
  sy.marker_size = 3;
  ax.line(mm(a.reaction_throw_m), fx, sx);
  ax.line(mm(a.reaction_throw_m), fy, sy);
  ax.legend(plot::Loc::Best);
  plot::save(fig, stem);
}

void fig_metrics(const std::string& stem, const RunAnalysis& a) {
  plot::Figure fig(560, 520, 2, 1);
  fig.share_x();
  std::vector<double> up, start, end, slope;
  for (const analysis::SurfaceMetrics& m : a.metrics) {
    up.push_back(m.plateau_uplift_m * 1e3);
    start.push_back(m.zone_start_x_m * 1e3);
    end.push_back(m.zone_end_x_m * 1e3);
    slope.push_back(m.max_slope_deg);
  }
  const std::vector<double> h = mm(a.profiles.throw_m);
  plot::Axes& a0 = fig.axes(0);
  a0.title("Surface deformation zone vs throw, " + g_label(a.g_level) + " g");
  a0.ylabel("x (mm)");
  plot::Style s0 = line_style("deformation begins (hanging-wall edge)", plot::cycle_color(0));
  s0.marker = plot::Marker::Circle;
  s0.marker_size = 3;
  plot::Style s1 = line_style("footwall edge", plot::cycle_color(1));
  s1.marker = plot::Marker::Square;
  s1.marker_size = 3;
  a0.line(h, start, s0).line(h, end, s1);
  if (!a.windows.geometry.normal) {  // the paper's (reverse) reference
    plot::Style ref = line_style("paper: about -60 mm", plot::Color::gray(0.4), 1.0);
    ref.dash = plot::Dash::Dashed;
    a0.hline(-60.0, ref);
  }
  a0.legend(plot::Loc::Best);
  plot::Axes& a1 = fig.axes(1, 0);
  a1.xlabel("throw h (mm)").ylabel("value");
  plot::Style s2 = line_style(std::string("plateau ") +
                                  (a.windows.geometry.normal ? "subsidence" : "uplift") + " (mm)",
                              plot::cycle_color(2));
  s2.marker = plot::Marker::Diamond;
  s2.marker_size = 3;
  plot::Style s3 = line_style("max surface slope (°)", plot::cycle_color(3));
  s3.marker = plot::Marker::TriangleUp;
  s3.marker_size = 3;
  a1.line(h, up, s2).line(h, slope, s3);
  a1.legend(plot::Loc::Best);
  plot::save(fig, stem);
}

Json zone_json(const RunAnalysis& a) {
  const double N = a.g_level;
  Json z = Json::object();
  Json levels = Json::array();
  for (const analysis::ZoneLevel& l : a.zone.levels) {
    Json e = Json::object();
    e.set("layer", l.tag);
    set_length(e, "elevation", l.elevation_m, N);
    set_length(e, "upper_x", l.upper_x_m, N);
    set_length(e, "upper_y", l.upper_y_m, N);
    set_length(e, "lower_x", l.lower_x_m, N);
    set_length(e, "lower_y", l.lower_y_m, N);
    set_length(e, "width", l.width_m, N);
    set_length(e, "centre_x", l.centre_x_m, N);
    set_length(e, "band_width", l.band_width_m, N);
    levels.push(std::move(e));
  }
  z.set("levels", std::move(levels));
  Json aside = Json::array();  // levels whose hinge broke a bound's continuity (distortion_zone.h)
  for (const analysis::SetAsideLevel& l : a.zone.set_aside) {
    Json e = Json::object();
    e.set("layer", l.tag);
    set_length(e, "elevation", l.elevation_m, N);
    e.set("bound", l.upper ? "upper" : "lower");
    set_length(e, "residual", l.residual_m, N);
    set_length(e, "tolerance", l.tolerance_m, N);
    aside.push(std::move(e));
  }
  z.set("set_aside_levels", std::move(aside));
  std::size_t both = 0;
  for (const analysis::LayerHinges& h : a.hinges) both += h.hinges.found() ? 1 : 0;
  z.set("layers", static_cast<long>(a.hinges.size()));
  z.set("layers_with_both_hinges", static_cast<long>(both));
  set_length(z, "mean_width", a.zone.mean_width_m, N);
  set_length(z, "max_width", a.zone.max_width_m, N);
  set_length(z, "mean_band_width", a.zone.mean_band_width_m, N);
  z.set("near_surface_dip_deg", a.zone.near_surface_dip_deg);
  if (a.zone.dip_not_found.empty())
    z.set("near_surface_dip_not_found", Json());
  else
    z.set("near_surface_dip_not_found", a.zone.dip_not_found);
  z.set("fault_dip_deg", a.dip_deg);
  z.set("curves_over_footwall", a.curves_over_footwall);
  return z;
}

}  // namespace

namespace {

// The surface: every capture's profile metrics (kept only where the profile reached both
// windows), the force on the block, and when the rupture outcropped.
void analyze_surface(const std::string& dir, const World& w1,
                     double dmax, RunAnalysis& a, const StageContext* ctx) {
  const AnalysisWindows& win = a.windows;
  a.profiles = read_profiles(dir);
  if (fs::exists(dir + "/reaction.csv")) {
    const CsvTable r = read_csv(dir + "/reaction.csv", {"throw_mm", "fx_N_per_m", "fy_N_per_m"});
    a.reaction_throw_m = r.values("throw_mm");
    for (double& v : a.reaction_throw_m) v *= 1e-3;
    a.reaction_fx = r.values("fx_N_per_m");
    a.reaction_fy = r.values("fy_N_per_m");
  }
  double ddx = 0, ddy = 0;
  w1.group_displacement(kBlockGroup, ddx, ddy);
  a.final_throw_m = std::fabs(ddy);
  for (std::size_t k = 0; k < a.profiles.dy_m.size(); ++k) {
    const auto& dy = a.profiles.dy_m[k];
    a.checked.push_back(analysis::check_windows(win.placed, win.geometry, a.profiles.x_m, dy,
                                                a.profiles.throw_m[k],
                                                win.metrics.smoothing_half_width_m, dmax));
    a.metrics.push_back(analysis::only_measured(
        analysis::surface_metrics(a.profiles.x_m, dy, win.metrics), a.checked.back()));
  }
  if (!a.metrics.empty()) {
    a.final_metrics = a.metrics.back();
    a.final_windows = a.checked.back();
    a.not_measured = analysis::box_advice(win.geometry, a.final_windows);
  }
  if (!a.profiles.dy_m.empty() && a.not_measured.empty()) {
    a.outcrop = analysis::rupture_outcrop_throw(a.profiles.throw_m, a.profiles.x_m,
                                                a.profiles.dy_m, win.outcrop);
    a.slope_outcrop_throw_m = analysis::first_throw_slope_exceeds(
        a.profiles.throw_m, a.profiles.x_m, a.profiles.dy_m, 30.0, win.metrics);
  }
  if (!a.not_measured.empty() && ctx)
    ctx->event("analyze", fs::path(dir).filename().string() + ": surface metrics not measured: " +
                              a.not_measured);
}

// Inside the bed: the marker layers' hinges and the distortion zone, the surface's horizontal
// strain, the disks' shear strain and rotation, and the band from the strain field.
struct DiskFields {
  std::vector<double> shear, rotation_deg;  // per matched disk (NaN: no strain)
};
DiskFields analyze_interior(const ExperimentConfig& c, const World& w0, const Matched& m,
                            RunAnalysis& a) {
  const AnalysisWindows& win = a.windows;
  const std::vector<double> grid =
      analysis::uniform_samples(win.hinges.x_min_m, win.hinges.x_max_m, win.hinge_grid_m);
  a.hinges = analysis::layer_hinges_from_disks(m.x0, m.y0, m.x1, m.y1, m.tag, grid, win.hinges);
  // the surface marker layer (within half a spacing of the top) stays out of the dip fit
  a.zone = analysis::distortion_zone(
      a.hinges, 3, c.specimen.height_m - 0.5 * c.specimen.marker_spacing_m);
  a.curves_over_footwall =
      std::isfinite(a.zone.near_surface_dip_deg) && a.zone.near_surface_dip_deg < a.dip_deg;

  const std::vector<double> scan_x = analysis::uniform_samples(
      c.fault.scan_x_min_m, c.fault.scan_x_max_m, c.fault.scan_spacing_m);
  const analysis::SurfaceScan s0 = analysis::scan_surface(m.x0, m.y0, m.r, scan_x, scan_options(w0));
  const analysis::StrainExtremes ex = analysis::strain_extremes(
      analysis::horizontal_strain(m.x0, m.x1, scan_x, win.metrics.smoothing_half_width_m,
                                  analysis::surface_disks(s0)),
      win.hinges.x_min_m, win.hinges.x_max_m);
  a.max_extension = ex.max_extension, a.x_max_extension_m = ex.x_max_extension_m;
  a.max_shortening = ex.max_shortening, a.x_max_shortening_m = ex.x_max_shortening_m;

  const std::vector<analysis::DiskStrain> ds =
      analysis::disk_strain(m.x0, m.y0, m.x1, m.y1, win.strain_cutoff_m);
  DiskFields f;
  f.shear.resize(ds.size());
  f.rotation_deg.resize(ds.size());
  for (std::size_t i = 0; i < ds.size(); ++i) {
    f.shear[i] = ds[i].ok ? ds[i].shear : kNaN;
    f.rotation_deg[i] = (m.th1[i] - m.th0[i]) * 180.0 / std::numbers::pi;
    if (ds[i].ok && (!std::isfinite(a.max_shear_strain) || ds[i].shear > a.max_shear_strain))
      a.max_shear_strain = ds[i].shear;
  }
  // the band from the strain field, in slabs at the marker layers' elevations (not the surface's)
  analysis::BandOptions bo;
  for (double y = c.specimen.marker_spacing_m; y < c.specimen.height_m - 0.5 * c.specimen.marker_spacing_m;
       y += c.specimen.marker_spacing_m)
    bo.elevations_m.push_back(y);
  bo.x_min_m = win.hinges.x_min_m;
  bo.x_max_m = win.hinges.x_max_m;
  a.band = analysis::band_from_strain(m.x1, m.y1, f.shear, bo);
  // the same band's thickness from the slip across it, disk by disk (no smoothing), over a
  // window of half the bed's height either side of the centreline (the same for every disk size)
  analysis::SlipZoneOptions so;
  so.slab_m = bo.slab_m;
  so.half_window_m = a.overrides.slip_half_window_m > 0 ? a.overrides.slip_half_window_m : 0.5 * c.specimen.height_m;
  if (a.overrides.slip_end_fraction > 0) so.end_fraction = a.overrides.slip_end_fraction;
  so.x_min_m = win.interior_x_min_m;
  so.x_max_m = win.interior_x_max_m;
  a.band_slip = analysis::band_from_slip(m.x0, m.y0, m.x1, m.y1, a.band, so);
  return f;
}

// The simulated profiles against output.measured_profiles_csv at this g-level's throws.
void compare_measured(const ExperimentConfig& c, RunAnalysis& a) {
  if (c.output.measured_profiles_csv.empty() || !fs::exists(c.output.measured_profiles_csv)) return;
  const double N = a.g_level;
  for (MeasuredProfile& mp : read_measured_profiles(c.output.measured_profiles_csv)) {
    if (std::fabs(mp.g_level - N) > 1e-6) continue;
    for (std::size_t k = 0; k < a.profiles.target_m.size(); ++k) {
      if (std::fabs(a.profiles.target_m[k] - mp.throw_m) > 1e-4) continue;
      MeasuredComparison mc;
      mc.throw_m = mp.throw_m;
      // the simulated profile at the measured x (measured values are finite: checked at load)
      const analysis::ProfileMisfit fit =
          analysis::profile_misfit(mp.x_m, mp.dy_m, a.profiles.x_m, a.profiles.dy_m[k]);
      mc.rms_m = fit.rms_m;
      mc.max_abs_m = fit.max_abs_m;
      mc.points = fit.points;
      a.measured.push_back(mc);
      break;
    }
    a.measured_profiles.push_back(std::move(mp));
  }
}

void write_run_figures(const ExperimentConfig& c, const std::string& out, const Matched& m,
                       const World& w1, const DiskFields& f, RunAnalysis& a) {
  const double N = a.g_level;
  const std::vector<double>& shear = f.shear;
  const std::vector<double>& rot = f.rotation_deg;
  const std::string g = g_label(N);
  fig_profiles(out + "/fig8_profiles", a, c, false);
  fig_profiles(out + "/fig17_profiles_snapshots", a, c, true);
  fig_markers(out + "/fig19_markers_zone", a, m, w1, c);
  const auto [x0, x1] = closeup_mm(c);
  draw_bed(out + "/bed_layers", w1,
           "Faulted bed at " + g + " g, h = " + throw_text(a.final_throw_m) +
               ", coloured by marker layer",
           {x0, x1});
  fig_disk_values(out + "/bed_shear_strain", "Shear strain since the start of faulting, " + g + " g",
                  m, shear, "shear strain", false, c, wall_lines_mm(w1));
  fig_disk_values(out + "/bed_rotation", "Disk rotation since the start of faulting, " + g + " g",
                  m, rot, "rotation (°)", true, c, wall_lines_mm(w1));
  const bool slip_drawn = fig_band_slip(out + "/band_slip", a);
  if (!a.reaction_throw_m.empty()) fig_reaction(out + "/reaction", a);
  if (!a.metrics.empty()) fig_metrics(out + "/surface_metrics", a);
  a.figures = {"analysis/fig8_profiles", "analysis/fig17_profiles_snapshots",
               "analysis/fig19_markers_zone", "analysis/bed_layers",
               "analysis/bed_shear_strain", "analysis/bed_rotation"};
  if (slip_drawn) a.figures.push_back("analysis/band_slip");
  if (!a.reaction_throw_m.empty()) a.figures.push_back("analysis/reaction");
  if (!a.metrics.empty()) a.figures.push_back("analysis/surface_metrics");
}

Json run_summary_json(const RunAnalysis& a, const std::string& dir) {
  const double N = a.g_level;
  const AnalysisWindows& win = a.windows;
  Json j = Json::object();
  j.set("stage", "analyze");
  j.set("g_level", N);
  j.set("run", fs::path(dir).filename().string());
  j.set("prototype_scale", N);
  set_length(j, "height", a.height_m, N);
  set_length(j, "final_throw", a.final_throw_m, N);
  j.set("final_throw_ratio_percent", 100.0 * a.final_throw_m / a.height_m);
  {
    Json su = metrics_json(a.final_metrics, N);
    windows_json(su, a.final_windows, a.not_measured, N);
    j.set("surface", std::move(su));
  }
  Json by = Json::array();
  for (std::size_t k = 0; k < a.metrics.size(); ++k) {
    Json e = metrics_json(a.metrics[k], N);
    windows_json(e, a.checked[k], analysis::box_advice(win.geometry, a.checked[k]), N);
    set_length(e, "throw", a.profiles.throw_m[k], N);
    by.push(std::move(e));
  }
  j.set("surface_by_throw", std::move(by));
  Json hs = Json::object();
  hs.set("max_extension", a.max_extension);
  set_length(hs, "x_max_extension", a.x_max_extension_m, N);
  hs.set("max_shortening", a.max_shortening);
  set_length(hs, "x_max_shortening", a.x_max_shortening_m, N);
  j.set("horizontal_strain", std::move(hs));
  j.set("distortion_zone", zone_json(a));
  Json oc = Json::object();
  if (a.not_measured.empty())
    oc.set("reached", a.outcrop.reached);
  else
    oc.set("reached", Json()), oc.set("not_measured", a.not_measured);
  set_length(oc, "throw", a.outcrop.throw_m, N);
  oc.set("throw_ratio_percent", 100.0 * a.outcrop.throw_m / a.height_m);
  {
    std::vector<double> w = a.outcrop.increment_width_m;
    for (double& v : w) v *= 1e3;
    oc.set("increment_width_mm", Json::array(w));
  }
  set_length(oc, "max_increment_width", win.outcrop.max_width_m, N);
  set_length(oc, "throw_slope_over_30deg", a.slope_outcrop_throw_m, N);
  j.set("rupture_outcrop", std::move(oc));
  Json sh = Json::object();
  sh.set("max_shear_strain", a.max_shear_strain);
  set_length(sh, "neighbour_cutoff", win.strain_cutoff_m, N);
  j.set("particles", std::move(sh));
  {  // the band's thickness perpendicular to its centreline, from the shear strain (band.h)
    Json bs = Json::object();
    band_levels(bs, a.band.slices, N, [N](Json& e, const analysis::BandSlice& s) {
      set_length(e, "centre_x", s.centre_x_m, N);
      set_length(e, "horizontal_width", s.width_m, N);
      e.set("centreline_dip_deg", s.dip_deg);
      set_length(e, "thickness", s.thickness_m, N);
      e.set("peak_shear_strain", s.peak_strain);
      e.set("background_shear_strain", s.background_strain);
    });
    set_length(bs, "mean_band_thickness", a.band.mean_thickness_m, N);
    set_length(bs, "mean_horizontal_width", a.band.mean_width_m, N);
    bs.set("levels_measured", static_cast<long>(a.band.measured));
    j.set("band_from_strain", std::move(bs));
  }
  {  // the same band's thickness from the slip across it (band_slip.h)
    Json bd = Json::object();
    band_levels(bd, a.band_slip.slices, N, [N](Json& e, const analysis::SlipZoneSlice& s) {
      set_length(e, "centre_x", s.centre_x_m, N);
      e.set("centreline_dip_deg", s.dip_deg);
      set_length(e, "slip", s.slip_m, N);
      set_length(e, "thickness_10_90", s.thickness_m, N);
      set_length(e, "thickness_25_75", s.core_thickness_m, N);
      set_length(e, "s_10", s.s10_m, N);
      set_length(e, "s_90", s.s90_m, N);
      set_length(e, "hanging_wall_level", s.hanging_wall_level_m, N);
      set_length(e, "footwall_level", s.footwall_level_m, N);
      e.set("disks", static_cast<long>(s.disks));
    });
    set_length(bd, "mean_band_thickness", a.band_slip.mean_thickness_m, N);
    set_length(bd, "mean_core_thickness", a.band_slip.mean_core_thickness_m, N);
    set_length(bd, "half_window", a.band_slip.half_window_m, N);
    bd.set("end_fraction", a.band_slip.end_fraction);
    bd.set("window_from", a.overrides.slip_half_window_m > 0 || a.overrides.slip_end_fraction > 0
                              ? "scarp analyze --slip-half-window-m / --slip-end-fraction"
                              : "half the bed's height, outer quarters");
    bd.set("levels_measured", static_cast<long>(a.band_slip.measured));
    j.set("band_from_slip", std::move(bd));
  }
  Json re = Json::object();
  if (!a.reaction_fy.empty()) {
    re.set("final_fx_N_per_m", a.reaction_fx.back());
    re.set("final_fy_N_per_m", a.reaction_fy.back());
    re.set("max_abs_fy_N_per_m", std::fabs(*std::max_element(
        a.reaction_fy.begin(), a.reaction_fy.end(),
        [](double p, double q) { return std::fabs(p) < std::fabs(q); })));
  }
  j.set("reaction", std::move(re));
  Json me = Json::array();
  for (const MeasuredComparison& mc : a.measured) {
    Json e = Json::object();
    e.set("throw_mm", mc.throw_m * 1e3);
    e.set("rms_mm", mc.rms_m * 1e3);
    e.set("max_abs_mm", mc.max_abs_m * 1e3);
    e.set("points", static_cast<long>(mc.points));
    me.push(std::move(e));
  }
  j.set("measured", std::move(me));
  Json op = Json::object();
  set_length(op, "smoothing_half_width", win.metrics.smoothing_half_width_m, N);
  set_length(op, "outcrop_smoothing_half_width", win.outcrop.metrics.smoothing_half_width_m, N);
  set_length(op, "plateau_x_min", win.metrics.plateau_x_min_m, N);
  set_length(op, "plateau_x_max", win.metrics.plateau_x_max_m, N);
  set_length(op, "far_field_x_min", win.metrics.far_field_x_min_m, N);
  set_length(op, "far_field_x_max", win.metrics.far_field_x_max_m, N);
  set_length(op, "hinge_x_min", win.hinges.x_min_m, N);
  set_length(op, "hinge_x_max", win.hinges.x_max_m, N);
  set_length(op, "hinge_grid", win.hinge_grid_m, N);
  set_length(op, "grain", a.grain_m, N);
  op.set("grain_from", a.grain_given ? "scarp analyze --grain-m" : "the largest disk diameter");
  j.set("options", std::move(op));
  std::vector<std::string> figs;
  for (const std::string& f : a.figures) figs.push_back(f.substr(std::string("analysis/").size()));
  j.set("figures", Json::array(figs));
  return j;
}

}  // namespace

RunAnalysis analyze_fault_run(const ExperimentConfig& c, const std::string& dir, bool figures,
                              const StageContext* ctx, const AnalysisOverrides& o) {
  const double grain_m = o.grain_m;
  const std::string initial = dir + "/" + layout::kInitialSpecimen;
  const std::string final_bed = dir + "/" + layout::kFinalSpecimen;
  if (!fs::exists(initial) || !fs::exists(final_bed) ||
      !fs::exists(dir + "/" + layout::kProfiles))
    throw InputError(dir + ": not a finished fault run (needs initial.scarp, specimen.scarp and "
                           "profiles.csv; run scarp fault first)");
  RunAnalysis a;
  a.dir = dir;
  SpecimenInfo i0, i1;
  const World w0 = load_specimen(initial, &i0);
  const World w1 = load_specimen(final_bed, &i1);
  a.g_level = i1.g_level;
  a.height_m = c.specimen.height_m;
  a.dip_deg = c.fault.dip_deg;
  double dmax = 0;
  for (double r : w1.radius()) dmax = std::max(dmax, 2.0 * r);
  a.grain_m = grain_m > 0 ? grain_m : dmax;
  a.grain_given = grain_m > 0;
  a.overrides = o;
  a.windows = analysis_windows(c, a.grain_m);

  // (the windows' flatness tolerance is the disks' own: their bumps, whatever the grain given)
  analyze_surface(dir, w1, dmax, a, ctx);
  const Matched m = match_states(w0, w1);
  const DiskFields f = analyze_interior(c, w0, m, a);
  compare_measured(c, a);

  const std::string out = dir + "/" + layout::kRunAnalysis;
  fs::create_directories(out);
  if (figures) write_run_figures(c, out, m, w1, f, a);
  write_json(out + "/summary.json", run_summary_json(a, dir));
  if (ctx)
    ctx->event("analyze", fs::path(dir).filename().string() + ": band width " +
                              std::to_string(a.zone.mean_band_width_m * 1e3) + " mm, " +
                              std::to_string(a.zone.levels.size()) + " layers with both hinges");
  return a;
}

namespace {

// The fault-<N>g folders under root, ascending N.
std::vector<std::pair<double, std::string>> find_runs(const ExperimentConfig& c) {
  std::map<double, std::string> runs;  // untagged runs only (a tagged one is a comparison)
  for (const layout::FaultRunDir& d : layout::fault_run_dirs(c.output.dir))
    if (d.tag.empty() && fault_finished(d.path)) runs.emplace(d.g_level, d.path);
  return {runs.begin(), runs.end()};
}

}  // namespace

namespace {

// Fig. 9 (the g-levels' profiles stacked), Fig. 19 (their distortion zones on one picture)
// and the zone's width by elevation.
void write_study_figures(const ExperimentConfig& c, const std::vector<MeasuredProfile>& meas,
                         const std::string& out, StudyAnalysis& s) {
  // Fig. 9: the g-levels stacked, highest on top as in the paper
  const int n = static_cast<int>(s.runs.size());
  plot::Figure fig(640, 0, n, 1);
  fig.share_x();
  fig.title("Surface deformation profiles at different g-levels (cf. Fig. 9)");
  const auto [x0, x1] = closeup_mm(c);
  for (int p = 0; p < n; ++p) {
    const RunAnalysis& a = s.runs[static_cast<std::size_t>(n - 1 - p)];
    plot::Axes& ax = fig.axes(p, 0);
    ax.title(fmt::format("({}) {} g", static_cast<char>('a' + p), g_label(a.g_level)));
    ax.ylabel("dy (mm)").xlim(x0, x1);
    if (p == n - 1) ax.xlabel("x (mm)");
    const std::size_t K = a.profiles.dy_m.size();
    for (std::size_t k = 0; k < K; ++k) {
      const double t = a.profiles.target_m[k];
      bool snap = k + 1 == K;
      for (double st : c.fault.snapshot_throws_m) snap = snap || std::fabs(st - t) < 1e-9;
      if (!snap) continue;
      const plot::Color col = plot::colormap(
          plot::Colormap::Viridis, K > 1 ? 0.9 * static_cast<double>(k) / static_cast<double>(K - 1) : 0.0);
      ax.line(mm(a.profiles.x_m), mm(smoothed(a, k)),
              line_style(p == 0 ? "h = " + throw_text(t) : "", col));
      std::vector<MeasuredProfile> mine;
      for (const MeasuredProfile& mp : meas)
        if (std::fabs(mp.g_level - a.g_level) < 1e-6) mine.push_back(mp);
      draw_measured(ax, mine, t, false);
    }
    if (p == 0) ax.legend(plot::Loc::UpperRight);
  }
  plot::save(fig, out + "/fig9_profiles_by_g");
  s.figures.push_back("analyze/fig9_profiles_by_g");

  // Fig. 19: the distortion zones of the g-levels on one picture
  plot::Figure zf(640, 0);
  plot::Axes& ax = zf.axes();
  ax.title("Major distortion zone at each g-level (cf. Fig. 19)");
  ax.xlabel("x (mm)").ylabel("y (mm)").equal_aspect();
  ax.xlim(x0, x1).ylim(0, (c.specimen.height_m + c.fault.throw_m) * 1e3 + 10);
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    const RunAnalysis& a = s.runs[r];
    std::vector<double> ux, uy, lx, ly;
    for (const analysis::ZoneLevel& z : a.zone.levels) {
      ux.push_back(z.upper_x_m * 1e3), uy.push_back(z.upper_y_m * 1e3);
      lx.push_back(z.lower_x_m * 1e3), ly.push_back(z.lower_y_m * 1e3);
    }
    const plot::Color col = plot::cycle_color(r);
    plot::Style up = line_style(g_label(a.g_level) + " g upper", col, 1.6);
    up.marker = plot::Marker::Square;
    up.marker_size = 3.5;
    plot::Style lo = line_style(g_label(a.g_level) + " g lower", col, 1.6);
    lo.dash = plot::Dash::Dashed;
    lo.marker = plot::Marker::Circle;
    lo.marker_size = 3.5;
    if (!ux.empty()) ax.line(ux, uy, up);
    if (!lx.empty()) ax.line(lx, ly, lo);
  }
  const double b = c.fault.dip_deg * std::numbers::pi / 180.0;
  const double fx[2] = {0.0, c.specimen.height_m / std::tan(b) * 1e3},
               fy[2] = {0.0, c.specimen.height_m * 1e3};
  plot::Style fs_ = line_style("fault plane projected", plot::Color::gray(0.5), 1.0);
  fs_.dash = plot::Dash::Dotted;
  ax.line(fx, fy, fs_);
  ax.legend(plot::Loc::UpperRight);
  plot::save(zf, out + "/fig19_zones_by_g");
  s.figures.push_back("analyze/fig19_zones_by_g");

  // band width against elevation
  plot::Figure wf(560, 360);
  plot::Axes& wa = wf.axes();
  wa.title("Width of the distortion zone by elevation");
  wa.xlabel("band width (mm)").ylabel("elevation of the layer (mm)");
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    std::vector<double> wv, ev;
    for (const analysis::ZoneLevel& z : s.runs[r].zone.levels)
      wv.push_back(z.width_m * 1e3), ev.push_back(z.elevation_m * 1e3);
    plot::Style st = line_style(g_label(s.runs[r].g_level) + " g", plot::cycle_color(r));
    st.marker = plot::Marker::Circle;
    st.marker_size = 4;
    wa.line(wv, ev, st);
  }
  wa.legend(plot::Loc::Best);
  plot::save(wf, out + "/zone_width_by_elevation");
  s.figures.push_back("analyze/zone_width_by_elevation");
}

Json study_summary_json(const StudyAnalysis& s) {
  Json j = Json::object();
  j.set("stage", "analyze-study");
  Json runs = Json::array();
  for (const RunAnalysis& a : s.runs) {
    Json e = Json::object();
    e.set("g_level", a.g_level);
    e.set("run", fs::path(a.dir).filename().string());
    e.set("summary", fs::path(a.dir).filename().string() + "/" + layout::kRunAnalysis + "/summary.json");
    set_length(e, "mean_band_width", a.zone.mean_band_width_m, a.g_level);
    set_length(e, "mean_width", a.zone.mean_width_m, a.g_level);
    set_length(e, "zone_start_x", a.final_metrics.zone_start_x_m, a.g_level);
    set_length(e, "scarp_x", a.final_metrics.scarp_x_m, a.g_level);
    e.set("max_slope_deg", a.final_metrics.max_slope_deg);
    e.set("near_surface_dip_deg", a.zone.near_surface_dip_deg);
    set_length(e, "outcrop_throw", a.outcrop.throw_m, a.g_level);
    runs.push(std::move(e));
  }
  j.set("runs", std::move(runs));
  Json tr = Json::object();
  tr.set("judged", s.runs.size() >= 2);
  tr.set("widest_band_at_lowest_g", s.widest_band_at_lowest_g);
  tr.set("narrowest_band_at_highest_g", s.narrowest_band_at_highest_g);
  tr.set("steepest_slope_at_lowest_g", s.steepest_slope_at_lowest_g);
  j.set("trends", std::move(tr));
  std::vector<std::string> figs;
  for (const std::string& f : s.figures) figs.push_back(f.substr(std::string("analyze/").size()));
  j.set("figures", Json::array(figs));
  return j;
}

}  // namespace

StudyAnalysis analyze_study(const ExperimentConfig& c, const StageContext& ctx) {
  StudyAnalysis s;
  for (const auto& [g, d] : find_runs(c)) s.runs.push_back(analyze_fault_run(c, d, c.output.figures, &ctx));
  const std::string out = layout::stage_dir(c.output.dir, layout::kAnalyze);
  fs::create_directories(out);
  std::vector<MeasuredProfile> meas;
  if (!c.output.measured_profiles_csv.empty() && fs::exists(c.output.measured_profiles_csv))
    meas = read_measured_profiles(c.output.measured_profiles_csv);

  // the paper's orderings on this study's single runs (a sweep judges them over seeds)
  std::vector<double> band, slope;
  for (const RunAnalysis& r : s.runs) {
    band.push_back(r.zone.mean_band_width_m);
    slope.push_back(r.final_metrics.max_slope_deg);
  }
  s.widest_band_at_lowest_g = analysis::single_run_extreme(band, true, +1);
  s.narrowest_band_at_highest_g = analysis::single_run_extreme(band, false, -1);
  s.steepest_slope_at_lowest_g = analysis::single_run_extreme(slope, true, +1);

  if (c.output.figures && !s.runs.empty()) write_study_figures(c, meas, out, s);
  write_json(out + "/summary.json", study_summary_json(s));
  return s;
}

}  // namespace scarp
