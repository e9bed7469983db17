#include "experiment/layout.h"

#include <algorithm>
#include <filesystem>
#include <string_view>
#include <tuple>

#include <fmt/format.h>

namespace scarp::layout {

namespace fs = std::filesystem;

std::string g_label(double g_level) { return fmt::format("{:.6g}", g_level); }

std::string throw_label(double throw_m) {
  std::string s = fmt::format("{:.3f}", throw_m * 1e3);
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s + "mm";
}

std::string stage_dir(const std::string& root, const char* stage) { return root + "/" + stage; }

std::string fault_dir_name(double g_level, const std::string& tag) {
  return "fault-" + g_label(g_level) + "g" + (tag.empty() ? "" : "-" + tag);
}

std::string fault_dir(const std::string& root, double g_level, const std::string& tag) {
  return root + "/" + fault_dir_name(g_level, tag);
}

std::string generated_specimen(const std::string& root) {
  return stage_dir(root, kGenerate) + "/" + kSpecimen;
}

std::string consolidated_specimen_name(double g_level) { return "specimen_" + g_label(g_level) + "g.scarp"; }

std::string consolidated_specimen(const std::string& root, double g_level) {
  return stage_dir(root, kConsolidate) + "/" + consolidated_specimen_name(g_level);
}

std::string markers_name(double throw_m) { return "markers_" + throw_label(throw_m) + ".csv"; }
std::string particles_stem(double throw_m) { return "particles_" + throw_label(throw_m); }
std::string consolidated_particles_stem(double g_level) { return "particles_" + g_label(g_level) + "g"; }

std::optional<FaultDirName> parse_fault_dir_name(const std::string& name) {
  constexpr std::string_view head = "fault-";
  if (name.rfind(head, 0) != 0) return std::nullopt;
  // fault-<N>g or fault-<N>g-<tag>: <N> ends at the first 'g' (a %.6g label has none, unless
  // in an exponent it does not write: labels are plain numbers for any g-level used)
  const std::size_t g = name.find('g', head.size());
  if (g == std::string::npos || g == head.size()) return std::nullopt;
  FaultDirName out;
  try {
    std::size_t used = 0;
    const std::string num = name.substr(head.size(), g - head.size());
    out.g_level = std::stod(num, &used);
    if (used != num.size()) return std::nullopt;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (g + 1 < name.size()) {
    if (name[g + 1] != '-' || g + 2 >= name.size()) return std::nullopt;
    out.tag = name.substr(g + 2);
  }
  if (fault_dir_name(out.g_level, out.tag) != name) return std::nullopt;
  return out;
}

std::vector<FaultRunDir> fault_run_dirs(const std::string& root) {
  std::vector<FaultRunDir> runs;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(root, ec)) {
    if (!e.is_directory()) continue;
    const std::string n = e.path().filename().string();
    if (const auto p = parse_fault_dir_name(n)) runs.push_back({p->g_level, p->tag, e.path().string()});
  }
  std::sort(runs.begin(), runs.end(), [](const FaultRunDir& a, const FaultRunDir& b) {
    return std::tie(a.g_level, a.tag) < std::tie(b.g_level, b.tag);
  });
  return runs;
}

}  // namespace scarp::layout
