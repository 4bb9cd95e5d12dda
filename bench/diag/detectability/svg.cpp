// SPDX-License-Identifier: Apache-2.0
// shrink_svg (report.hpp): gnuplot's SVG repeats the SVG defaults on every group, opens empty
// groups, titles every plot and indents every line. Dropping all that leaves the picture unchanged
// and the file far smaller.

#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#include "report.hpp"

namespace torsion::detectability {
namespace {

void erase_all(std::string& l, std::string_view what) {
  for (std::size_t p = l.find(what); p != std::string::npos; p = l.find(what, p)) l.erase(p, what.size());
}

// One line without the defaults, the plot titles, the blanks inside rgb(...) and the indent.
std::string stripped(std::string line) {
  erase_all(line, " stroke-linecap=\"butt\"");
  erase_all(line, " stroke-linejoin=\"miter\"");
  for (std::size_t p = line.find("<title>gnuplot_plot_"); p != std::string::npos;
       p = line.find("<title>gnuplot_plot_", p)) {
    const std::size_t e = line.find("</title>", p);
    if (e == std::string::npos) break;
    line.erase(p, e + 8 - p);
  }
  for (std::size_t p = line.find("rgb("); p != std::string::npos; p = line.find("rgb(", p + 4)) {
    const std::size_t e = line.find(')', p);
    if (e == std::string::npos) break;
    std::string inner = line.substr(p + 4, e - p - 4);
    erase_all(inner, " ");
    line.replace(p + 4, e - p - 4, inner);
  }
  const std::size_t first = line.find_first_not_of(" \t");
  return first == std::string::npos ? std::string() : line.substr(first);
}

// "<g ...>" directly followed by "</g>".
bool empty_group_at(const std::vector<std::string>& lines, std::size_t i) {
  return i + 1 < lines.size() && lines[i].rfind("<g ", 0) == 0 && lines[i].back() == '>' &&
         lines[i][lines[i].size() - 2] != '/' && lines[i + 1] == "</g>";
}

}  // namespace

void shrink_svg(const std::string& path) {
  std::ifstream in(path);
  if (!in) return;
  std::vector<std::string> lines;  // stripped, blank lines dropped
  for (std::string line; std::getline(in, line);) {
    std::string s = stripped(std::move(line));
    if (!s.empty()) lines.push_back(std::move(s));
  }
  in.close();
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (empty_group_at(lines, i)) {
      ++i;
      continue;
    }
    out += lines[i];
    out += '\n';
  }
  std::ofstream(path) << out;
}

}  // namespace torsion::detectability
