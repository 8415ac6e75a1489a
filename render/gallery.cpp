#include "render/gallery.h"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace drumseg::render {

std::string htmlEscape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  return out;
}

void writeFigureIndex(const std::filesystem::path& path, const std::string& title,
                      std::span<const FigureEntry> figures, std::span<const SummaryTable> tables) {
  for (const SummaryTable& t : tables)
    for (std::size_t r = 0; r < t.rows.size(); ++r)
      if (t.rows[r].size() != t.header.size())
        throw std::invalid_argument("figure index table '" + t.caption + "' row " +
                                    std::to_string(r) + " has " +
                                    std::to_string(t.rows[r].size()) + " cells, header " +
                                    std::to_string(t.header.size()));
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>"
       << htmlEscape(title) << "</title>\n<style>\n"
       << "body{font-family:sans-serif;max-width:1400px;margin:2em auto;padding:0 1em;"
          "color:#222}\n"
       << "figure{margin:2em 0}img{max-width:100%;border:1px solid #ccc}\n"
       << "figcaption{margin-top:.5em}table{border-collapse:collapse;margin:1em 0}\n"
       << "th,td{border:1px solid #bbb;padding:.3em .7em;text-align:right}"
          "th{background:#eee}\n</style>\n</head>\n<body>\n<h1>"
       << htmlEscape(title) << "</h1>\n";
  for (const SummaryTable& t : tables) {
    html << "<table>\n";
    if (!t.caption.empty()) html << "<caption>" << htmlEscape(t.caption) << "</caption>\n";
    html << "<tr>";
    for (const auto& h : t.header) html << "<th>" << htmlEscape(h) << "</th>";
    html << "</tr>\n";
    for (const auto& row : t.rows) {
      html << "<tr>";
      for (const auto& cell : row) html << "<td>" << htmlEscape(cell) << "</td>";
      html << "</tr>\n";
    }
    html << "</table>\n";
  }
  for (const FigureEntry& f : figures)
    html << "<figure>\n<a href=\"" << htmlEscape(f.file) << "\"><img src=\"" << htmlEscape(f.file)
         << "\" alt=\"" << htmlEscape(f.caption) << "\"></a>\n<figcaption>"
         << htmlEscape(f.caption) << "</figcaption>\n</figure>\n";
  html << "</body>\n</html>\n";

  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.has_parent_path()) fs::create_directories(path.parent_path(), ec);
  fs::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << html.str();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path, ec);
  if (ec) throw std::runtime_error("cannot rename " + tmp.string() + " to " + path.string());
}

}  // namespace drumseg::render
