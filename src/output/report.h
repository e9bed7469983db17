// A self-contained HTML report: one file with its CSS and figures inline (SVG markup or PNG
// data: URIs), no external resources, every text escaped.
//
//   HtmlReport rep("scarp: reverse fault through sand");
//   rep.section("Calibration").paragraph("Settlement relative to 1 g.");
//   rep.figure(fig, "Fig. 15: settlement vs g-level");           // plot::Figure, inline SVG
//   Table t{.header = {"g-level (g)", "settlement (mm)"}};
//   t.add_row({10, 0.167});
//   rep.table(t);
//   rep.comparison({.caption = "Against the paper",
//                   .rows = {{.quantity = "band width at 80 g", .unit = "mm",
//                             .simulated = 41.0, .reference = 25.0, .tolerance = 10.0}}});
//   rep.write("out/report.html");
#pragma once

#include "output/markup.h"

#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "output/plot.h"

namespace scarp {

// A table cell: text (left aligned) or a number (right aligned, formatted by the table).
struct Cell {
  Cell() = default;
  Cell(std::string s) : text(std::move(s)) {}
  Cell(const char* s) : text(s) {}
  Cell(double v) : number(v), is_number(true) {}
  template <class T>
  requires(std::is_integral_v<T> && !std::is_same_v<T, bool>) Cell(T v)
      : text(std::to_string(v)), is_number(true), is_integer(true) {}

  std::string text{};
  double number = 0;
  bool is_number = false;
  bool is_integer = false;
};

struct Table {
  std::vector<std::string> header{};
  std::vector<std::vector<Cell>> rows{};
  std::string caption{};
  int significant = 4;  // significant digits of numbers (see format_number)
  Table& add_row(std::vector<Cell> row) {
    rows.push_back(std::move(row));
    return *this;
  }
};

// Simulated vs reference (the paper, the centrifuge).  With a tolerance, the difference cell
// is green within it and red outside; without one it is highlighted neutrally.
struct ComparisonRow {
  std::string quantity{};
  std::string unit{};
  double simulated = std::numeric_limits<double>::quiet_NaN();
  double reference = std::numeric_limits<double>::quiet_NaN();
  double tolerance = std::numeric_limits<double>::quiet_NaN();  // on |difference|, same unit
  double rel_tolerance =
      std::numeric_limits<double>::quiet_NaN();  // on |difference| / |reference|, percent
  std::string note{};
};
struct Comparison {
  std::string caption{};
  std::string simulated_label = "simulated";
  std::string reference_label = "paper";
  std::vector<ComparisonRow> rows{};
  int significant = 4;
};

// A number in `significant` digits: fixed notation for 1e-4 <= |v| < 1e7 (trailing zeros
// dropped: 0.167, not 0.1670; integer parts are never rounded), else scientific ("1.5e-7"); NaN/inf
// as an em dash.
std::string format_number(double v, int significant = 4);
// HTML-escapes & < > " ' (markup_escape, output/markup.h).
inline std::string html_escape(std::string_view s) { return markup_escape(s); }

class HtmlReport {
 public:
  explicit HtmlReport(std::string title);

  // A heading (level 2 = section, 3 = subsection); sections are listed in a contents box.
  HtmlReport& section(std::string heading, int level = 2);
  HtmlReport& paragraph(std::string text);  // escaped; blank lines start new paragraphs
  HtmlReport& bullets(const std::vector<std::string>& items);
  HtmlReport& preformatted(std::string text);  // monospace block (logs, configs)
  HtmlReport& table(const Table& t);
  HtmlReport& comparison(const Comparison& c);
  // Key facts as a two-column table (parameter, value).
  HtmlReport& key_values(const std::vector<std::pair<std::string, Cell>>& kv,
                         std::string caption = "");

  enum class Embed { Svg, Png };
  // Renders the figure and embeds it (inline SVG, or PNG as a base64 data URI).
  HtmlReport& figure(const plot::Figure& fig, std::string caption, Embed how = Embed::Svg);
  // Embeds an SVG document already rendered (the XML prolog is dropped and element ids are
  // made unique, so several cairo SVGs can share one page).
  HtmlReport& svg(std::string_view svg_document, std::string caption);
  // Embeds PNG file bytes as a data URI.
  HtmlReport& png(std::string_view png_bytes, std::string caption, std::string alt = "");

  HtmlReport& footer(std::string text);  // a small line at the end

  std::string html() const;
  void write(const std::string& path) const;  // atomic

 private:
  std::string title_{};
  std::string body_{};
  std::string footer_{};
  std::vector<std::pair<int, std::string>> toc_{};  // (level, heading)
  int figure_count_ = 0;
  int table_count_ = 0;
};

}  // namespace scarp
