#include "output/report.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <fmt/format.h>

#include "io/atomic_file.h"
#include "output/base64.h"
#include "output/strcat.h"

namespace scarp {

std::string format_number(double v, int significant) {
  if (!std::isfinite(v)) return "\u2014";
  significant = std::clamp(significant, 1, 17);
  const double a = std::fabs(v);
  if (v == 0) return "0";
  if (a >= 1e-4 && a < 1e7) {
    const int mag = static_cast<int>(std::floor(std::log10(a)));
    const int decimals = std::max(0, significant - 1 - mag);
    std::string s = fmt::format("{:.{}f}", v, decimals);
    if (s.find('.') != std::string::npos) {
      // Drop trailing zeros beyond the significant digits already printed, keep the point
      // only if digits follow it.
      while (!s.empty() && s.back() == '0') s.pop_back();
      if (!s.empty() && s.back() == '.') s.pop_back();
    }
    if (s == "-0") s = "0";
    return s;
  }
  std::string s = fmt::format("{:.{}e}", v, significant - 1);
  // 1.500e-07 -> 1.5e-07 -> 1.5e-7
  const std::size_t e = s.find('e');
  std::string mant = s.substr(0, e), ex = s.substr(e + 1);
  if (mant.find('.') != std::string::npos) {
    while (mant.back() == '0') mant.pop_back();
    if (mant.back() == '.') mant.pop_back();
  }
  const bool neg = ex[0] == '-';
  std::size_t k = (ex[0] == '-' || ex[0] == '+') ? 1 : 0;
  while (k + 1 < ex.size() && ex[k] == '0') ++k;
  return detail::cat(mant, "e", neg ? "-" : "", ex.substr(k));
}

namespace {

constexpr const char* kCss = R"css(
:root { --ink: #1d2530; --muted: #5b6573; --rule: #d5dae1; --accent: #0b5cad; --ok: #e3f4e1;
        --okink: #1f6b22; --bad: #fbe4e1; --badink: #9b2317; --diff: #fff5d6; }
* { box-sizing: border-box; }
body { font-family: "DejaVu Sans", "Helvetica Neue", Arial, sans-serif; color: var(--ink);
       max-width: 1100px; margin: 2rem auto; padding: 0 1.5rem; line-height: 1.5; font-size: 15px; }
h1 { font-size: 1.7rem; margin-bottom: .3rem; border-bottom: 2px solid var(--accent); padding-bottom: .3rem; }
h2 { font-size: 1.3rem; margin-top: 2.2rem; border-bottom: 1px solid var(--rule); padding-bottom: .2rem; }
h3 { font-size: 1.08rem; margin-top: 1.6rem; }
p { margin: .6rem 0; }
nav.toc { background: #f5f7fa; border: 1px solid var(--rule); padding: .6rem 1.2rem; margin: 1rem 0;
          font-size: .92rem; }
nav.toc ul { margin: .2rem 0; padding-left: 1.2rem; }
nav.toc li.l3 { margin-left: 1.2rem; list-style: circle; }
a { color: var(--accent); text-decoration: none; }
table { border-collapse: collapse; margin: .8rem 0 1.2rem; font-size: .92rem; }
caption { caption-side: top; text-align: left; font-weight: bold; padding-bottom: .3rem; color: var(--muted); }
th, td { border-bottom: 1px solid var(--rule); padding: .28rem .7rem; }
th { background: #eef1f5; text-align: left; border-bottom: 2px solid #b9c1cc; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tbody tr:nth-child(even) { background: #fafbfc; }
td.ok { background: var(--ok); color: var(--okink); font-weight: bold; }
td.bad { background: var(--bad); color: var(--badink); font-weight: bold; }
td.diff { background: var(--diff); font-weight: bold; }
figure { margin: 1.2rem 0; }
figure svg, figure img { max-width: 100%; height: auto; display: block; }
figcaption { color: var(--muted); font-size: .9rem; margin-top: .3rem; }
pre { background: #f5f7fa; border: 1px solid var(--rule); padding: .6rem .8rem; overflow-x: auto;
      font-size: .85rem; }
footer { margin-top: 3rem; color: var(--muted); font-size: .8rem; border-top: 1px solid var(--rule);
         padding-top: .5rem; }
)css";

std::string cell_html(const Cell& c, int significant, const char* extra_class = nullptr) {
  std::string cls;
  if (c.is_number) cls = "num";
  if (extra_class) cls += std::string(cls.empty() ? "" : " ") + extra_class;
  std::string out = cls.empty() ? std::string("<td>") : detail::cat("<td class=\"", cls, "\">");
  if (c.is_number && !c.is_integer)
    out += html_escape(format_number(c.number, significant));
  else
    out += html_escape(c.text);
  return out + "</td>";
}

// Prefixes every id of a (cairo) SVG and the references to them, so that several inline SVGs
// on one page do not collide (cairo numbers glyphs, clips and surfaces from 0 in each file).
std::string prefix_ids(std::string_view svg, const std::string& prefix) {
  std::string out;
  out.reserve(svg.size() + 1024);
  static constexpr std::string_view keys[] = {"id=\"", "href=\"#", "url(#"};
  std::size_t i = 0;
  while (i < svg.size()) {
    bool hit = false;
    for (auto k : keys) {
      if (svg.compare(i, k.size(), k) == 0) {
        // only attribute starts: "id" must not be the tail of another name (e.g. "grid=")
        if (k == keys[0] && i > 0 &&
            (std::isalnum(static_cast<unsigned char>(svg[i - 1])) || svg[i - 1] == '-' ||
             svg[i - 1] == '_' || svg[i - 1] == ':'))
          continue;
        out.append(k);
        out += prefix;
        i += k.size();
        hit = true;
        break;
      }
    }
    if (!hit) out += svg[i++];
  }
  return out;
}

}  // namespace

HtmlReport::HtmlReport(std::string title) : title_(std::move(title)) {}

HtmlReport& HtmlReport::section(std::string heading, int level) {
  level = std::clamp(level, 2, 4);
  toc_.emplace_back(level, heading);
  std::string id = "s";
  id += std::to_string(toc_.size());
  const std::string h = std::to_string(level);
  body_.append("<h").append(h).append(" id=\"").append(id).append("\">").append(
      html_escape(heading));
  body_.append("</h").append(h).append(">\n");
  return *this;
}

HtmlReport& HtmlReport::paragraph(std::string text) {
  std::size_t start = 0;
  for (;;) {
    std::size_t end = text.find("\n\n", start);
    std::string_view part =
        std::string_view(text).substr(start, end == std::string::npos ? end : end - start);
    if (!part.empty()) body_ += detail::cat("<p>", html_escape(part), "</p>\n");
    if (end == std::string::npos) break;
    start = end + 2;
  }
  return *this;
}

HtmlReport& HtmlReport::bullets(const std::vector<std::string>& items) {
  body_ += "<ul>\n";
  for (const auto& it : items) body_ += detail::cat("<li>", html_escape(it), "</li>\n");
  body_ += "</ul>\n";
  return *this;
}

HtmlReport& HtmlReport::preformatted(std::string text) {
  body_ += detail::cat("<pre>", html_escape(text), "</pre>\n");
  return *this;
}

HtmlReport& HtmlReport::table(const Table& t) {
  ++table_count_;
  body_ += "<table>\n";
  if (!t.caption.empty()) body_ += detail::cat("<caption>", html_escape(t.caption), "</caption>\n");
  if (!t.header.empty()) {
    body_ += "<thead><tr>";
    for (const auto& h : t.header) body_ += detail::cat("<th>", html_escape(h), "</th>");
    body_ += "</tr></thead>\n";
  }
  body_ += "<tbody>\n";
  for (const auto& row : t.rows) {
    body_ += "<tr>";
    for (const auto& c : row) body_ += cell_html(c, t.significant);
    body_ += "</tr>\n";
  }
  body_ += "</tbody>\n</table>\n";
  return *this;
}

HtmlReport& HtmlReport::comparison(const Comparison& c) {
  ++table_count_;
  body_ += "<table class=\"comparison\">\n";
  if (!c.caption.empty()) body_ += detail::cat("<caption>", html_escape(c.caption), "</caption>\n");
  body_ += detail::cat(
      "<thead><tr><th>quantity</th><th>unit</th><th>", html_escape(c.simulated_label), "</th><th>",
      html_escape(c.reference_label),
      "</th><th>difference</th><th>difference (%)</th><th>note</th></tr></thead>\n<tbody>\n");
  for (const auto& r : c.rows) {
    const double d = r.simulated - r.reference;
    const double rel = r.reference != 0 ? 100.0 * d / std::fabs(r.reference)
                                        : std::numeric_limits<double>::quiet_NaN();
    const bool has_tol = std::isfinite(r.tolerance) || std::isfinite(r.rel_tolerance);
    const char* cls = "diff";
    if (has_tol && std::isfinite(d)) {
      const bool ok = (std::isfinite(r.tolerance) && std::fabs(d) <= r.tolerance) ||
                      (std::isfinite(r.rel_tolerance) && std::isfinite(rel) &&
                       std::fabs(rel) <= r.rel_tolerance);
      cls = ok ? "ok" : "bad";
    }
    std::string note = r.note;
    if (has_tol) {
      std::string tol;
      if (std::isfinite(r.tolerance))
        tol = detail::cat("\u00b1", format_number(r.tolerance, c.significant),
                          r.unit.empty() ? "" : " ", r.unit);
      if (std::isfinite(r.rel_tolerance))
        tol += detail::cat(tol.empty() ? "\u00b1" : " or \u00b1",
                           format_number(r.rel_tolerance, c.significant), " %");
      note = detail::cat("tolerance ", tol, note.empty() ? "" : "; ", note);
    }
    body_ += detail::cat("<tr><td>", html_escape(r.quantity), "</td><td>", html_escape(r.unit),
                         "</td>", cell_html(Cell(r.simulated), c.significant),
                         cell_html(Cell(r.reference), c.significant),
                         cell_html(Cell(d), c.significant, cls), cell_html(Cell(rel), 3, cls),
                         "<td>", html_escape(note), "</td></tr>\n");
  }
  body_ += "</tbody>\n</table>\n";
  return *this;
}

HtmlReport& HtmlReport::key_values(const std::vector<std::pair<std::string, Cell>>& kv,
                                   std::string caption) {
  Table t;
  t.caption = std::move(caption);
  t.header = {"parameter", "value"};
  for (const auto& [k, v] : kv) t.rows.push_back({Cell(k), v});
  return table(t);
}

HtmlReport& HtmlReport::figure(const plot::Figure& fig, std::string caption, Embed how) {
  if (how == Embed::Png) {
    const std::string alt = caption;
    return png(plot::render_png(fig), std::move(caption), alt);
  }
  return svg(plot::render_svg(fig), std::move(caption));
}

HtmlReport& HtmlReport::svg(std::string_view doc, std::string caption) {
  ++figure_count_;
  const std::size_t start = doc.find("<svg");
  if (start == std::string_view::npos) throw std::invalid_argument("report: not an SVG document");
  const std::string prefix = detail::cat("f", std::to_string(figure_count_), "-");
  body_ += detail::cat("<figure>\n", prefix_ids(doc.substr(start), prefix));
  if (!caption.empty())
    body_ += detail::cat("<figcaption>", html_escape(caption), "</figcaption>\n");
  body_ += "</figure>\n";
  return *this;
}

HtmlReport& HtmlReport::png(std::string_view bytes, std::string caption, std::string alt) {
  ++figure_count_;
  body_ += detail::cat("<figure>\n<img alt=\"", html_escape(alt.empty() ? caption : alt),
                       "\" src=\"data:image/png;base64,", base64_encode(bytes), "\">\n");
  if (!caption.empty())
    body_ += detail::cat("<figcaption>", html_escape(caption), "</figcaption>\n");
  body_ += "</figure>\n";
  return *this;
}

HtmlReport& HtmlReport::footer(std::string text) {
  footer_ = std::move(text);
  return *this;
}

std::string HtmlReport::html() const {
  std::string out = detail::cat(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>",
      html_escape(title_), "</title>\n<style>", kCss, "</style>\n</head>\n<body>\n");
  out += detail::cat("<h1>", html_escape(title_), "</h1>\n");
  if (toc_.size() > 1) {
    out += "<nav class=\"toc\"><strong>Contents</strong>\n<ul>\n";
    for (std::size_t k = 0; k < toc_.size(); ++k)
      out += detail::cat("<li class=\"l", std::to_string(toc_[k].first), "\"><a href=\"#s",
                         std::to_string(k + 1), "\">", html_escape(toc_[k].second), "</a></li>\n");
    out += "</ul></nav>\n";
  }
  out += body_;
  if (!footer_.empty()) out += detail::cat("<footer>", html_escape(footer_), "</footer>\n");
  out += "</body>\n</html>\n";
  return out;
}

void HtmlReport::write(const std::string& path) const { write_file_atomic(path, html()); }

}  // namespace scarp
