// Strict CSV tables of numbers: a header of column names (with units, e.g. x_m), then rows of
// finite numbers.  Every problem is an InputError naming the file and line.
#pragma once

#include <string>
#include <vector>

namespace scarp {

struct CsvTable {
  std::string path;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;       // rows[r][c]
  std::vector<long> line_of_row;                // 1-based source line of each row
  long header_line = 1;                         // 1-based source line of the header
  // Index of a column; throws InputError naming the file if it is missing.
  std::size_t column(const std::string& name) const;
  std::vector<double> values(const std::string& name) const;
};

// Reads a CSV file; required columns must all be present (others are allowed).  Blank lines
// and lines starting with '#' are skipped.
CsvTable read_csv(const std::string& path, const std::vector<std::string>& required = {});
CsvTable parse_csv(const std::string& text, const std::string& name,
                   const std::vector<std::string>& required = {});

// Writes a table with the given header; numbers in round-trip precision.
void write_csv(const std::string& path, const std::vector<std::string>& columns,
               const std::vector<std::vector<double>>& cols_data);

}  // namespace scarp
