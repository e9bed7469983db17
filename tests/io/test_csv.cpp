// Strict CSV: each kind of bad input gives one line naming the file and line.
#include <gtest/gtest.h>

#include "engine/errors.h"
#include "io/csv.h"

using namespace scarp;

namespace {
std::string csv_error(const std::string& text, const std::vector<std::string>& req = {}) {
  try {
    parse_csv(text, "data.csv", req);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Csv, ReadsATable) {
  const CsvTable t = parse_csv("# comment\nx_mm, dy_mm\n\n1, 2.5\n-3e-1,+4\n", "data.csv", {"dy_mm"});
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.values("x_mm"), (std::vector<double>{1, -0.3}));
  EXPECT_EQ(t.values("dy_mm"), (std::vector<double>{2.5, 4}));
  EXPECT_EQ(t.line_of_row, (std::vector<long>{4, 5}));
}

TEST(Csv, NaNIsRefused) {
  EXPECT_EQ(csv_error("x_mm,dy_mm\n1,nan\n"), "data.csv:2: column 'dy_mm': value is not finite");
  EXPECT_EQ(csv_error("x_mm,dy_mm\n1,inf\n"), "data.csv:2: column 'dy_mm': value is not finite");
}

TEST(Csv, DuplicateColumnIsRefused) {
  EXPECT_EQ(csv_error("x_mm,dy_mm,x_mm\n1,2,3\n"), "data.csv:1: duplicate column 'x_mm'");
}

TEST(Csv, MissingColumnIsRefused) {
  EXPECT_EQ(csv_error("x_mm,dy\n1,2\n", {"x_mm", "dy_mm"}),
            "data.csv:1: missing column 'dy_mm' (header has: x_mm,dy)");
}

TEST(Csv, OtherBadInput) {
  EXPECT_EQ(csv_error("x_mm,dy_mm\n1,abc\n"), "data.csv:2: column 'dy_mm': 'abc' is not a number");
  EXPECT_EQ(csv_error("x_mm,dy_mm\n1\n"), "data.csv:2: expected 2 values, found 1");
  EXPECT_EQ(csv_error("x_mm,,dy_mm\n"), "data.csv:1: empty column name in the header");
  EXPECT_EQ(csv_error("\n# only comments\n"), "data.csv: empty file (expected a header line)");
  EXPECT_EQ(csv_error("x_mm\n1 2\n"), "data.csv:2: column 'x_mm': '1 2' is not a number");
}
