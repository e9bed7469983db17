#include "engine/profile.h"

#include <cstdlib>

#include <fmt/format.h>

namespace scarp {

Profile::Part& Profile::find(std::vector<Part>& v, std::string_view name) {
  for (Part& p : v)
    if (p.name == name) return p;
  v.push_back(Part{std::string(name), 0.0, 0});
  return v.back();
}

void Profile::add(std::string_view part, double seconds, long calls) {
  Part& p = find(parts_, part);
  p.seconds += seconds;
  p.calls += calls;
}

void Profile::count(std::string_view what, long n) { find(counts_, what).calls += n; }

double Profile::seconds_of(std::string_view part) const {
  for (const Part& p : parts_)
    if (p.name == part) return p.seconds;
  return 0.0;
}

long Profile::count_of(std::string_view what) const {
  for (const Part& p : counts_)
    if (p.name == what) return p.calls;
  for (const Part& p : parts_)
    if (p.name == what) return p.calls;
  return 0;
}

void Profile::merge(const Profile& other) {
  for (const Part& p : other.parts_) add(p.name, p.seconds, p.calls);
  for (const Part& p : other.counts_) count(p.name, p.calls);
}

std::string Profile::table(const std::string& title, double wall_s) const {
  std::string out = fmt::format("profile of {}: {:.2f} s wall\n", title, wall_s);
  out += fmt::format("  {:<34} {:>10} {:>7} {:>10} {:>12}\n", "part", "seconds", "share", "calls",
                     "ms per call");
  double sum = 0;
  auto row = [&](const std::string& name, double s, long calls) {
    const double share = wall_s > 0 ? 100.0 * s / wall_s : 0.0;
    const std::string per = calls > 0 ? fmt::format("{:.4f}", 1e3 * s / static_cast<double>(calls)) : "";
    out += fmt::format("  {:<34} {:>10.3f} {:>6.1f}% {:>10} {:>12}\n", name, s, share,
                       calls > 0 ? std::to_string(calls) : std::string(), per);
  };
  for (const Part& p : parts_) {
    row(p.name, p.seconds, p.calls);
    sum += p.seconds;
  }
  row("other (unprofiled)", wall_s - sum, 0);
  for (const Part& c : counts_) out += fmt::format("  {:<34} {:>10}\n", c.name, c.calls);
  return out;
}

bool profile_from_environment() {
  const char* v = std::getenv("SCARP_PROFILE");
  return v != nullptr && *v != '\0' && std::string_view(v) != "0";
}

}  // namespace scarp
