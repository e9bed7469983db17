// The toml++ 3.3 Unicode workaround: see toml_unicode_workaround.h (what, why, and when to
// delete it).
#include "config/toml_unicode_workaround.h"

#include <cstddef>

namespace scarp::config_detail {

namespace {

// The code points toml++ 3.3 mishandles, and their stand-ins from kStandIn on, in this order.
struct CpRange {
  char32_t lo, hi;
};
constexpr CpRange kTomlBad[] = {{0xA1, 0x499}, {0x2C5E, 0x2FFF}, {0x3001, 0x3057}, {0xFB26, 0xFEFE}};
constexpr char32_t kStandIn = 0xF0000;
constexpr char32_t kStandIns = [] {
  char32_t n = 0;
  for (const CpRange& r : kTomlBad) n += r.hi - r.lo + 1;
  return n;
}();

char32_t to_stand_in(char32_t c) {
  char32_t base = 0;
  for (const CpRange& r : kTomlBad) {
    if (c >= r.lo && c <= r.hi) return kStandIn + base + (c - r.lo);
    base += r.hi - r.lo + 1;
  }
  return c;
}

bool is_stand_in(char32_t c) { return c >= kStandIn && c < kStandIn + kStandIns; }

char32_t from_stand_in(char32_t c) {
  if (!is_stand_in(c)) return c;
  char32_t i = c - kStandIn;
  for (const CpRange& r : kTomlBad) {
    const char32_t n = r.hi - r.lo + 1;
    if (i < n) return r.lo + i;
    i -= n;
  }
  return c;  // unreachable: i < kStandIns
}

void put_utf8(std::string& out, char32_t c) {
  if (c < 0x800) {
    out += static_cast<char>(0xC0 | (c >> 6));
  } else if (c < 0x10000) {
    out += static_cast<char>(0xE0 | (c >> 12));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (c >> 18));
    out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
  }
  out += static_cast<char>(0x80 | (c & 0x3F));
}

// The length of the well-formed, non-ASCII UTF-8 sequence at s[i] (its code point in c), or 0
// (ASCII, malformed, overlong, a surrogate, beyond U+10FFFF).
std::size_t utf8_at(std::string_view s, std::size_t i, char32_t& c) {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[i + k]); };
  const auto cont = [&](std::size_t k) { return i + k < s.size() && (b(k) & 0xC0) == 0x80; };
  const unsigned char b0 = b(0);
  if (b0 >= 0xC2 && b0 <= 0xDF && cont(1)) {
    c = (char32_t{b0} & 0x1F) << 6 | (b(1) & 0x3F);
    return 2;
  }
  if (b0 >= 0xE0 && b0 <= 0xEF && cont(1) && cont(2)) {
    c = (char32_t{b0} & 0x0F) << 12 | (char32_t{b(1)} & 0x3F) << 6 | (b(2) & 0x3F);
    return c < 0x800 || (c >= 0xD800 && c <= 0xDFFF) ? 0 : 3;
  }
  if (b0 >= 0xF0 && b0 <= 0xF4 && cont(1) && cont(2) && cont(3)) {
    c = (char32_t{b0} & 0x07) << 18 | (char32_t{b(1)} & 0x3F) << 12 | (char32_t{b(2)} & 0x3F) << 6 |
        (b(3) & 0x3F);
    return c < 0x10000 || c > 0x10FFFF ? 0 : 4;
  }
  return 0;
}

// Maps every well-formed code point through `map`; every other byte is kept as it is, so
// malformed text stays malformed.
template <class Map>
std::string map_code_points(std::string_view s, Map map) {
  std::string out;
  out.reserve(s.size() + 16);
  for (std::size_t i = 0; i < s.size();) {
    char32_t c = 0;
    const std::size_t n = utf8_at(s, i, c);
    if (n == 0) {
      out += s[i++];
    } else {
      const char32_t m = map(c);
      if (m == c) {
        out.append(s.substr(i, n));
      } else {
        put_utf8(out, m);
      }
      i += n;
    }
  }
  return out;
}


// The last stand-in is the one kStandInRange names.
static_assert(kStandIn + kStandIns - 1 == 0xF0BCA);

}  // namespace

std::string to_toml_text(std::string_view s) { return map_code_points(s, to_stand_in); }
std::string from_toml_text(std::string_view s) { return map_code_points(s, from_stand_in); }

TextPosition first_stand_in(std::string_view s) {
  TextPosition p{1, 1};
  for (std::size_t i = 0; i < s.size();) {
    char32_t c = 0;
    const std::size_t n = utf8_at(s, i, c);
    if (n && is_stand_in(c)) return p;
    if (s[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
    i += n ? n : 1;
  }
  return TextPosition{};
}

}  // namespace scarp::config_detail
