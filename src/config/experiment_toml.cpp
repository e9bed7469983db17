#include "config/experiment_toml.h"

#include "config/toml_parser.h"  // toml++ (inline under the sanitizers)
#include "config/toml_unicode_workaround.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <type_traits>
#include <utility>
#include <vector>
#include <fmt/format.h>

#include "engine/errors.h"
#include "io/measured_data.h"

namespace scarp {

namespace {

using config_detail::from_toml_text;  // text out of toml++ (toml_unicode_workaround.h)

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxErrors = 25;  // more than this: the rest are summarised
constexpr std::size_t kMaxList = 10000;  // longest accepted array

// ----- the rules a value must satisfy -----
struct Rule {
  double lo = -kInf, hi = kInf;  // numbers (every element of a list)
  bool lo_open = false, hi_open = false;
  bool nonempty = false;         // strings and lists
  bool increasing = false;       // lists: strictly increasing
  bool distinct = false;         // lists: no value twice
  const char* const* choices = nullptr;  // strings: one of these (null-terminated)
  const char* unit = "";         // for messages
};

constexpr const char* kSenses[] = {"reverse", "normal", nullptr};

constexpr Rule positive(const char* unit) { return Rule{.lo = 0, .lo_open = true, .unit = unit}; }
constexpr Rule nonneg(const char* unit) { return Rule{.lo = 0, .unit = unit}; }
constexpr Rule at_least(double a, const char* unit = "") { return Rule{.lo = a, .unit = unit}; }

// The one list of every key: table ("" = top level), key = the struct field's name, the field,
// its rule.  Parsing, validation, dumping, the fingerprint and the key suggestions all come
// from here, so they cannot disagree.
template <class C, class V>
void for_each_field(C& c, V&& v) {
  v("", "name", c.name, Rule{.nonempty = true});
  v("", "threads", c.threads, Rule{.lo = 0, .hi = 4096});

  auto& s = c.specimen;
  v("specimen", "box_left_m", s.box_left_m, Rule{.hi = 0, .hi_open = true, .unit = "m"});
  v("specimen", "box_right_m", s.box_right_m, positive("m"));
  v("specimen", "height_m", s.height_m, positive("m"));
  v("specimen", "radii_m", s.radii_m, Rule{.lo = 0, .lo_open = true, .nonempty = true, .unit = "m"});
  v("specimen", "count_fractions", s.count_fractions, Rule{.lo = 0, .hi = 1, .nonempty = true});
  v("specimen", "layers", s.layers, at_least(1));
  v("specimen", "layer_thickness_m", s.layer_thickness_m, positive("m"));
  v("specimen", "disks_per_layer", s.disks_per_layer, at_least(1));
  v("specimen", "density_kg_m3", s.density_kg_m3, positive("kg/m^3"));
  v("specimen", "target_unit_weight_kN_m3", s.target_unit_weight_kN_m3, nonneg("kN/m^3"));
  v("specimen", "deposition_friction", s.deposition_friction, nonneg(""));
  v("specimen", "deposition_damping", s.deposition_damping, Rule{.lo = 0, .hi = 1, .hi_open = true});
  v("specimen", "settle_ratio", s.settle_ratio, Rule{.lo = 0, .hi = 1, .lo_open = true});
  v("specimen", "settle_max_steps", s.settle_max_steps, at_least(1));
  v("specimen", "marker_spacing_m", s.marker_spacing_m, positive("m"));
  v("specimen", "marker_thickness_m", s.marker_thickness_m, nonneg("m"));
  v("specimen", "seed", s.seed, Rule{});

  auto& k = c.contact;
  v("contact", "kn0_N_m", k.kn0_N_m, positive("N/m"));
  v("contact", "stiffness_exponent", k.stiffness_exponent, Rule{.lo = 0, .hi = 1, .hi_open = true});
  v("contact", "kn_over_ks", k.kn_over_ks, positive(""));
  v("contact", "reference_depth_m", k.reference_depth_m, positive("m"));
  v("contact", "depth_floor_m", k.depth_floor_m, positive("m"));
  v("contact", "stress_dependent", k.stress_dependent, Rule{});
  v("contact", "stiffness_refresh_s", k.stiffness_refresh_s, nonneg("s"));
  v("contact", "surface_bin_m", k.surface_bin_m, nonneg("m"));
  v("contact", "wall_kn_N_m", k.wall_kn_N_m, positive("N/m"));
  v("contact", "wall_ks_N_m", k.wall_ks_N_m, positive("N/m"));
  v("contact", "friction", k.friction, nonneg(""));
  v("contact", "wall_friction", k.wall_friction, nonneg(""));
  v("contact", "rolling_friction", k.rolling_friction, nonneg(""));
  v("contact", "wall_rolling_friction", k.wall_rolling_friction, nonneg(""));
  v("contact", "local_damping", k.local_damping, Rule{.lo = 0, .hi = 1, .hi_open = true});
  v("contact", "dt_safety", k.dt_safety, Rule{.lo = 0, .hi = 1, .lo_open = true});

  auto& g = c.consolidation;
  v("consolidation", "g_levels", g.g_levels, Rule{.lo = 1, .nonempty = true, .increasing = true, .unit = "g"});
  v("consolidation", "central_fraction", g.central_fraction, Rule{.lo = 0, .hi = 1, .lo_open = true});
  v("consolidation", "measure_radius_m", g.measure_radius_m, positive("m"));
  v("consolidation", "profile_points", g.profile_points, at_least(1));
  v("consolidation", "profile_columns", g.profile_columns, at_least(1));
  v("consolidation", "rest_window_s", g.rest_window_s, nonneg("s"));
  v("consolidation", "rest_tol_m", g.rest_tol_m, positive("m"));

  auto& b = c.calibration;
  v("calibration", "B_kPa", b.B_kPa, positive("kPa"));
  v("calibration", "m", b.m, Rule{.lo = 0, .hi = 1, .hi_open = true});
  v("calibration", "phi_deg", b.phi_deg, Rule{.lo = 0, .hi = 90, .lo_open = true, .hi_open = true, .unit = "degrees"});
  v("calibration", "kn0_grid_N_m", b.kn0_grid_N_m, Rule{.lo = 0, .lo_open = true, .nonempty = true, .distinct = true, .unit = "N/m"});
  v("calibration", "m_grid", b.m_grid, Rule{.lo = 0, .hi = 1, .hi_open = true, .nonempty = true, .distinct = true});
  v("calibration", "m_for_kn0_sweep", b.m_for_kn0_sweep, Rule{.lo = 0, .hi = 1, .hi_open = true});
  v("calibration", "kn0_for_m_sweep", b.kn0_for_m_sweep, positive("N/m"));
  v("calibration", "measured_csv", b.measured_csv, Rule{});
  v("calibration", "column_width_m", b.column_width_m, nonneg("m"));
  v("calibration", "enabled", b.enabled, Rule{});
  v("calibration", "strength_rolling_friction_grid", b.strength_rolling_friction_grid, Rule{.lo = 0, .distinct = true});
  v("calibration", "strength_friction_grid", b.strength_friction_grid, Rule{.lo = 0, .distinct = true});
  v("calibration", "strength_confining_kPa", b.strength_confining_kPa, Rule{.lo = 0, .lo_open = true, .nonempty = true, .increasing = true, .unit = "kPa"});
  v("calibration", "target_dilation_deg", b.target_dilation_deg, Rule{.lo = -90, .hi = 90, .lo_open = true, .hi_open = true, .unit = "degrees"});
  v("calibration", "strength_tolerance_deg", b.strength_tolerance_deg, Rule{.lo = 0, .hi = 90, .unit = "degrees"});

  auto& f = c.fault;
  v("fault", "dip_deg", f.dip_deg, Rule{.lo = 0, .hi = 90, .lo_open = true, .hi_open = true, .unit = "degrees"});
  v("fault", "sense", f.sense, Rule{.choices = kSenses});
  v("fault", "throw_m", f.throw_m, positive("m"));
  v("fault", "speed_m_s", f.speed_m_s, nonneg("m/s"));
  v("fault", "g_levels", f.g_levels, Rule{.lo = 1, .nonempty = true, .distinct = true, .unit = "g"});
  v("fault", "profile_every_m", f.profile_every_m, positive("m"));
  v("fault", "snapshot_throws_m", f.snapshot_throws_m, Rule{.lo = 0, .lo_open = true, .increasing = true, .unit = "m"});
  v("fault", "scan_spacing_m", f.scan_spacing_m, positive("m"));
  v("fault", "scan_x_min_m", f.scan_x_min_m, Rule{.unit = "m"});
  v("fault", "scan_x_max_m", f.scan_x_max_m, Rule{.unit = "m"});
  v("fault", "max_inertial_number", f.max_inertial_number, Rule{.lo = 0, .hi = 1, .lo_open = true});
  v("fault", "local_damping", f.local_damping, Rule{.lo = -1, .hi = 1, .hi_open = true});
  v("fault", "kappa_as_at_g", f.kappa_as_at_g, Rule{.lo = 0, .unit = "g"});
  v("fault", "wall_friction", f.wall_friction, Rule{.lo = -1});

  auto& bx = c.biaxial;
  v("biaxial", "width_disks", bx.width_disks, at_least(5));
  v("biaxial", "aspect_ratio", bx.aspect_ratio, Rule{.lo = 0.5, .hi = 5});
  v("biaxial", "confining_kPa", bx.confining_kPa, Rule{.lo = 0, .lo_open = true, .nonempty = true, .increasing = true, .unit = "kPa"});
  v("biaxial", "axial_strain_end", bx.axial_strain_end, Rule{.lo = 0, .hi = 0.5, .lo_open = true});
  v("biaxial", "max_inertial_number", bx.max_inertial_number, Rule{.lo = 0, .hi = 1, .lo_open = true});
  v("biaxial", "servo_tolerance", bx.servo_tolerance, Rule{.lo = 0, .hi = 0.5, .lo_open = true});
  v("biaxial", "record_every", bx.record_every, Rule{.lo = 0, .hi = 0.1, .lo_open = true});

  auto& o = c.output;
  v("output", "dir", o.dir, Rule{.nonempty = true});
  v("output", "vtk", o.vtk, Rule{});
  v("output", "figures", o.figures, Rule{});
  v("output", "checkpoint_every_s", o.checkpoint_every_s, positive("s"));
  v("output", "measured_profiles_csv", o.measured_profiles_csv, Rule{});
}

constexpr const char* kTables[] = {"specimen", "contact", "consolidation", "calibration", "fault",
                                   "biaxial", "output"};

// ----- small text helpers -----
std::string num(double v) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  return std::string(buf, p);
}

// A number for a message: 12 significant digits (0.9, not 0.8999999999999999).
std::string approx(double v) {
  return fmt::format("{:.12g}", v);
}

// A TOML float literal that reads back as exactly v.
std::string toml_double(double v) {
  std::string s = num(v);
  if (s.find_first_of(".eEni") == std::string::npos) s += ".0";
  return s;
}

// Text quoted for a one-line message: control characters and quotes escaped, long text cut.
std::string quote(std::string_view s) {
  std::string out = "'";
  std::size_t n = 0;
  for (unsigned char ch : s) {
    if (++n > 80 && (ch & 0xC0) != 0x80) {  // cut at a code point's start
      out += "...";
      break;
    }
    if (ch < 0x20 || ch == 0x7f || ch == '\'' || ch == '\\') {
      out += fmt::format("\\x{:02x}", ch);
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "'";
}

std::string toml_string(std::string_view s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (ch < 0x20 || ch == 0x7f) {
          out += fmt::format("\\u{:04x}", ch);
        } else {
          out += static_cast<char>(ch);
        }
    }
  }
  return out + "\"";
}

std::string path_of(const char* table, std::string_view key) {
  return *table ? std::string(table) + "." + std::string(key) : std::string(key);
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

const char* type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a floating-point number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::date: return "a date";
    case toml::node_type::time: return "a time";
    case toml::node_type::date_time: return "a date-time";
    default: return "nothing";
  }
}

// An example of the right form for a key, from its default value.
template <class T>
std::string example(std::string_view key, const T& def) {
  std::string s = std::string(key) + " = ";
  if constexpr (std::is_same_v<T, double>) {
    s += toml_double(def);
  } else if constexpr (std::is_same_v<T, bool>) {
    s += def ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    s += toml_string(def.empty() ? std::string("file.csv") : def);
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    s += "[";
    for (std::size_t i = 0; i < def.size() && i < 4; ++i) s += (i ? ", " : "") + toml_double(def[i]);
    s += "]";
  } else {
    s += std::to_string(def);
  }
  return s;
}

std::string describe(const Rule& r) {
  std::string s;
  const bool lo = std::isfinite(r.lo), hi = std::isfinite(r.hi);
  if (lo) s += std::string(r.lo_open ? "> " : ">= ") + num(r.lo);
  if (lo && hi) s += " and ";
  if (hi) s += std::string(r.hi_open ? "< " : "<= ") + num(r.hi);
  if (*r.unit && (lo || hi)) s += std::string(" ") + r.unit;
  return s;
}

bool in_range(const Rule& r, double v) {
  if (!std::isfinite(v)) return false;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

// ----- the error collector -----
struct Pos {
  std::uint32_t line = 0, column = 0;
};

struct Ctx {
  std::string name;
  std::vector<std::string> errors;
  std::vector<Pos> error_pos;  // where each error is, to report them in file order
  std::map<std::string, Pos> where;  // key path (e.g. "fault.dip_deg") -> its value's position
  std::size_t dropped = 0;

  std::string at(Pos p) const {
    return p.line ? name + ":" + std::to_string(p.line) + ":" + std::to_string(p.column) : name;
  }
  Pos pos(const std::string& path) const {
    auto it = where.find(path);
    return it == where.end() ? Pos{} : it->second;
  }
  void error(Pos p, const std::string& what) {
    if (errors.size() < kMaxErrors) {
      errors.push_back(at(p) + ": " + what);
      error_pos.push_back(p);
    } else {
      ++dropped;
    }
  }
  // A problem with the combination of several keys: reported at the last of them that the file
  // sets (the one most likely just edited).
  void combo(std::initializer_list<const char*> paths, const std::string& what) {
    Pos best;
    for (const char* p : paths) {
      auto it = where.find(p);
      if (it != where.end() &&
          (it->second.line > best.line ||
           (it->second.line == best.line && it->second.column > best.column)))
        best = it->second;
    }
    error(best, what);
  }
  [[noreturn]] void raise() const {
    // in file order; problems without a position (defaults, whole-file) last
    std::vector<std::size_t> order(errors.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto key = [this](std::size_t i) {
      const Pos p = error_pos[i];
      return std::pair(p.line ? p.line : UINT32_MAX, p.column);
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    std::string msg;
    for (std::size_t i : order) msg += (msg.empty() ? "" : "\n") + errors[i];
    if (dropped) msg += "\n" + name + ": ... and " + std::to_string(dropped) + " more problems";
    throw InputError(msg);
  }
};

Pos pos_of(const toml::source_region& r) { return Pos{r.begin.line, r.begin.column}; }

// Parses TOML text into `out` through the toml++ 3.3 workaround (toml_unicode_workaround.h);
// false, with the problem in ctx, when the text holds a stand-in or is not valid TOML.  `what`
// names the kind of file in the stand-in message ("an experiment file").
bool parse_toml(std::string_view text, const std::string& name, const char* what, Ctx& ctx,
                toml::table& out) {
  if (const config_detail::TextPosition p = config_detail::first_stand_in(text); p.line) {
    ctx.error(Pos{p.line, p.column},
              std::string("a character from ") + config_detail::kStandInRange +
                  " (Supplementary Private Use Area) is not allowed in " + what);
    return false;
  }
  try {
    out = toml::parse(config_detail::to_toml_text(text), name);
  } catch (const toml::parse_error& e) {
    std::string d = from_toml_text(e.description());
    for (char& ch : d)
      if (ch == '\n' || ch == '\r') ch = ' ';
    ctx.error(pos_of(e.source()), "TOML syntax error: " + d);
    return false;
  }
  return true;
}

// ----- reading one value -----
struct Reader {
  Ctx& ctx;

  bool finite_number(const toml::node& n, const std::string& path, const std::string& ex,
                     double& out, const char* unit) {
    if (auto* d = n.as_floating_point()) {
      out = d->get();
    } else if (auto* i = n.as_integer()) {
      out = static_cast<double>(i->get());
    } else {
      ctx.error(pos_of(n.source()),
                quote(path) + " must be a number" + (*unit ? std::string(" (") + unit + ")" : "") +
                    ", not " + type_name(n) + "; write e.g. " + ex);
      return false;
    }
    if (!std::isfinite(out)) {
      ctx.error(pos_of(n.source()), quote(path) + " must be a finite number, not " +
                                                num(out) + "; write e.g. " + ex);
      return false;
    }
    return true;
  }

  template <class T>
  void read(const toml::node& n, const std::string& path, std::string_view key, T& field,
            const Rule& rule) {
    const T def = field;
    const std::string ex = example(key, def);
    const Pos p = pos_of(n.source());
    if constexpr (std::is_same_v<T, double>) {
      double v;
      if (finite_number(n, path, ex, v, rule.unit)) field = v;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (auto* b = n.as_boolean())
        field = b->get();
      else
        ctx.error(p, quote(path) + " must be true or false, not " + type_name(n) +
                                 "; write e.g. " + ex);
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (auto* s = n.as_string())
        field = from_toml_text(s->get());
      else
        ctx.error(p, quote(path) + " must be a string, not " + type_name(n) +
                                 "; write e.g. " + ex);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      const toml::array* a = n.as_array();
      if (!a) {
        ctx.error(p, quote(path) + " must be an array of numbers" +
                                 (*rule.unit ? std::string(" (") + rule.unit + ")" : "") +
                                 ", not " + type_name(n) + "; write e.g. " + ex);
        return;
      }
      if (a->size() > kMaxList) {
        ctx.error(p, quote(path) + " has " + std::to_string(a->size()) +
                                 " values; at most " + std::to_string(kMaxList) + " are accepted");
        return;
      }
      std::vector<double> out;
      bool ok = true;
      for (std::size_t i = 0; i < a->size(); ++i) {
        double v;
        if (finite_number((*a)[i], path + "[" + std::to_string(i) + "]", ex, v, rule.unit))
          out.push_back(v);
        else
          ok = false;
      }
      if (ok) field = std::move(out);
    } else {  // integers: int, long, unsigned long
      if (auto* i = n.as_integer()) {
        const std::int64_t v = i->get();
        using L = std::numeric_limits<T>;
        const bool fits = std::is_signed_v<T>
                              ? (v >= static_cast<std::int64_t>(L::min()) &&
                                 v <= static_cast<std::int64_t>(L::max()))
                              : v >= 0;
        if (!fits)
          ctx.error(p, quote(path) + " = " + std::to_string(v) +
                                   " is out of range: must be >= " +
                                   std::to_string(std::is_signed_v<T> ? static_cast<std::int64_t>(L::min()) : 0) +
                                   " and <= " +
                                   std::to_string(std::is_signed_v<T> ? static_cast<std::int64_t>(L::max())
                                                                      : std::numeric_limits<std::int64_t>::max()));
        else
          field = static_cast<T>(v);
      } else if (auto* d = n.as_floating_point()) {
        ctx.error(p, quote(path) + " must be an integer, not a floating-point number (" +
                                 num(d->get()) + "); write e.g. " + ex);
      } else {
        ctx.error(p, quote(path) + " must be an integer, not " + type_name(n) +
                                 "; write e.g. " + ex);
      }
    }
  }
};

// ----- checking values (parsed or built in code) -----
struct Checker {
  Ctx& ctx;

  template <class T>
  void operator()(const char* table, const char* key, const T& v, const Rule& r) {
    const std::string path = path_of(table, key);
    const Pos loc = ctx.pos(path);
    if constexpr (std::is_same_v<T, bool>) {
      (void)v, (void)r;
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (r.nonempty && v.empty()) ctx.error(loc, quote(path) + " must not be empty");
      if (v.find('\0') != std::string::npos)
        ctx.error(loc, quote(path) + " must not contain a NUL character");
      if (r.choices) {
        bool ok = false;
        std::string list;
        const char* nearest = nullptr;
        std::size_t best = 1000;
        for (const char* const* c = r.choices; *c; ++c) {
          ok = ok || v == *c;
          list += (list.empty() ? "" : " or ") + std::string("\"") + *c + "\"";
          const std::size_t d = edit_distance(v, *c);
          if (d < best) best = d, nearest = *c;
        }
        if (!ok) {
          std::string msg = quote(path) + " = " + quote(v) + " is not valid: must be " + list;
          if (nearest && best <= 2) msg += std::string(" (did you mean '") + nearest + "'?)";
          ctx.error(loc, msg);
        }
      }
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      if (r.nonempty && v.empty())
        ctx.error(loc, quote(path) + " must not be empty (give at least one value)");
      for (std::size_t i = 0; i < v.size(); ++i) {
        if (!in_range(r, v[i])) {
          ctx.error(loc, quote(path + "[" + std::to_string(i) + "]") + " = " + num(v[i]) +
                             " is out of range: every value must be " + describe(r));
          return;
        }
        if (r.increasing && i > 0 && !(v[i] > v[i - 1])) {
          ctx.error(loc, quote(path) + " must be strictly increasing (value " +
                             std::to_string(i) + " = " + num(v[i]) + " after " + num(v[i - 1]) + ")");
          return;
        }
        if (r.distinct)
          for (std::size_t j = 0; j < i; ++j)
            if (v[j] == v[i]) {
              ctx.error(loc, quote(path) + " lists " + num(v[i]) + " twice; remove one");
              return;
            }
      }
    } else if constexpr (std::is_same_v<T, double>) {
      if (!in_range(r, v)) {
        const std::string d = describe(r);
        ctx.error(loc, quote(path) + " = " + num(v) +
                           (d.empty() ? " must be a finite number"
                                      : " is out of range: must be " + d));
      }
    } else {  // integers
      if (std::is_same_v<T, unsigned long> &&
          static_cast<unsigned long long>(v) >
              static_cast<unsigned long long>(std::numeric_limits<std::int64_t>::max()))
        ctx.error(loc, quote(path) + " = " + std::to_string(v) + " is out of range: must be <= " +
                           std::to_string(std::numeric_limits<std::int64_t>::max()));
      else if (!in_range(r, static_cast<double>(v)))
        ctx.error(loc, quote(path) + " = " + std::to_string(v) + " is out of range: must be " +
                           describe(r));
    }
  }
};

void check_consistency(const ExperimentConfig& c, Ctx& ctx) {
  const SpecimenConfig& s = c.specimen;
  if (s.count_fractions.size() != s.radii_m.size()) {
    ctx.combo({"specimen.radii_m", "specimen.count_fractions"},
              "'specimen.count_fractions' has " + std::to_string(s.count_fractions.size()) +
                  " values but 'specimen.radii_m' has " + std::to_string(s.radii_m.size()) +
                  "; give one count fraction per radius");
  } else {
    double sum = 0;
    for (double f : s.count_fractions) sum += f;
    if (std::fabs(sum - 1.0) > 1e-9)
      ctx.combo({"specimen.count_fractions"},
                "'specimen.count_fractions' sum to " + approx(sum) +
                    ", not 1 (within 1e-9); adjust them so they add up to exactly 1");
  }
  const double rmax =
      s.radii_m.empty() ? 0.0 : *std::max_element(s.radii_m.begin(), s.radii_m.end());
  if (2 * rmax > s.layer_thickness_m)
    ctx.combo({"specimen.radii_m", "specimen.layer_thickness_m"},
              "'specimen.layer_thickness_m' = " + num(s.layer_thickness_m) +
                  " m is thinner than the largest disk (diameter " + num(2 * rmax) +
                  " m); make the layers thicker or the disks smaller");
  if (2 * rmax > s.height_m)
    ctx.combo({"specimen.radii_m", "specimen.height_m"},
              "'specimen.height_m' = " + num(s.height_m) +
                  " m is less than one disk diameter (" + num(2 * rmax) + " m)");
  if (static_cast<double>(s.layers) * s.layer_thickness_m < s.height_m)
    ctx.combo({"specimen.layers", "specimen.layer_thickness_m", "specimen.height_m"},
              "the deposited layers (" + std::to_string(s.layers) + " x " +
                  num(s.layer_thickness_m) + " m) cannot reach 'specimen.height_m' = " +
                  num(s.height_m) + " m; add layers or thicken them");
  if (s.count_fractions.size() == s.radii_m.size()) {
    double area = 0;  // mean disk area
    for (std::size_t i = 0; i < s.radii_m.size(); ++i)
      area += s.count_fractions[i] * std::numbers::pi * s.radii_m[i] * s.radii_m[i];
    const double fill = static_cast<double>(s.disks_per_layer) * area /
                        ((s.box_right_m - s.box_left_m) * s.layer_thickness_m);
    const double densest = std::numbers::pi / (2 * std::sqrt(3.0));  // hexagonal packing
    if (fill > densest)
      ctx.combo({"specimen.disks_per_layer", "specimen.layer_thickness_m", "specimen.radii_m"},
                "'specimen.disks_per_layer' = " + std::to_string(s.disks_per_layer) +
                    " disks would cover " + num(fill) +
                    " of a layer's area, more than any packing can (0.907); use fewer disks "
                    "per layer or thicker layers");
  }
  if (s.marker_thickness_m > s.marker_spacing_m)
    ctx.combo({"specimen.marker_spacing_m", "specimen.marker_thickness_m"},
              "'specimen.marker_thickness_m' = " + num(s.marker_thickness_m) +
                  " m exceeds 'specimen.marker_spacing_m' = " + num(s.marker_spacing_m) +
                  " m (the marker layers would overlap)");
  if (s.marker_spacing_m > s.height_m)
    ctx.combo({"specimen.marker_spacing_m", "specimen.height_m"},
              "'specimen.marker_spacing_m' = " + num(s.marker_spacing_m) +
                  " m is larger than 'specimen.height_m' = " + num(s.height_m) +
                  " m (no marker layer would fit)");

  const double width = s.box_right_m - s.box_left_m;
  if (c.calibration.column_width_m > width)
    ctx.combo({"calibration.column_width_m"},
              "'calibration.column_width_m' = " + num(c.calibration.column_width_m) +
                  " m is wider than the box (" + num(width) + " m)");
  if (2 * c.consolidation.measure_radius_m > s.height_m)
    ctx.combo({"consolidation.measure_radius_m", "specimen.height_m"},
              "'consolidation.measure_radius_m' = " + num(c.consolidation.measure_radius_m) +
                  " m: the measurement circle is larger than the bed (height " +
                  num(s.height_m) + " m)");

  const FaultConfig& f = c.fault;
  if (f.profile_every_m > f.throw_m)
    ctx.combo({"fault.profile_every_m", "fault.throw_m"},
              "'fault.profile_every_m' = " + num(f.profile_every_m) +
                  " m exceeds 'fault.throw_m' = " + num(f.throw_m) + " m (no profile would be taken)");
  for (double t : f.snapshot_throws_m)
    if (t > f.throw_m) {
      ctx.combo({"fault.snapshot_throws_m", "fault.throw_m"},
                "'fault.snapshot_throws_m' has " + num(t) + " m, beyond 'fault.throw_m' = " +
                    num(f.throw_m) + " m; every snapshot throw must be <= the final throw");
      break;
    }
  if (f.local_damping != -1.0 && f.local_damping < 0)
    ctx.combo({"fault.local_damping"},
              "'fault.local_damping' = " + num(f.local_damping) +
                  " must be -1 (the bed's contact.local_damping) or in [0, 1)");
  if (f.wall_friction != -1.0 && f.wall_friction < 0)
    ctx.combo({"fault.wall_friction"},
              "'fault.wall_friction' = " + num(f.wall_friction) +
                  " must be -1 (the bed's contact.wall_friction) or >= 0");
  if (f.kappa_as_at_g != 0.0 && f.kappa_as_at_g < 1)
    ctx.combo({"fault.kappa_as_at_g"},
              "'fault.kappa_as_at_g' = " + num(f.kappa_as_at_g) +
                  " g must be 0 (Eq. 13 as calibrated) or a g-level >= 1");
  if (!(f.scan_x_min_m < f.scan_x_max_m))
    ctx.combo({"fault.scan_x_min_m", "fault.scan_x_max_m"},
              "'fault.scan_x_min_m' = " + num(f.scan_x_min_m) +
                  " m must be less than 'fault.scan_x_max_m' = " + num(f.scan_x_max_m) + " m");
  else if (f.scan_spacing_m > f.scan_x_max_m - f.scan_x_min_m)
    ctx.combo({"fault.scan_spacing_m", "fault.scan_x_min_m", "fault.scan_x_max_m"},
              "'fault.scan_spacing_m' = " + num(f.scan_spacing_m) +
                  " m is larger than the scanned range (" + num(f.scan_x_max_m - f.scan_x_min_m) +
                  " m)");
}

void check_all(const ExperimentConfig& c, Ctx& ctx) {
  const std::size_t before = ctx.errors.size() + ctx.dropped;
  for_each_field(c, Checker{ctx});
  // Combinations are judged only when every value is right on its own (no cascades).
  if (ctx.errors.size() + ctx.dropped == before) check_consistency(c, ctx);
}

// ----- the key index for unknown-key suggestions -----
struct KeyIndex {
  std::vector<std::pair<std::string, std::string>> keys;  // (table, key)
  KeyIndex() {
    ExperimentConfig c;
    for_each_field(c, [this](const char* t, const char* k, auto&, const Rule&) {
      keys.emplace_back(t, k);
    });
  }
  bool is_table(std::string_view t) const {
    for (const char* x : kTables)
      if (t == x) return true;
    return false;
  }
  // "(did you mean 'x'?)" or a list of the valid keys.
  std::string suggest(const std::string& table, std::string_view key) const {
    // 1. the same key in another table
    for (const auto& [t, k] : keys)
      if (k == key && t != table)
        return t.empty() ? "(did you mean '" + k + "' at the top level, before any table?)"
                         : "(did you mean '" + t + "." + k + "'? it belongs in [" + t + "])";
    // 2. the nearest key of this table (tables too, at the top level)
    std::vector<std::string> here;
    for (const auto& [t, k] : keys)
      if (t == table) here.push_back(k);
    if (table.empty())
      for (const char* x : kTables) here.emplace_back(x);
    std::string best;
    std::size_t bd = 1000;
    for (const auto& k : here) {
      const std::size_t d = edit_distance(key, k);
      if (d < bd) bd = d, best = k;
    }
    const std::size_t tol = std::max<std::size_t>(2, std::min(key.size(), best.size()) / 3);
    if (bd <= tol) return "(did you mean '" + best + "'?)";
    // 3. a near key elsewhere
    for (const auto& [t, k] : keys)
      if (t != table && edit_distance(key, k) <= 2)
        return t.empty() ? "(did you mean '" + k + "' at the top level?)"
                         : "(did you mean '" + t + "." + k + "'? it belongs in [" + t + "])";
    std::string list;
    for (const auto& k : here) list += (list.empty() ? "" : ", ") + k;
    return "(valid keys " + (table.empty() ? std::string("at the top level") : "in [" + table + "]") +
           ": " + list + ")";
  }
};

const KeyIndex& key_index() {
  static const KeyIndex k;
  return k;
}

ExperimentConfig parse_collect(std::string_view text, const std::string& name, Ctx& ctx) {
  ctx.name = name;
  ExperimentConfig c;
  c.source_path = name;
  toml::table root;
  if (!parse_toml(text, name, "an experiment file", ctx, root)) return c;
  const KeyIndex& idx = key_index();
  Reader reader{ctx};
  // Which keys exist, and where: visit the fields, looking each up in the document.
  for_each_field(c, [&](const char* table, const char* key, auto& field, const Rule& rule) {
    const toml::node* n = nullptr;
    if (!*table) {
      n = root.get(key);
    } else if (const toml::table* t = root.get_as<toml::table>(table)) {
      n = t->get(key);
    }
    if (!n) return;
    const std::string path = path_of(table, key);
    ctx.where[path] = pos_of(n->source());
    reader.read(*n, path, key, field, rule);
  });
  // Every key of the document must be one of them.
  for (auto&& [k, v] : root) {
    const std::string key = from_toml_text(k.str());
    if (idx.is_table(key)) {
      const toml::table* t = v.as_table();
      if (!t) {
        ctx.error(pos_of(k.source()),
                  quote(key) + " must be a table ([" + key + "]), not " + type_name(v));
        continue;
      }
      for (auto&& [k2, v2] : *t) {
        bool known = false;
        const std::string key2 = from_toml_text(k2.str());
        for (const auto& [tt, kk] : idx.keys) known = known || (tt == key && kk == key2);
        if (!known)
          ctx.error(pos_of(k2.source()),
                    "unknown key " + quote(key + "." + key2) + " " + idx.suggest(key, key2));
      }
      continue;
    }
    bool known = false;
    for (const auto& [tt, kk] : idx.keys) known = known || (tt.empty() && kk == key);
    if (!known)
      ctx.error(pos_of(k.source()),
                std::string(v.is_table() ? "unknown table " : "unknown key ") + quote(key) + " " +
                    idx.suggest("", key));
  }
  check_all(c, ctx);
  return c;
}

// A measured-data file named by the key path_key (if any): it opens, and read(file) -- the
// reader that calibration or analysis uses later (io/measured_data.h) -- accepts it; its
// message (file:line: what) follows the key's position.
template <class Read>
void check_measured(const std::string& path_key, const std::string& file, Read read, Ctx& ctx) {
  if (file.empty()) return;
  if (!std::ifstream(file, std::ios::binary)) {
    ctx.error(ctx.pos(path_key), quote(path_key) + " = " + quote(file) + ": cannot open the file (" +
                                    std::strerror(errno) +
                                    "); relative paths are relative to the current directory");
    return;
  }
  try {
    (void)read(file);
  } catch (const InputError& e) {
    ctx.error(ctx.pos(path_key), quote(path_key) + ": " + e.what());
  }
}

// The keys for which keep(table, key) holds, as TOML.
template <class Keep>
std::string dump_impl(const ExperimentConfig& c, Keep keep) {
  std::ostringstream o;
  std::string current = "";
  bool first = true;
  for_each_field(c, [&](const char* table, const char* key, const auto& v, const Rule&) {
    if (!keep(std::string_view(table), std::string_view(key))) return;
    if (current != table) {
      o << (first ? "" : "\n") << "[" << table << "]\n";
      current = table;
    }
    first = false;
    using T = std::decay_t<decltype(v)>;
    o << key << " = ";
    if constexpr (std::is_same_v<T, double>) {
      o << toml_double(v);
    } else if constexpr (std::is_same_v<T, bool>) {
      o << (v ? "true" : "false");
    } else if constexpr (std::is_same_v<T, std::string>) {
      o << toml_string(v);
    } else if constexpr (std::is_same_v<T, std::vector<double>>) {
      o << "[";
      for (std::size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << toml_double(v[i]);
      o << "]";
    } else {
      o << v;
    }
    o << "\n";
  });
  return o.str();
}

}  // namespace

ExperimentConfig parse_experiment(std::string_view toml, const std::string& name) {
  Ctx ctx;
  ExperimentConfig c = parse_collect(toml, name, ctx);
  if (!ctx.errors.empty()) ctx.raise();
  return c;
}

ExperimentConfig load_experiment(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    throw InputError(path + ": cannot open the experiment file (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw InputError(path + ": cannot read the experiment file");
  Ctx ctx;
  ExperimentConfig c = parse_collect(ss.str(), path, ctx);
  if (ctx.errors.empty()) {
    check_measured("calibration.measured_csv", c.calibration.measured_csv,
                   read_measured_settlements, ctx);
    check_measured("output.measured_profiles_csv", c.output.measured_profiles_csv,
                   read_measured_profiles, ctx);
  }
  if (!ctx.errors.empty()) ctx.raise();
  return c;
}

void validate_experiment(const ExperimentConfig& config, const std::string& name) {
  Ctx ctx;
  ctx.name = name;
  check_all(config, ctx);
  if (!ctx.errors.empty()) ctx.raise();
}

std::string dump_experiment(const ExperimentConfig& config) {
  std::string out = "# scarp experiment: the full resolved configuration (docs/experiment-file.md)\n";
  if (!config.source_path.empty()) {
    std::string src = config.source_path;
    for (char& ch : src)
      if (ch == '\n' || ch == '\r') ch = ' ';
    out += "# read from: " + src + "\n";
  }
  return out + dump_impl(config, [](std::string_view, std::string_view) { return true; });
}

namespace {
std::string fnv1a_hex(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64
  for (unsigned char ch : text) {
    h ^= ch;
    h *= 1099511628211ull;
  }
  return fmt::format("{:016x}", h);
}
}  // namespace

namespace {
// Keys added after fingerprints existed, left out of them at their default, so that what was
// run before they existed (which is what the default means) is still found and reused.
bool added_key_at_default(const ExperimentConfig& c, std::string_view table, std::string_view key) {
  if (table == "calibration") {
    const CalibrationConfig& b = c.calibration;
    const CalibrationConfig d;
    return (key == "strength_rolling_friction_grid" && b.strength_rolling_friction_grid.empty()) ||
           (key == "strength_friction_grid" && b.strength_friction_grid.empty()) ||
           (key == "strength_confining_kPa" && b.strength_confining_kPa == d.strength_confining_kPa) ||
           (key == "target_dilation_deg" && b.target_dilation_deg == d.target_dilation_deg) ||
           (key == "strength_tolerance_deg" && b.strength_tolerance_deg == d.strength_tolerance_deg);
  }
  if (table == "fault")
    return (key == "local_damping" && c.fault.local_damping == -1.0) ||
           (key == "kappa_as_at_g" && c.fault.kappa_as_at_g == 0.0) ||
           (key == "wall_friction" && c.fault.wall_friction == -1.0);
  if (table != "contact") return false;
  return (key == "rolling_friction" && c.contact.rolling_friction == 0.0) ||
         (key == "wall_rolling_friction" && c.contact.wall_rolling_friction == 0.0);
}
}  // namespace

bool is_strength_calibration_key(std::string_view key) {
  return key.starts_with("strength_") || key == "target_dilation_deg";
}

namespace {
// The strength part's settings where they change nothing: its keys when its grid is empty;
// [biaxial] when it is empty or not the study's (the biaxial command is its own), and always
// biaxial.confining_kPa (the strength part's tests use calibration.strength_confining_kPa).
bool unused_strength_setting(const ExperimentConfig& c, std::string_view table, std::string_view key) {
  const bool grid = !c.calibration.strength_rolling_friction_grid.empty();
  if (table == "calibration") return !grid && is_strength_calibration_key(key);
  if (table == "biaxial") return !grid || key == "confining_kPa";
  return false;
}
}  // namespace

std::string fingerprint(const ExperimentConfig& config) {
  return fnv1a_hex("scarp-fingerprint-v2\n" +
                   dump_impl(config, [&config](std::string_view table, std::string_view key) {
                     // (the biaxial test is a command of its own: the study uses its settings
                     // only in the calibration's strength part)
                     return !table.empty() && table != "output" &&
                            !unused_strength_setting(config, table, key) &&
                            !added_key_at_default(config, table, key);
                   }));
}

std::string stage_fingerprint(const ExperimentConfig& config, Stage stage) {
  const auto keep = [stage, &config](std::string_view table, std::string_view key) {
    if (added_key_at_default(config, table, key)) return false;
    if (table == "specimen" || table == "contact") return true;
    switch (stage) {
      case Stage::Generate: return false;
      case Stage::Biaxial: return table == "biaxial";
      case Stage::Calibrate:  // the stiffness part's settings, and the strength part's
        if (unused_strength_setting(config, table, key)) return false;
        return table == "consolidation" || (table == "calibration" && key != "enabled") ||
               table == "biaxial";
      case Stage::Consolidate:
        // (the strength part's keys change no consolidation: calibrate_fingerprint adds them)
        return table == "consolidation" ||
               (table == "calibration" && key != "enabled" && !is_strength_calibration_key(key));
      case Stage::Fault:  // the bed's path to N g, not what consolidation measured on the way
        return table == "fault" ||
               (table == "consolidation" && key != "measure_radius_m" &&
                key != "profile_points" && key != "profile_columns");
    }
    return true;
  };
  const char* name = stage == Stage::Generate      ? "generate"
                     : stage == Stage::Consolidate ? "consolidate"
                     : stage == Stage::Biaxial     ? "biaxial"
                     : stage == Stage::Calibrate   ? "calibrate"
                                                   : "fault";
  // v3: generation numbers the balls in cell order (the same physics with other rounding), so
  // a stage made by an earlier scarp is rerun, not reused beside newer ones
  return fnv1a_hex(std::string("scarp-stage-fingerprint-v3 ") + name + "\n" +
                   dump_impl(config, keep));
}

// ---------------------------------------------------------------------------------------------
// Experiment keys set from outside an experiment file (a sweep file, config/sweep.h)

namespace {

// The nearest dotted key by the suggestion rule of KeyIndex::suggest (edit distance within
// max(2, a third of the key's length)); empty when none is near.
std::string nearest_dotted_key(std::string_view dotted) {
  std::string best;
  std::size_t bd = 1000;
  for (const auto& [t, k] : key_index().keys) {
    const std::string full = t.empty() ? k : t + "." + k;
    const std::size_t d = edit_distance(dotted, full);
    if (d < bd) bd = d, best = full;
  }
  const std::size_t tol = std::max<std::size_t>(2, std::min(dotted.size(), best.size()) / 3);
  return bd <= tol ? best : std::string();
}

std::pair<std::string, std::string> split_dotted(std::string_view dotted) {
  const std::size_t dot = dotted.find('.');
  if (dot == std::string_view::npos) return {"", std::string(dotted)};
  return {std::string(dotted.substr(0, dot)), std::string(dotted.substr(dot + 1))};
}

}  // namespace

bool is_experiment_key(std::string_view dotted_key) {
  const auto [table, key] = split_dotted(dotted_key);
  for (const auto& [t, k] : key_index().keys)
    if (t == table && k == key) return true;
  return false;
}

std::string suggest_experiment_key(std::string_view dotted_key) {
  const std::string near = nearest_dotted_key(dotted_key);
  if (!near.empty()) return "(did you mean '" + near + "'?)";
  const auto [table, key] = split_dotted(dotted_key);
  const KeyIndex& idx = key_index();
  if (table.empty() || idx.is_table(table)) return idx.suggest(table, key);
  std::string tables;
  for (const char* t : kTables) tables += (tables.empty() ? "" : ", ") + std::string(t);
  return "(no table " + quote(table) + "; the tables are " + tables + ")";
}

void set_experiment_key(ExperimentConfig& config, std::string_view dotted_key,
                        std::string_view value_toml, const std::string& where) {
  if (!is_experiment_key(dotted_key))
    throw InputError(where + ": unknown experiment key " + quote(dotted_key) + " " +
                     suggest_experiment_key(dotted_key));
  toml::table doc = config_detail::parse_document("v = " + std::string(value_toml), where);
  const toml::node* parsed = doc.get("v");
  if (!parsed) throw InputError(where + ": no value for " + quote(dotted_key));
  toml::table holder;
  holder.insert("v", *parsed);  // a copy without source positions: messages name `where` only
  const toml::node& n = *holder.get("v");
  Ctx ctx;
  ctx.name = where;
  Reader reader{ctx};
  // (not a structured binding: clang 14 cannot capture one in a lambda)
  const auto split = split_dotted(dotted_key);
  const auto& table = split.first;
  const auto& key = split.second;
  for_each_field(config, [&](const char* t, const char* k, auto& field, const Rule& rule) {
    if (table == t && key == k) reader.read(n, std::string(dotted_key), key, field, rule);
  });
  if (!ctx.errors.empty()) ctx.raise();
}

namespace config_detail {

toml::table parse_document(std::string_view text, const std::string& name) {
  Ctx ctx;
  ctx.name = name;
  toml::table t;
  if (!parse_toml(text, name, "a scarp TOML file", ctx, t)) ctx.raise();
  return t;
}

std::string text_back(std::string_view s) { return from_toml_text(s); }

}  // namespace config_detail

}  // namespace scarp
