// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-detectability's outputs: the tables on stdout, the JSON record, the per-window CSV and
// the gnuplot figure. All read the same tallies; docs/detectability.md explains them.

#include <string>
#include <vector>

#include "study.hpp"
#include "tally.hpp"

namespace torsion::detectability {

// What the run cost, for the record (the only output that differs between identical runs).
struct RunCost {
  double wall_s = 0;
  double cpu_s = 0;  // of the whole process, every thread
};
double process_cpu_seconds();
std::string cpu_model();  // /proc/cpuinfo's first "model name", or "unknown"

// The encoder figures the tables and the JSON give (eq. 40 and 41 of the paper).
struct EncoderFigures {
  double f_line_hz = 0;  // line rate at the nominal carrier speed
  double window_s = 0;
  double ticks_per_line = 0;
  double eq41_min_counter_clock_hz = 0;  // f_shaft = f_c, n_h = 20, Δf = 0.5 Hz
  double quantisation_step_rad_s = 0;    // one tick of eq. 40
  double jitter_noise_rms_rad_s = 0;     // √2 σ_t ω f_line, per sample (an estimate)
};
EncoderFigures encoder_figures(const Study& s, const EncoderCase& e);

const char* rule_name(Rule r);

// The stdout report: the setup, the encoders, detections per spall, the smallest detected spall.
std::string text_report(const Options& opt, const Study& s, const std::vector<Cell>& cells,
                        const RunCost& cost);

// --json: every count and bound. Throws std::runtime_error when the file cannot be written.
void write_json(const Options& opt, const Study& s, const std::vector<Cell>& cells, const RunCost& cost);

// --windows-csv: one line per (window, column). Throws std::runtime_error when it cannot be written.
void write_windows_csv(const std::string& path, const Study& s, const std::vector<Task>& tasks,
                       const Outcomes& results);

// --gnuplot: detectability.dat and .gp in that directory, rendered to the SVG when gnuplot is found.
// Throws std::runtime_error when gnuplot fails.
void write_figure(const Options& opt, const Study& s, const std::vector<Cell>& cells);

// gnuplot's SVG, rewritten smaller with the same picture.
void shrink_svg(const std::string& path);

}  // namespace torsion::detectability
