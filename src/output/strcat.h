// Internal helper of the output layer: concatenation by appending.  (GCC 12 at -O3 reports
// false -Wrestrict errors for `"literal" + std::string` chains; appending avoids them.)
#pragma once

#include <string>
#include <string_view>

namespace scarp::detail {

template <class... A>
std::string cat(const A&... parts) {
  std::string s;
  s.reserve((std::string_view(parts).size() + ... + 0));
  (s.append(std::string_view(parts)), ...);
  return s;
}

}  // namespace scarp::detail
