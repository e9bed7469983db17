#include "io/measured_data.h"

#include "io/number.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <map>
#include <utility>

#include "engine/errors.h"
#include "io/csv.h"

namespace scarp {

namespace {

std::string num(double v) { return shortest(v); }

[[noreturn]] void bad_value(const CsvTable& t, std::size_t row, const std::string& column,
                            const std::string& what) {
  throw InputError(t.path + ":" + std::to_string(t.line_of_row[row]) + ": column '" + column +
                   "': " + what);
}

void check_g_level(const CsvTable& t, std::size_t row, double g) {
  if (!(g >= 1)) bad_value(t, row, "g_level", num(g) + " is below 1 (g-levels are >= 1 g)");
}

}  // namespace

MeasuredSettlements read_measured_settlements(const std::string& path) {
  const CsvTable t = read_csv(path, {"g_level", "settlement_mm"});
  if (t.rows.size() < 2)
    throw InputError(path + ": " + std::to_string(t.rows.size()) +
                     (t.rows.size() == 1 ? " row" : " rows") +
                     " of measured settlements; at least two g-levels are needed (the "
                     "settlements are relative to the first)");
  MeasuredSettlements m;
  m.g_level = t.values("g_level");
  m.settlement_mm = t.values("settlement_mm");
  for (std::size_t k = 0; k < m.g_level.size(); ++k) {
    check_g_level(t, k, m.g_level[k]);
    if (k > 0 && !(m.g_level[k] > m.g_level[k - 1]))
      bad_value(t, k, "g_level",
                num(m.g_level[k]) + " after " + num(m.g_level[k - 1]) +
                    ": the g-levels must increase down the file");
  }
  return m;
}

std::vector<MeasuredProfile> read_measured_profiles(const std::string& path) {
  const CsvTable t = read_csv(path, {"x_mm", "dy_mm", "throw_mm", "g_level"});
  if (t.rows.empty()) throw InputError(path + ": no measured profile points (no rows)");
  const std::size_t cx = t.column("x_mm"), cd = t.column("dy_mm"), ct = t.column("throw_mm"),
                    cg = t.column("g_level");
  std::map<std::pair<long, long>, MeasuredProfile> by;  // keyed on (g, throw) in micro units
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    check_g_level(t, r, row[cg]);
    if (!(row[ct] >= 0))
      bad_value(t, r, "throw_mm", num(row[ct]) + " is negative (throws are >= 0 mm)");
    const auto key = std::make_pair(std::lround(row[cg] * 1e6), std::lround(row[ct] * 1e3));
    MeasuredProfile& m = by[key];
    m.g_level = row[cg];
    m.throw_m = row[ct] * 1e-3;
    m.x_m.push_back(row[cx] * 1e-3);
    m.dy_m.push_back(row[cd] * 1e-3);
  }
  std::vector<MeasuredProfile> out;
  for (auto& kv : by) {
    const MeasuredProfile& m = kv.second;  // (clang 14 cannot capture a structured binding)
    std::vector<std::size_t> order(m.x_m.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return m.x_m[a] < m.x_m[b]; });
    MeasuredProfile s;
    s.g_level = m.g_level;
    s.throw_m = m.throw_m;
    for (std::size_t i : order) s.x_m.push_back(m.x_m[i]), s.dy_m.push_back(m.dy_m[i]);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace scarp
