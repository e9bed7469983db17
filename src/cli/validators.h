// Range checks for numeric options that say the bound in one short line (CLI11's
// PositiveNumber and NonNegativeNumber print "Value -1 not in range 0.000000 to 17976931..."
// with the 309 digits of the largest double).
#pragma once

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace scarp::cli {

// A validator of finite numbers for which `ok` holds, the bound named in its message.
template <class Ok>
CLI::Validator finite_number(std::string bound, Ok ok) {
  return CLI::Validator(
      [ok, bound](std::string& s) -> std::string {
        // (strtod, not stod: stod throws on a subnormal such as 5e-324, which is a number)
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return "'" + s + "' is not a finite number";
        if (ok(v)) return "";
        return "'" + s + "' must be " + bound;
      },
      "NUMBER " + bound);
}

// A finite number above lo (or at it, when `or_equal`).
inline CLI::Validator number_above(double lo, bool or_equal) {
  return finite_number(fmt::format("{} {:g}", or_equal ? ">=" : ">", lo),
                       [lo, or_equal](double v) { return or_equal ? v >= lo : v > lo; });
}

// A finite number strictly between lo and hi.
inline CLI::Validator open_interval(double lo, double hi) {
  return finite_number(fmt::format("in ({:g}, {:g})", lo, hi), [lo, hi](double v) { return v > lo && v < hi; });
}

inline CLI::Validator positive() { return number_above(0.0, false); }
inline CLI::Validator non_negative() { return number_above(0.0, true); }

}  // namespace scarp::cli
