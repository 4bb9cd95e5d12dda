// SPDX-License-Identifier: Apache-2.0
#include "gnuplot.hpp"

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace torsion::tools::gnuplot {

void make_plot_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create plot directory " + dir.string() + ": " + ec.message());
}

void write_or_throw(const std::filesystem::path& file, const std::string& text) {
  std::ofstream o(file);
  o << text;
  if (!o) throw std::runtime_error("cannot write " + file.string());
}

std::string quote_path(const std::filesystem::path& p) {
  std::string out = "'";
  for (const char c : p.string()) out += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

bool available() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  const std::string p(path);
  std::size_t i = 0;
  while (i <= p.size()) {
    std::size_t j = p.find(':', i);
    if (j == std::string::npos) j = p.size();
    std::error_code ec;
    if (j > i && std::filesystem::exists(std::filesystem::path(p.substr(i, j - i)) / "gnuplot", ec)) return true;
    i = j + 1;
  }
  return false;
}

Rendered render(const std::filesystem::path& dir, const std::filesystem::path& script) {
  if (!available())
    return {false, "gnuplot not found in PATH (Debian: apt install gnuplot-nox): wrote data and " + script.string() +
                       " but no figures"};
  const std::string cmd = "gnuplot " + quote_path(script) + " 2>" + quote_path(dir / "gnuplot.log");
  if (std::system(cmd.c_str()) != 0) return {false, "gnuplot failed (see " + (dir / "gnuplot.log").string() + ")"};
  return {true, ""};
}

}  // namespace torsion::tools::gnuplot
