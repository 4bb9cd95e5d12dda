// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's command line: the options (CLI11) and the checks CLI11 cannot make.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "format.hpp"
#include "study.hpp"

namespace torsion::detectability {
namespace {

void add_grid_options(CLI::App& app, Options& o) {
  app.add_option("--fault", o.fault, "seeded fault kind: inner | outer | ball (planet 1, with slippage)")
      ->capture_default_str();
  app.add_option("--lengths-mm", o.lengths_mm, "spall lengths (mm)")->delimiter(',')->capture_default_str();
  app.add_option("--depths-mm", o.depths_mm,
                 "spall depths C_d (mm); the model caps the relief at what a ball can drop")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--lines", o.lines, "encoder lines per revolution R")->delimiter(',')->capture_default_str();
  app.add_option("--counter-mhz", o.counter_mhz, "counter clock f_counter (MHz)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--noise", o.noise,
                 "extra white IAS noise after eq. 40 (rad/s rms per sample; 0 = encoder only)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option(
      "--noise-ref-lines", o.noise_ref_lines,
      "scale the noise rms by sqrt(R / this), so every R gets the noise density (per Hz) that --noise "
      "gives at this R (0: --noise is per sample for every R)");
  app.add_option("--edge-jitter-ns", o.jitter_ns, "edge-timing jitter of the virtual encoder (ns rms)")
      ->delimiter(',')
      ->capture_default_str();
}

void add_run_options(CLI::App& app, Options& o) {
  app.add_option("--window", o.window, "window length in encoder lines (the daemon's 65536)")
      ->capture_default_str();
  app.add_option("--window-seconds", o.window_seconds,
                 "instead: the same duration for every R (lines = seconds x f_c x R, rounded)");
  app.add_option("--windows", o.fault_windows, "fault windows per spall")->capture_default_str();
  app.add_option("--healthy", o.healthy_windows, "healthy (slippage) windows for the false-alarm rate")
      ->capture_default_str();
  app.add_option("--seed", o.seed,
                 "first seed of the fault windows (seed, seed+1, ...; the same for every spall)")
      ->capture_default_str();
  app.add_option("--healthy-seed", o.healthy_seed,
                 "first seed of the healthy windows (default: seed + 1000000)");
  app.add_option("--threads", o.threads, "worker threads (each runs whole windows)")->capture_default_str();
  app.add_option("--pd", o.pd_target, "detection probability a spall must reach")->capture_default_str();
  app.add_option("--fa", o.fa_target, "false-alarm rate a configuration must stay below")
      ->capture_default_str();
  app.add_option("--chain-config", o.chain_config,
                 "chain parameters (a JSON 'chain' object or a file holding one)");
  app.add_option("--gearbox", o.gearbox_path, "gearbox document (default: the paper's gearbox, built in)");
}

void add_output_options(CLI::App& app, Options& o) {
  app.add_option("--json", o.json_path, "write every count and bound as JSON");
  app.add_option("--gnuplot", o.gnuplot_dir,
                 "write detectability.dat and detectability.gp here (and render with gnuplot)");
  app.add_option("--svg", o.svg_path, "rendered figure (default: DIR/detectability.svg)");
  app.add_option("--windows-csv", o.csv_path, "write one line per analysed window (scores, band, kurtosis)");
  app.add_flag("--quiet", o.quiet, "no progress on stderr");
}

std::string joined_command(int argc, char** argv) {
  std::string c;
  for (int i = 0; i < argc; ++i) c += (i ? " " : "") + std::string(argv[i]);
  return c;
}

// A swept list: non-empty, finite, >= 0 (> 0 unless allow_zero); returned sorted, without duplicates.
std::vector<double> parse_list(const std::string& opt, const std::vector<double>& v, bool allow_zero) {
  if (v.empty()) throw BadArguments(opt + ": empty list");
  for (double x : v) {
    if (!std::isfinite(x) || x < 0 || (!allow_zero && x == 0))
      throw BadArguments(opt + ": bad value " + fmt("%g", x));
  }
  std::vector<double> s = v;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  return s;
}

}  // namespace

std::optional<int> parse_command_line(int argc, char** argv, Options& opt) {
  CLI::App app{
      "torsion-detectability: the smallest planet-bearing spall the diagnostic chain detects in >= 95 % of "
      "windows with < 1 % false alarms, per encoder resolution, counter clock and IAS noise "
      "(docs/detectability.md)"};
  // The groups add their options in the order --help lists them.
  add_grid_options(app, opt);
  add_run_options(app, opt);
  add_output_options(app, opt);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  if (app.count("--healthy-seed") == 0) opt.healthy_seed = opt.seed + 1000000;
  opt.command = joined_command(argc, argv);
  return std::nullopt;
}

void validate_options(Options& opt) {
  opt.lengths_mm = parse_list("--lengths-mm", opt.lengths_mm, false);
  opt.depths_mm = parse_list("--depths-mm", opt.depths_mm, false);
  opt.lines = parse_list("--lines", opt.lines, false);
  opt.counter_mhz = parse_list("--counter-mhz", opt.counter_mhz, false);
  opt.noise = parse_list("--noise", opt.noise, true);
  opt.jitter_ns = parse_list("--edge-jitter-ns", opt.jitter_ns, true);
  if (opt.fault_windows == 0 && opt.healthy_windows == 0)
    throw BadArguments("--windows and --healthy are both 0");
  if (opt.threads == 0) opt.threads = 1;
  if (!(opt.pd_target > 0 && opt.pd_target <= 1) || !(opt.fa_target > 0 && opt.fa_target < 1))
    throw BadArguments("--pd / --fa");
  if (!(opt.noise_ref_lines >= 0)) throw BadArguments("--noise-ref-lines must be >= 0");
}

}  // namespace torsion::detectability
