// Internal to src/config: toml++ as this layer uses it, and the one safe way to parse a TOML
// document (the experiment file and the sweep file).
#pragma once

// With AddressSanitizer (the sanitize and fuzz presets) toml++ is compiled into this layer from
// its headers instead of calling the prebuilt shared library, so the sanitizers and the
// fuzzer's coverage see the parser too.  Same headers, same behaviour.
#if defined(__SANITIZE_ADDRESS__)
#define SCARP_TOML_INLINE 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SCARP_TOML_INLINE 1
#endif
#endif
#ifdef SCARP_TOML_INLINE
#undef TOML_HEADER_ONLY
#define TOML_HEADER_ONLY 1
#undef TOML_SHARED_LIB
#endif
#include <toml++/toml.h>

#include <string>
#include <string_view>

namespace scarp::config_detail {

// Parses a TOML document through the workaround for toml++ 3.3's undefined behaviour on some
// code points (toml_unicode_workaround.h).  A syntax error is an InputError of one line,
// `name:line:column: TOML syntax error: ...`.  Text that comes out of the table (keys, string
// values) must go through text_back().
toml::table parse_document(std::string_view text, const std::string& name);
std::string text_back(std::string_view s);

}  // namespace scarp::config_detail
