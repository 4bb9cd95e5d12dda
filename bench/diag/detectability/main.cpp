// SPDX-License-Identifier: Apache-2.0
// torsion-detectability: the smallest planet-bearing spall the chain finds, per encoder and noise.
//
// Every window is what the daemon sees (tests/diag/test_gearbox_cases.cpp, through_encoder()):
// the virtual gearbox (libcore/model) -> VirtualEncoder (R lines, f_counter, edge jitter) ->
// IasFromTicks (eq. 40), one IAS sample per line -> optional white IAS noise -> diag::Chain with
// WindowContext{samples_per_rev = R, speed = measured mean}. The model runs once per (spall,
// seed); the same carrier trajectory feeds every encoder configuration, and the same eq. 40 IAS
// every noise level (common random numbers: the curves differ by the encoder, not by the draw).
//
// A fault window "detects" when the offline diagnosis names the seeded fault kind. A healthy
// window (slippage, SlipModel::jitter, as the tests' "slip" case) is a false alarm when it is
// diagnosed as any fault. docs/detectability.md gives the command, the results and their limits.
//
// The pieces: options.cpp (command line), study.cpp and grid.cpp (what is swept), worker.cpp (the
// windows), tally.cpp (the counts), report_text.cpp, report_json.cpp, windows_csv.cpp, plot.cpp
// and svg.cpp (the outputs).
//
// Exit codes: 0 done, 1 run-time failure, 2 bad arguments.

#include <chrono>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>

#include "config/json_reader.hpp"
#include "report.hpp"
#include "study.hpp"
#include "tally.hpp"

namespace torsion::detectability {
namespace {

int run_study(int argc, char** argv) {
  Options opt;
  if (const auto exit_code = parse_command_line(argc, argv, opt)) return *exit_code;
  Study s = configure_study(opt);

  // The reported wall time includes building the grid (a model probe, a validation per spall).
  const auto t_start = std::chrono::steady_clock::now();
  build_grid(s, opt);
  const std::vector<Task> tasks = schedule_tasks(s, opt.healthy_seed);
  const Outcomes results = run_workers(s, tasks, opt.threads, opt.quiet, t_start);
  RunCost cost;
  cost.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  cost.cpu_s = process_cpu_seconds();

  if (!opt.csv_path.empty()) write_windows_csv(opt.csv_path, s, tasks, results);
  const std::vector<Cell> cells = tally_cells(s, tasks, results);
  warn_rule_mismatches(cells);
  std::cout << text_report(opt, s, cells, cost) << std::flush;
  if (!opt.json_path.empty()) write_json(opt, s, cells, cost);
  if (!opt.gnuplot_dir.empty()) write_figure(opt, s, cells);
  return 0;
}

}  // namespace
}  // namespace torsion::detectability

int main(int argc, char** argv) {
  try {
    return torsion::detectability::run_study(argc, argv);
  } catch (const torsion::detectability::BadArguments& e) {
    std::fprintf(stderr, "torsion-detectability: %s\n", e.what());
    return 2;
  } catch (const torsion::config::ConfigError& e) {
    std::fprintf(stderr, "torsion-detectability: %s\n", e.what());
    for (const auto& p : e.problems())
      std::fprintf(stderr, "  %s: %s\n", p.pointer.c_str(), p.message.c_str());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "torsion-detectability: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "torsion-detectability: %s\n", e.what());
    return 1;
  }
}
