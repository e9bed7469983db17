// Escaping text for the markup the output layer writes: SVG (plot_svg.cpp), VTK XML (vtk.cpp) and
// HTML (report.cpp) share one function, because XML 1.0 and HTML5 accept the same escapes.
#pragma once

#include <string>
#include <string_view>

namespace scarp {

// Escapes & < > " ' (as &amp; &lt; &gt; &quot; &#39;, valid in XML and HTML, in text and in
// attribute values alike) and replaces the control characters XML 1.0 forbids (below U+0020,
// but tab, newline and carriage return) with a space.  Other bytes, UTF-8 included, pass as
// they are.
std::string markup_escape(std::string_view s);

}  // namespace scarp
