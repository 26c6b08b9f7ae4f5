#include "report/figure_page.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"

namespace ll::report {

std::string htmlEscape(const std::string& s) {
  std::string o;
  o.reserve(s.size());
  for (char c : s) switch (c) {
      case '&':
        o += "&amp;";
        break;
      case '<':
        o += "&lt;";
        break;
      case '>':
        o += "&gt;";
        break;
      case '"':
        o += "&quot;";
        break;
      case '\'':
        o += "&#39;";
        break;
      default:
        o += c;
    }
  return o;
}

std::string figurePageHtml(const FigurePage& p) {
  std::ostringstream html;
  html << "<!doctype html><html><head><meta charset=\"utf-8\"><title>" << htmlEscape(p.title)
       << "</"
          "title><style>body{font-family:sans-serif;background:#222;color:#eee}figure{display:inline-block;"
          "margin:8px}"
          "img{width:320px}figcaption{width:320px;font-size:13px}table{border-collapse:collapse}"
          "td,th{padding:2px 8px;border-bottom:1px solid #555;text-align:left}tr.marked{background:#733}</style></head><body>"
       << "<h1>" << htmlEscape(p.heading) << "</h1>";
  if (!p.lines.empty()) {
    html << "<p>";
    for (std::size_t i = 0; i < p.lines.size(); ++i) html << (i ? "<br>" : "") << htmlEscape(p.lines[i]);
    html << "</p>";
  }
  if (!p.table.rows.empty()) {
    html << "<table><tr>";
    for (const auto& h : p.table.header) html << "<th>" << htmlEscape(h) << "</th>";
    html << "</tr>\n";
    for (std::size_t r = 0; r < p.table.rows.size(); ++r) {
      const bool marked = std::find(p.table.marked.begin(), p.table.marked.end(), r) != p.table.marked.end();
      html << (marked ? "<tr class=\"marked\">" : "<tr>");
      for (const auto& c : p.table.rows[r]) html << "<td>" << htmlEscape(c) << "</td>";
      html << "</tr>\n";
    }
    html << "</table>";
  }
  for (const auto& f : p.figures)
    html << "<figure><a href=\"" << htmlEscape(f.file) << "\"><img src=\"" << htmlEscape(f.file)
         << "\"></a><figcaption>" << htmlEscape(f.caption) << "</figcaption></figure>\n";
  if (!p.sheet.empty())
    html << "<p>Contact sheet: <a href=\"" << htmlEscape(p.sheet) << "\">" << htmlEscape(p.sheet)
         << "</a></p>";
  html << "</body></html>\n";
  return html.str();
}

void writeFigurePage(const FigurePage& page, const std::filesystem::path& path) {
  const std::string text = figurePageHtml(page);
  writeAtomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw Error(ErrorKind::Io, "cannot write " + tmp.string());
  });
}

}  // namespace ll::report
