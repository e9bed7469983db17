// The HTML report: tables, comparison highlighting, inline figures, escaping, self-contained.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "output/report.h"

using namespace scarp;

namespace {

std::size_t count(const std::string& s, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

plot::Figure small_figure(const std::string& label) {
  plot::Figure fig;
  const std::vector<double> x = {0, 10, 20, 40, 80}, y = {0, 0.167, 0.281, 0.455, 0.718};
  fig.axes().xlabel("g-level (g)").ylabel("settlement (mm)").line(x, y, {.label = label});
  return fig;
}

}  // namespace

TEST(Report, FormatNumber) {
  EXPECT_EQ(format_number(0.167, 4), "0.167");
  EXPECT_EQ(format_number(0.16700001, 4), "0.167");
  EXPECT_EQ(format_number(1.0 / 3.0, 4), "0.3333");
  EXPECT_EQ(format_number(28759, 4), "28759");
  EXPECT_EQ(format_number(4631.4, 4), "4631");
  EXPECT_EQ(format_number(-12.3456, 3), "-12.3");
  EXPECT_EQ(format_number(0, 4), "0");
  EXPECT_EQ(format_number(-1e-9, 4), "-1e-9");
  EXPECT_EQ(format_number(6.0e12, 3), "6e12");
  EXPECT_EQ(format_number(1.5e-7, 3), "1.5e-7");
  EXPECT_EQ(format_number(std::nan(""), 4), "\u2014");
}

TEST(Report, TablesEscapedAndFormatted) {
  HtmlReport rep("Run <1> & \"friends\"");
  rep.section("Calibration").paragraph("Kn0 <= 0.5e7 N/m & m = 0.4.\n\nSecond paragraph.");
  Table t;
  t.caption = "Settlement relative to 1 g";
  t.header = {"g-level (g)", "settlement (mm)", "note"};
  t.add_row({10, 0.167, "<script>alert(1)</script>"});
  t.add_row({80, 0.718, "ok"});
  rep.table(t);
  rep.key_values({{"disks", 28759}, {"solid fraction", 0.8461}}, "Specimen");
  rep.bullets({"a < b", "c"}).preformatted("step 1\n  <done>").footer("scarp 0.1");
  const std::string h = rep.html();
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find("<title>Run &lt;1&gt; &amp; &quot;friends&quot;</title>"), std::string::npos);
  EXPECT_NE(h.find("<th>g-level (g)</th>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">10</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">0.167</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">0.718</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">28759</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num\">0.8461</td>"), std::string::npos);
  EXPECT_NE(h.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_NE(h.find("<p>Kn0 &lt;= 0.5e7 N/m &amp; m = 0.4.</p>"), std::string::npos);
  EXPECT_NE(h.find("<p>Second paragraph.</p>"), std::string::npos);
  EXPECT_NE(h.find("<caption>Settlement relative to 1 g</caption>"), std::string::npos);
  EXPECT_NE(h.find("<li>a &lt; b</li>"), std::string::npos);
  EXPECT_NE(h.find("&lt;done&gt;"), std::string::npos);
  EXPECT_NE(h.find("<style>"), std::string::npos);
}

TEST(Report, ComparisonHighlightsTheDifference) {
  HtmlReport rep("cmp");
  Comparison c;
  c.caption = "DEM vs paper";
  c.rows.push_back({.quantity = "band width, 80 g",
                    .unit = "mm",
                    .simulated = 41,
                    .reference = 21,
                    .tolerance = 5});
  c.rows.push_back({.quantity = "uplift start",
                    .unit = "mm",
                    .simulated = -58,
                    .reference = -60,
                    .tolerance = 5});
  c.rows.push_back({.quantity = "settlement 80 g",
                    .unit = "mm",
                    .simulated = 0.70,
                    .reference = 0.718,
                    .rel_tolerance = 5});
  c.rows.push_back({.quantity = "no tolerance", .unit = "", .simulated = 2, .reference = 1});
  rep.comparison(c);
  const std::string h = rep.html();
  EXPECT_NE(h.find("<td class=\"num bad\">20</td>"), std::string::npos);    // 41 - 21
  EXPECT_NE(h.find("<td class=\"num bad\">95.2</td>"), std::string::npos);  // +95.2 %
  EXPECT_NE(h.find("<td class=\"num ok\">2</td>"), std::string::npos);      // -58 - -60
  EXPECT_NE(h.find("<td class=\"num ok\">-0.018</td>"), std::string::npos);
  EXPECT_NE(h.find("<td class=\"num diff\">1</td>"), std::string::npos);
  EXPECT_NE(h.find("<th>simulated</th><th>paper</th>"), std::string::npos);
  EXPECT_NE(h.find("tolerance \u00b15 mm"), std::string::npos);
  EXPECT_NE(h.find("td.bad"), std::string::npos);  // styled by the CSS
}

TEST(Report, FiguresInlineAndSelfContained) {
  HtmlReport rep("figures");
  rep.section("A").figure(small_figure("first"), "Fig. 15");
  rep.section("B").figure(small_figure("second"), "Fig. 16");
  rep.figure(small_figure("third"), "as PNG", HtmlReport::Embed::Png);
  const std::string h = rep.html();
  EXPECT_EQ(count(h, "<svg"), 2u);
  EXPECT_EQ(h.find("<?xml"), std::string::npos);
  EXPECT_NE(h.find("data:image/png;base64,iVBORw0KGgo"), std::string::npos);  // PNG signature
  EXPECT_NE(h.find("<figcaption>Fig. 15</figcaption>"), std::string::npos);
  EXPECT_NE(h.find(">first</text>"), std::string::npos);
  EXPECT_NE(h.find("<a href=\"#s2\">B</a>"), std::string::npos);

  // Element ids unique across the page, and every local reference resolves.
  std::set<std::string> ids;
  for (std::size_t p = h.find(" id=\""); p != std::string::npos; p = h.find(" id=\"", p + 1)) {
    const std::size_t a = p + 5, b = h.find('"', a);
    EXPECT_TRUE(ids.insert(h.substr(a, b - a)).second) << "duplicate id " << h.substr(a, b - a);
  }
  for (const std::string ref : {"href=\"#", "url(#"}) {
    for (std::size_t p = h.find(ref); p != std::string::npos; p = h.find(ref, p + 1)) {
      const std::size_t a = p + ref.size();
      const std::size_t b = h.find_first_of("\")", a);
      EXPECT_TRUE(ids.count(h.substr(a, b - a))) << "dangling reference " << h.substr(a, b - a);
    }
  }

  // Self-contained: nothing fetched from elsewhere.
  for (const char* bad :
       {"src=\"http", "href=\"http", "src='http", "url(http", "<link", "@import", "<script"})
    EXPECT_EQ(h.find(bad), std::string::npos) << bad;
  for (std::size_t p = h.find("src=\""); p != std::string::npos; p = h.find("src=\"", p + 1))
    EXPECT_EQ(h.compare(p + 5, 5, "data:"), 0);

  const auto path = std::filesystem::temp_directory_path() /
                    ("scarp_report_" + std::to_string(::getpid()) + ".html");
  rep.write(path.string());
  EXPECT_EQ(read_file(path.string()), h);
  std::filesystem::remove(path);
}

TEST(Markup, EscapesTheFiveCharactersAndForbiddenControls) {
  EXPECT_EQ(markup_escape("a<b>&\"c\" 'd'"), "a&lt;b&gt;&amp;&quot;c&quot; &#39;d&#39;");
  EXPECT_EQ(markup_escape(std::string("x\ty\nz\r\x01\x1f", 8)), "x\ty\nz\r  ");
  EXPECT_EQ(markup_escape("\u00e9 \u2014 60\u00b0"), "\u00e9 \u2014 60\u00b0");  // UTF-8 passes
  EXPECT_EQ(markup_escape(""), "");
  EXPECT_EQ(html_escape("<'>"), markup_escape("<'>"));
}
