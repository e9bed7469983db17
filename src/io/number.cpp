#include "io/number.h"

#include <charconv>
#include <cmath>

namespace scarp {

namespace {
template <class T>
void append_chars(std::string& out, T v) {
  char buf[64];  // holds any double's and any 64-bit integer's shortest text
  const auto [p, ec] = std::to_chars(buf, buf + sizeof buf, v);
  (void)ec;
  out.append(buf, p);
}
}  // namespace

void append_shortest(std::string& out, double v) {
  if (std::isnan(v)) {
    out += "nan";  // without the sign std::to_chars may give it
    return;
  }
  append_chars(out, v);  // "inf", "-inf" for infinities
}
void append_shortest(std::string& out, long long v) { append_chars(out, v); }
void append_shortest(std::string& out, unsigned long long v) { append_chars(out, v); }

std::string shortest(double v) {
  std::string s;
  append_shortest(s, v);
  return s;
}

}  // namespace scarp
