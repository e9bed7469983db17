// libFuzzer target: the strict CSV reader.  Any input is either a consistent table of finite
// numbers or an InputError naming the file; nothing else.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "engine/errors.h"
#include "io/csv.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (int pass = 0; pass < 2; ++pass) {
    try {
      const scarp::CsvTable t =
          pass == 0 ? scarp::parse_csv(text, "fuzz.csv") : scarp::parse_csv(text, "fuzz.csv", {"x_mm"});
      if (t.rows.size() != t.line_of_row.size()) std::abort();
      long last = 0;
      for (std::size_t r = 0; r < t.rows.size(); ++r) {
        if (t.rows[r].size() != t.columns.size()) std::abort();
        for (double v : t.rows[r])
          if (!std::isfinite(v)) std::abort();
        if (t.line_of_row[r] <= last) std::abort();
        last = t.line_of_row[r];
      }
      for (std::size_t c = 0; c < t.columns.size(); ++c)
        if (t.column(t.columns[c]) > c) std::abort();  // duplicates were refused
    } catch (const scarp::InputError& e) {
      if (std::string(e.what()).rfind("fuzz.csv", 0) != 0) std::abort();
    }
  }
  return 0;
}
