// SPDX-License-Identifier: Apache-2.0
#pragma once
// One torsion-sim run: stream the virtual gearbox into the requested files and measure it.

#include <atomic>
#include <cstdint>
#include <string>

#include "model/gearbox_simulator.hpp"

namespace torsion::sim {

struct RunOptions {
  double seconds = 10.0;
  std::uint64_t seed = 1;
  std::string out;           // "" = no signal file
  std::string edges;         // "" = no edge file
  std::uint32_t encoder_lines = 5000;
  double counter_clock_hz = 80e6;
  double edge_jitter_s = 0.0;           // --edges: the virtual encoder's edge-timing noise
  double measurement_noise_rad_s = 0.0; // --out: white noise added to the written IAS (seeded by seed)
  bool progress = false;     // progress bar on stderr
  std::string label;         // shown beside the progress bar
  // Checked between blocks of samples: when it turns true the run ends early, the files closed
  // properly (RunSummary::interrupted, samples = what was written).
  const std::atomic<bool>* stop = nullptr;
};

struct RunSummary {
  double mean_carrier_speed_rad_s = 0;
  double simulated_s = 0;
  double wall_s = 0;             // simulation proper, start-up excluded
  double realtime_factor = 0;    // simulated_s / wall_s
  double startup_s = 0;
  double rhs_evals_per_sim_s = 0;
  double time_step_s = 0;
  double highest_mode_hz = 0;
  double kurtosis_raw = 0;       // of the raw carrier IAS (the model's, before measurement noise)
  double rms_deviation_rad_s = 0;
  double peak_to_peak_rad_s = 0;
  std::uint64_t samples = 0;     // written (fewer than asked for when interrupted)
  bool interrupted = false;      // RunOptions::stop ended the run early
  std::uint64_t edges = 0;
  model::PlanetaryFrequencies frequencies;  // at the measured mean speed
};

RunSummary run_simulation(const model::GearboxConfig& config, const RunOptions& options);

}  // namespace torsion::sim
