// Internal to src/output (the figures, plot.h): the text of an SVG figure.  cairo writes text
// as glyph outlines (identical to the PNG), so the document gets the text itself added after
// cairo is done: a <title>, a <desc> and an invisible, selectable text layer.
#pragma once

#include <string>
#include <vector>

namespace scarp::plot::impl {

// One string as drawn: where it starts (figure points, y down), its size, rotation and width.
struct TextRecord {
  double x, y, size, angle_deg, width;
  bool bold;
  bool describe;  // listed in the SVG's <desc> (titles, labels, legend; not tick labels)
  std::string text;
};

// cairo's SVG document `svg` with <title>title</title> and a <desc> (the described texts, "; "
// between them) after the opening <svg> tag, and every text as an invisible <text> element
// (fill-opacity 0) before the closing tag.  Throws RunError when `svg` has no <svg> element.
std::string add_text_layer(std::string svg, const std::string& title,
                           const std::vector<TextRecord>& texts);

}  // namespace scarp::plot::impl
