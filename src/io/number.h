// Numbers as text, one way for every file scarp writes: the shortest text that reads back to
// the same double (std::to_chars: "0.5", "-3", "1e-07"), nan and infinities spelled as C's
// strtod reads them ("nan", "inf", "-inf").  Formats with a fixed number of digits (messages,
// tables meant for a reader) use fmt::format.
#pragma once

#include <string>

namespace scarp {

void append_shortest(std::string& out, double v);
void append_shortest(std::string& out, long long v);
void append_shortest(std::string& out, unsigned long long v);
std::string shortest(double v);

}  // namespace scarp
