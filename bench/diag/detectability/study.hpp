// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-detectability's model side: what the command line asks for, the grid it sweeps, and one
// window's outcome. main.cpp describes the study; docs/detectability.md its results.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "diag/chain_params.hpp"
#include "diag/machine_config.hpp"
#include "diag/window_result.hpp"
#include "encoder/encoder_config.hpp"
#include "model/gearbox_config.hpp"

namespace torsion::detectability {

// A command line that cannot be run (exit code 2, as against 1 for a failure while running).
struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// ---- the command line --------------------------------------------------------------------------

// The options as given; validate_options() sorts the lists and drops duplicates.
struct Options {
  std::string fault = "inner";
  std::vector<double> lengths_mm{0.25, 0.5, 1.0, 1.5, 2.0};
  std::vector<double> depths_mm{0.01, 0.02, 0.05, 0.1};
  std::vector<double> lines{1024, 2048, 5000, 10000};
  std::vector<double> counter_mhz{10, 80};
  std::vector<double> noise{0, 0.005, 0.02};
  std::vector<double> jitter_ns{encoder::kTypicalEdgeJitterS * 1e9};
  std::size_t window = 65536, fault_windows = 20, healthy_windows = 100;
  double window_seconds = 0, pd_target = 0.95, fa_target = 0.01;
  std::uint64_t seed = 1, healthy_seed = 0;  // healthy_seed: seed + 1000000 unless given
  unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::string json_path, gnuplot_dir, svg_path, chain_config, gearbox_path, csv_path;
  bool quiet = false;
  double noise_ref_lines = 0;
  std::string command;  // argv joined by spaces, recorded in the JSON

  // Encoder labels name the jitter only when it is one of the swept parameters.
  bool several_jitters() const { return jitter_ns.size() > 1; }
};

// Parses argv into opt. Returns an exit code when the program is to stop here (--help: 0, a
// CLI11 parse error: 2, both already reported by CLI11).
std::optional<int> parse_command_line(int argc, char** argv, Options& opt);

// The checks CLI11 cannot make (ranges, integer lines, ...); throws BadArguments.
void validate_options(Options& opt);

// ---- what is swept -----------------------------------------------------------------------------

struct EncoderCase {
  std::uint32_t lines = 5000;
  double counter_hz = 80e6;
  double jitter_s = encoder::kTypicalEdgeJitterS;
  std::size_t window = 65536;  // lines per window
};

struct SpallCase {
  double length_m = 0;
  double depth_m = 0;
  double drop_m = 0;    // what the ball can actually drop into it (the model's geometric limit)
  std::size_t run = 0;  // index of the distinct model run (spalls with equal length and drop share one)
};

struct Study {
  model::GearboxConfig gearbox;
  model::FaultKind kind = model::FaultKind::inner_race;
  diag::ChainParams chain;
  diag::MachineConfig machine;
  double carrier_hz = 0;  // nominal (static steady state)
  double fs = 0;          // model output rate
  std::vector<EncoderCase> encoders;
  std::vector<double> noise;
  std::vector<SpallCase> spalls;
  std::vector<std::pair<double, double>> runs;  // distinct (length, depth) model runs
  std::size_t fault_windows = 20;
  std::size_t healthy_windows = 100;
  std::uint64_t seed = 1;
  double noise_ref_lines = 0;  // > 0: noise rms scaled by sqrt(R / this) (same density in Hz for every R)

  // The results are columns, one per (encoder, noise), the noise levels of an encoder adjacent.
  std::size_t columns() const { return encoders.size() * noise.size(); }
  std::size_t column(std::size_t encoder, std::size_t noise_level) const {
    return encoder * noise.size() + noise_level;
  }
  const EncoderCase& encoder_of(std::size_t c) const { return encoders[c / noise.size()]; }
  double noise_of(std::size_t c) const { return noise[c % noise.size()]; }
};

// The fault kind, the gearbox and the chain parameters the options name, with the swept values
// copied from the validated options. The encoder and spall grids are left to build_grid().
Study configure_study(Options& opt);

// The encoders and spalls to sweep, and the model's rates (runs the model once to validate it).
void build_grid(Study& s, const Options& opt);

// The spall relief the model applies: what a ball can drop into a chord of the spall's length.
double effective_drop_m(const model::GearboxConfig& c, model::FaultKind kind, double depth_m,
                        double length_m);

// What the chain calls the seeded fault, and where its score is.
diag::DiagnosisState expected_state(model::FaultKind k);
std::size_t score_index(model::FaultKind k);

// ---- running the windows -----------------------------------------------------------------------

// One window: a healthy (slippage) one, or one of a spall's runs.
struct Task {
  bool healthy = false;
  std::size_t run = 0;     // distinct spall run (fault windows)
  std::size_t window = 0;  // window number within its run
  std::uint64_t seed = 0;
};

// What one window gave in one (encoder, noise) column.
struct Outcome {
  diag::DiagnosisState state = diag::DiagnosisState::unknown;
  float target_score_db = 0;  // score of the seeded fault kind (healthy windows: of the studied kind)
  float max_score_db = 0;     // highest of the three fault scores
  std::uint32_t flags = 0;
  std::uint32_t bad_edges = 0;  // eq. 40 samples flagged by IasFromTicks (kIasBadMask)
  float band_low_hz = 0, band_high_hz = 0;
  float kurtosis_lp = 0, kurtosis_med = 0;
  std::array<float, diag::kFaultKinds> scores_db{};
};

// results[task][column].
using Outcomes = std::vector<std::vector<Outcome>>;

// Every window of the study, healthy ones interleaved with the fault ones.
std::vector<Task> schedule_tasks(const Study& s, std::uint64_t healthy_seed);

// Runs the tasks on `threads` threads; progress on stderr unless quiet, timed from t_start.
// Rethrows (as std::runtime_error) the first failure of any thread.
Outcomes run_workers(const Study& s, const std::vector<Task>& tasks, unsigned threads, bool quiet,
                     std::chrono::steady_clock::time_point t_start);

}  // namespace torsion::detectability
