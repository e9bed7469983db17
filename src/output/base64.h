// Base64 (RFC 4648, standard alphabet, '=' padding), for VTK inline binary data and for
// images embedded in HTML as data: URIs.
#pragma once

#include <string>
#include <string_view>

namespace scarp {

std::string base64_encode(std::string_view bytes);
// Decodes; whitespace is skipped.  Throws std::invalid_argument on any other character outside
// the alphabet or on a truncated final group.
std::string base64_decode(std::string_view text);

}  // namespace scarp
