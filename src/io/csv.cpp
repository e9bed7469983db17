#include "io/csv.h"

#include "io/number.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "engine/errors.h"
#include "io/atomic_file.h"

namespace scarp {

namespace {

std::string trim(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t p = line.find(',', start);
    out.push_back(trim(std::string_view(line).substr(start, p == std::string::npos ? p : p - start)));
    if (p == std::string::npos) break;
    start = p + 1;
  }
  return out;
}

}  // namespace

std::size_t CsvTable::column(const std::string& name) const {
  for (std::size_t c = 0; c < columns.size(); ++c)
    if (columns[c] == name) return c;
  std::string have;
  for (const auto& c : columns) have += (have.empty() ? "" : ",") + c;
  throw InputError(path + ":" + std::to_string(header_line) + ": missing column '" + name +
                   "' (header has: " + have + ")");
}

std::vector<double> CsvTable::values(const std::string& name) const {
  const std::size_t c = column(name);
  std::vector<double> v;
  v.reserve(rows.size());
  for (const auto& r : rows) v.push_back(r[c]);
  return v;
}

CsvTable parse_csv(const std::string& text, const std::string& name,
                   const std::vector<std::string>& required) {
  CsvTable t;
  t.path = name;
  std::istringstream in(text);
  std::string line;
  long ln = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++ln;
    const std::string s = trim(line);
    if (s.empty() || s[0] == '#') continue;
    auto cells = split(s);
    const std::string where = name + ":" + std::to_string(ln) + ": ";
    if (!have_header) {
      for (std::size_t c = 0; c < cells.size(); ++c) {
        if (cells[c].empty()) throw InputError(where + "empty column name in the header");
        for (std::size_t d = 0; d < c; ++d)
          if (cells[d] == cells[c]) throw InputError(where + "duplicate column '" + cells[c] + "'");
      }
      t.columns = cells;
      t.header_line = ln;
      have_header = true;
      continue;
    }
    if (cells.size() != t.columns.size())
      throw InputError(where + "expected " + std::to_string(t.columns.size()) + " values, found " +
                       std::to_string(cells.size()));
    std::vector<double> row(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string& cell = cells[c];
      double v = 0;
      const char* b = cell.data();
      const char* e = b + cell.size();
      if (!cell.empty() && *b == '+') ++b;
      auto [p, ec] = std::from_chars(b, e, v);
      if (cell.empty() || ec != std::errc() || p != e)
        throw InputError(where + "column '" + t.columns[c] + "': '" + cell + "' is not a number");
      if (!std::isfinite(v))
        throw InputError(where + "column '" + t.columns[c] + "': value is not finite");
      row[c] = v;
    }
    t.rows.push_back(std::move(row));
    t.line_of_row.push_back(ln);
  }
  if (!have_header) throw InputError(name + ": empty file (expected a header line)");
  for (const auto& r : required) (void)t.column(r);
  return t;
}

CsvTable read_csv(const std::string& path, const std::vector<std::string>& required) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw InputError(path + ": cannot open file (" + std::string(std::strerror(errno)) + ")");
  std::ostringstream ss;
  ss << f.rdbuf();
  return parse_csv(ss.str(), path, required);
}

void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<double>>& cols) {
  std::ostringstream o;
  for (std::size_t c = 0; c < columns.size(); ++c) o << (c ? "," : "") << columns[c];
  o << '\n';
  const std::size_t n = cols.empty() ? 0 : cols[0].size();
  std::string row;
  for (std::size_t r = 0; r < n; ++r) {
    row.clear();
    for (std::size_t c = 0; c < cols.size(); ++c) {
      if (c) row += ',';
      append_shortest(row, cols[c][r]);
    }
    o << row << '\n';
  }
  write_file_atomic(path, o.str());
}

}  // namespace scarp
