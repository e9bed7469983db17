#include "output/plot_svg.h"

#include <cstdio>
#include <fmt/format.h>

#include "engine/errors.h"
#include "output/markup.h"

namespace scarp::plot::impl {

namespace {

std::string fixed2(double v) {
  return fmt::format("{:.2f}", v);
}

}  // namespace

std::string add_text_layer(std::string svg, const std::string& title,
                           const std::vector<TextRecord>& texts) {
  std::string desc;
  for (const auto& t : texts)
    if (t.describe) desc.append(desc.empty() ? "" : "; ").append(t.text);
  const std::size_t start = svg.find("<svg");
  const std::size_t open_end = start == std::string::npos ? start : svg.find('>', start);
  const std::size_t close = svg.rfind("</svg>");
  if (open_end == std::string::npos || close == std::string::npos || close < open_end)
    throw RunError("plot: cairo wrote an SVG without an <svg> element");
  std::string layer =
      "<g fill=\"#000000\" fill-opacity=\"0\" font-family=\"DejaVu Sans, sans-serif\">\n";
  for (const auto& t : texts) {
    layer.append("<text x=\"").append(fixed2(t.x)).append("\" y=\"").append(fixed2(t.y));
    layer.append("\" font-size=\"").append(fixed2(t.size)).append("\"");
    if (t.bold) layer.append(" font-weight=\"bold\"");
    if (t.width > 0)
      layer.append(" textLength=\"")
          .append(fixed2(t.width))
          .append("\" lengthAdjust=\"spacingAndGlyphs\"");
    if (t.angle_deg != 0)
      layer.append(" transform=\"rotate(")
          .append(fixed2(t.angle_deg))
          .append(" ")
          .append(fixed2(t.x))
          .append(" ")
          .append(fixed2(t.y))
          .append(")\"");
    layer.append(">").append(markup_escape(t.text)).append("</text>\n");
  }
  layer += "</g>\n";
  svg.insert(close, layer);
  std::string meta = "\n<title>";
  meta.append(markup_escape(title))
      .append("</title>\n<desc>")
      .append(markup_escape(desc))
      .append("</desc>");
  svg.insert(open_end + 1, meta);
  return svg;
}

}  // namespace scarp::plot::impl
