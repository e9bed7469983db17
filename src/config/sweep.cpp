#include "config/sweep.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "config/experiment_toml.h"
#include "config/toml_parser.h"
#include "engine/errors.h"
#include <fmt/format.h>

namespace scarp {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSweepKeys[] = {"base", "out", "seeds", "combine", "max_members", "vary"};
constexpr std::size_t kMaxMembersCap = 100000;

std::string at(const std::string& file, const toml::source_region& r) {
  return r.begin.line ? file + ":" + std::to_string(r.begin.line) + ":" +
                            std::to_string(r.begin.column)
                      : file;
}

// One line: line breaks of a nested message (the base experiment's) become "; ".
std::string one_line(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '\n') out += "; ";
    else if (c != '\r') out += c;
  }
  return out;
}

// Keys a sweep may not vary, with the reason.
std::string refused_key_reason(const std::string& key) {
  if (key == "specimen.seed") return "the seeds are set by the sweep's 'seeds' key";
  if (key == "name" || key == "threads" || key.rfind("output.", 0) == 0)
    return "it does not change the results (the sweep sets each member's name, threads and "
           "output folder)";
  return "";
}

// The TOML text of a value node. A float is written in the shortest form that reads back to the
// same double (0.73, not toml++'s 0.72999999999999998), so labels and folder names show the
// value as the file gave it; it keeps a '.' or an exponent, so it stays a TOML float.
std::string value_text(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) {
    const double v = f->get();
    if (std::isfinite(v)) {
      std::string t = fmt::format("{}", v);
      if (t.find_first_of(".e") == std::string::npos) t += ".0";
      return t;
    }
  }
  if (const auto* a = n.as_array()) {
    std::string t = "[";
    for (std::size_t i = 0; i < a->size(); ++i) t += (i ? ", " : "") + value_text(*a->get(i));
    return t + "]";
  }
  std::ostringstream o;
  n.visit([&](const auto& v) { o << toml::toml_formatter{v, toml::format_flags::allow_unicode_strings}; });
  return config_detail::text_back(o.str());
}

// A folder name from a member's values: key=value pairs joined by '_', characters other than
// [A-Za-z0-9.=+-] as '-'; long names cut and made unique with the member's fingerprint.
std::string folder_name(const std::vector<SweepAxis>& axes, const std::vector<std::string>& values,
                        unsigned long seed, const std::string& fp) {
  std::string s;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    // the key's last part when no other axis ends the same way
    std::string key = axes[a].key.substr(axes[a].key.rfind('.') + 1);
    for (std::size_t b = 0; b < axes.size(); ++b)
      if (b != a && axes[b].key.substr(axes[b].key.rfind('.') + 1) == key) key = axes[a].key;
    s += key + "=" + values[a] + "_";
  }
  s += "seed=" + std::to_string(seed);
  for (char& c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '=' || c == '+' ||
          c == '-' || c == '_'))
      c = '-';
  std::string t;  // no runs of '-'
  for (char c : s)
    if (!(c == '-' && !t.empty() && t.back() == '-')) t += c;
  s = t;
  if (s.size() > 100) s = s.substr(0, 80) + "-" + fp;
  return s;
}

struct Loader {
  std::string file;

  [[noreturn]] void fail(const toml::source_region& r, const std::string& what) const {
    throw InputError(at(file, r) + ": " + one_line(what));
  }

  // [vary] flattened: a bare dotted key (fault.dip_deg = [...]) is a nested table in TOML.
  void collect(const toml::table& t, const std::string& prefix, std::vector<SweepAxis>& axes,
               std::vector<const toml::array*>& arrays) const {
    for (auto&& [k, v] : t) {
      const std::string key = prefix + config_detail::text_back(k.str());
      if (const toml::table* sub = v.as_table()) {
        if (!is_experiment_key(key)) {
          collect(*sub, key + ".", axes, arrays);
          continue;
        }
      }
      if (!is_experiment_key(key))
        fail(k.source(), "unknown experiment key '" + key + "' in [vary] " +
                             suggest_experiment_key(key));
      if (const std::string why = refused_key_reason(key); !why.empty())
        fail(k.source(), "'" + key + "' cannot be varied by a sweep: " + why);
      const toml::array* a = v.as_array();
      if (!a)
        fail(v.source(), "[vary] '" + key + "' must be a list of the values it takes, e.g. '" +
                             key + "' = [45, 60, 75]");
      if (a->empty())
        fail(v.source(), "[vary] '" + key + "' is an empty list; give at least one value");
      SweepAxis axis;
      axis.key = key;
      axis.where = at(file, k.source());
      for (const toml::node& e : *a) {
        std::string text = value_text(e);
        if (std::find(axis.values.begin(), axis.values.end(), text) != axis.values.end())
          fail(e.source(), "[vary] '" + key + "' lists " + text + " twice; remove one");
        axis.values.push_back(std::move(text));
      }
      axes.push_back(std::move(axis));
      arrays.push_back(a);
    }
  }
};

}  // namespace

SweepConfig load_sweep(const std::string& path, const std::string& out_override) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open the sweep file");
  std::ostringstream ss;
  ss << f.rdbuf();
  const toml::table root = config_detail::parse_document(ss.str(), path);
  Loader L{path};
  SweepConfig s;
  s.path = path;

  for (auto&& [k, v] : root) {
    const std::string key = config_detail::text_back(k.str());
    if (std::find(std::begin(kSweepKeys), std::end(kSweepKeys), key) == std::end(kSweepKeys)) {
      std::string list;
      for (const char* x : kSweepKeys) list += (list.empty() ? "" : ", ") + std::string(x);
      std::string hint = is_experiment_key(key) || is_experiment_key(key + ".x")
                             ? " (experiment keys go in [vary] as \"table.key\" = [values])"
                             : "";
      L.fail(k.source(), "unknown sweep key '" + key + "'" + hint + " (the sweep keys are " +
                             list + ")");
    }
  }

  // base
  const toml::node* base = root.get("base");
  if (!base) L.fail({}, "'base' is missing: name the base experiment file, e.g. base = \"default.toml\"");
  if (!base->is_string() || base->as_string()->get().empty())
    L.fail(base->source(), "'base' must be the path of an experiment file (a non-empty string)");
  const fs::path base_rel = config_detail::text_back(base->as_string()->get());
  s.base_path = (base_rel.is_absolute() ? base_rel : fs::path(path).parent_path() / base_rel)
                    .lexically_normal()
                    .string();
  if (!fs::is_regular_file(s.base_path))
    L.fail(base->source(), "'base' = '" + base_rel.string() + "': no such file " + s.base_path +
                               " (relative paths are relative to the sweep file's folder)");
  s.base = load_experiment(s.base_path);

  // out
  std::string out = "results/" + fs::path(path).stem().string();
  if (const toml::node* o = root.get("out")) {
    if (!o->is_string() || o->as_string()->get().empty())
      L.fail(o->source(), "'out' must be a folder path (a non-empty string)");
    out = config_detail::text_back(o->as_string()->get());
  }
  if (!out_override.empty()) out = out_override;
  s.out_dir = fs::absolute(out).lexically_normal().string();
  while (s.out_dir.size() > 1 && s.out_dir.back() == '/') s.out_dir.pop_back();

  // combine, max_members
  if (const toml::node* c = root.get("combine")) {
    const auto* str = c->as_string();
    if (!str || (str->get() != "grid" && str->get() != "zip"))
      L.fail(c->source(), "'combine' must be \"grid\" (every combination) or \"zip\" (the i-th "
                          "values of every list together)");
    s.zip = str->get() == "zip";
  }
  if (const toml::node* m = root.get("max_members")) {
    const auto* i = m->as_integer();
    if (!i || i->get() < 1 || static_cast<std::size_t>(i->get()) > kMaxMembersCap)
      L.fail(m->source(), "'max_members' must be an integer in [1, " +
                              std::to_string(kMaxMembersCap) + "]");
    s.max_members = static_cast<std::size_t>(i->get());
  }

  // seeds: a count (the base seed and the next ones) or a list
  const unsigned long base_seed = s.base.specimen.seed;
  const unsigned long seed_max = static_cast<unsigned long>(std::numeric_limits<std::int64_t>::max());
  if (const toml::node* sd = root.get("seeds")) {
    if (const auto* i = sd->as_integer()) {
      if (i->get() < 1 || static_cast<std::size_t>(i->get()) > kMaxMembersCap)
        L.fail(sd->source(), "'seeds' = " + std::to_string(i->get()) +
                                 ": a seed count must be in [1, " + std::to_string(kMaxMembersCap) +
                                 "] (or give a list of seeds)");
      if (static_cast<unsigned long>(i->get() - 1) > seed_max - base_seed)
        L.fail(sd->source(), "'seeds' = " + std::to_string(i->get()) +
                                 " counts past 2^63 - 1 from the base seed; give a list");
      for (std::int64_t k = 0; k < i->get(); ++k) s.seeds.push_back(base_seed + static_cast<unsigned long>(k));
    } else if (const auto* a = sd->as_array()) {
      if (a->empty()) L.fail(sd->source(), "'seeds' is an empty list; give at least one seed");
      for (const toml::node& e : *a) {
        const auto* i2 = e.as_integer();
        if (!i2 || i2->get() < 0)
          L.fail(e.source(), "'seeds' must hold integers in [0, 2^63 - 1]");
        const unsigned long v = static_cast<unsigned long>(i2->get());
        if (std::find(s.seeds.begin(), s.seeds.end(), v) != s.seeds.end())
          L.fail(e.source(), "'seeds' lists " + std::to_string(v) + " twice; remove one");
        s.seeds.push_back(v);
      }
    } else {
      L.fail(sd->source(), "'seeds' must be a count (e.g. seeds = 5) or a list of seeds");
    }
  } else {
    s.seeds.push_back(base_seed);
  }

  // vary
  std::vector<const toml::array*> arrays;
  if (const toml::node* v = root.get("vary")) {
    const toml::table* t = v->as_table();
    if (!t) L.fail(v->source(), "'vary' must be a table: [vary] with \"table.key\" = [values]");
    L.collect(*t, "", s.axes, arrays);
    // in the file's order (toml++ iterates a table by key)
    std::vector<std::size_t> order(s.axes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    const auto pos = [&](std::size_t i) {
      const auto& b = arrays[i]->source().begin;
      return std::pair(b.line, b.column);
    };
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return pos(a) < pos(b); });
    std::vector<SweepAxis> axes;
    std::vector<const toml::array*> arr;
    for (std::size_t i : order) axes.push_back(std::move(s.axes[i])), arr.push_back(arrays[i]);
    s.axes = std::move(axes);
    arrays = std::move(arr);
  }

  // the combinations
  std::vector<std::vector<std::size_t>> combos;  // value index per axis
  if (s.axes.empty()) {
    combos.push_back({});
  } else if (s.zip) {
    const std::size_t n = s.axes[0].values.size();
    for (std::size_t a = 1; a < s.axes.size(); ++a)
      if (s.axes[a].values.size() != n)
        L.fail(arrays[a]->source(), "combine = \"zip\" needs lists of one length: '" +
                                        s.axes[a].key + "' has " +
                                        std::to_string(s.axes[a].values.size()) + " values, '" +
                                        s.axes[0].key + "' has " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i) combos.push_back(std::vector<std::size_t>(s.axes.size(), i));
  } else {
    double count = 1;
    for (const SweepAxis& a : s.axes) count *= static_cast<double>(a.values.size());
    if (count * static_cast<double>(s.seeds.size()) > static_cast<double>(s.max_members))
      L.fail(root.get("vary")->source(),
             "the grid has " + std::to_string(static_cast<unsigned long long>(count)) +
                 " combinations x " + std::to_string(s.seeds.size()) + " seeds, more than "
                 "'max_members' = " + std::to_string(s.max_members) +
                 "; vary fewer values or raise max_members");
    std::vector<std::size_t> idx(s.axes.size(), 0);
    for (;;) {  // the first axis varies slowest
      combos.push_back(idx);
      std::size_t a = s.axes.size();
      while (a > 0 && ++idx[a - 1] == s.axes[a - 1].values.size()) idx[--a] = 0;
      if (a == 0) break;
    }
  }
  const std::size_t total = combos.size() * s.seeds.size();
  if (total > s.max_members)
    L.fail(root.get("vary") ? root.get("vary")->source() : root.get("seeds")->source(),
           "the sweep has " + std::to_string(total) + " members, more than 'max_members' = " +
               std::to_string(s.max_members));

  // Every value's type is checked at its own position. With one axis every member is the base
  // plus one value, so a value that breaks the base experiment's validation is refused there
  // too; with several, a value may be valid only beside another axis's value (disk radii with a
  // disk count that fits them), so the whole experiment is checked per member, below.
  for (std::size_t a = 0; a < s.axes.size(); ++a) {
    const SweepAxis& ax = s.axes[a];
    for (std::size_t i = 0; i < ax.values.size(); ++i) {
      ExperimentConfig c = s.base;
      const toml::node& e = *arrays[a]->get(i);
      set_experiment_key(c, ax.key, ax.values[i], at(path, e.source()));
      if (s.axes.size() != 1) continue;
      try {
        validate_experiment(c, at(path, e.source()));
      } catch (const InputError& err) {
        throw InputError(one_line(err.what()) + " (with '" + ax.key + "' = " + ax.values[i] +
                         " on the base experiment " + s.base_path + ")");
      }
    }
  }
  for (const auto& combo : combos) {
    SweepGroup g;
    for (std::size_t a = 0; a < s.axes.size(); ++a) {
      g.values.push_back(s.axes[a].values[combo[a]]);
      g.label += (g.label.empty() ? "" : ", ") + s.axes[a].key + " = " + g.values.back();
    }
    if (g.label.empty()) g.label = "base";
    for (unsigned long seed : s.seeds) {
      SweepMember m;
      m.index = s.members.size();
      m.group = s.groups.size();
      m.seed = seed;
      m.values = g.values;
      m.config = s.base;
      for (std::size_t a = 0; a < s.axes.size(); ++a)
        set_experiment_key(m.config, s.axes[a].key, m.values[a], s.axes[a].where);
      m.config.specimen.seed = seed;
      const std::string desc = "member " + std::to_string(m.index) + " (" + g.label +
                               ", specimen.seed = " + std::to_string(seed) + ")";
      try {
        validate_experiment(m.config, path + ": " + desc);
      } catch (const InputError& err) {
        // named again at the position of the member's value of the key the message names, if one
        const std::string msg = err.what();
        std::size_t a = 0;
        while (a < s.axes.size() && msg.find("'" + s.axes[a].key + "'") == std::string::npos) ++a;
        if (a == s.axes.size()) throw InputError(one_line(msg));
        try {
          validate_experiment(m.config, at(path, arrays[a]->get(combo[a])->source()) + ": " + desc);
        } catch (const InputError& named) {
          throw InputError(one_line(named.what()));
        }
        throw InputError(one_line(msg));  // (the same experiment fails again; never reached)
      }
      m.name = folder_name(s.axes, m.values, seed, fingerprint(m.config));
      m.config.name = s.base.name + " [" + g.label + ", seed " + std::to_string(seed) + "]";
      m.config.source_path = path;
      m.config.output.dir = s.out_dir + "/members/" + m.name;
      g.members.push_back(m.index);
      s.members.push_back(std::move(m));
    }
    s.groups.push_back(std::move(g));
  }
  // distinct folder names (two values that print alike once sanitised)
  for (std::size_t i = 0; i < s.members.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (s.members[i].name == s.members[j].name) {
        s.members[i].name += "-" + fingerprint(s.members[i].config).substr(0, 8);
        s.members[i].config.output.dir = s.out_dir + "/members/" + s.members[i].name;
      }
  return s;
}

}  // namespace scarp
