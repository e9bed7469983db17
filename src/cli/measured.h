// How the commands print a metric the analysis may have reported as missing (NaN).
#pragma once

#include <fmt/format.h>

#include <cmath>
#include <string>

namespace scarp::cli {

// A length in m printed in mm, or "not measured".
inline std::string mm_text(double v_m) {
  return std::isfinite(v_m) ? fmt::format("{:.1f} mm", v_m * 1e3) : "not measured";
}
// An angle in degrees, or `missing`.
inline std::string deg_text(double v, const char* missing) {
  return std::isfinite(v) ? fmt::format("{:.1f} deg", v) : missing;
}

}  // namespace scarp::cli
