// SPDX-License-Identifier: Apache-2.0
#pragma once
// The tools' figures are drawn by gnuplot (Debian: gnuplot-nox): a tool writes its data files
// and a script into the plot directory, then render() runs gnuplot on the script. Shared by
// torsion-analyze --plot and torsion-trend --plot.

#include <filesystem>
#include <string>

namespace torsion::tools::gnuplot {

// Creates the directory (and parents); throws std::runtime_error naming it.
void make_plot_dir(const std::filesystem::path& dir);
// Writes text to a file; throws std::runtime_error naming the file.
void write_or_throw(const std::filesystem::path& file, const std::string& text);
// The path as a single-quoted gnuplot (and shell) string.
[[nodiscard]] std::string quote_path(const std::filesystem::path& p);
[[nodiscard]] bool available();

struct Rendered {
  bool ok = false;
  std::string message;  // what went wrong: no gnuplot in PATH, or gnuplot failed (see its log)
};
// Runs gnuplot on `script` (in `dir`), its errors into dir/gnuplot.log.
[[nodiscard]] Rendered render(const std::filesystem::path& dir, const std::filesystem::path& script);

}  // namespace torsion::tools::gnuplot
