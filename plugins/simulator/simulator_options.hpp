// SPDX-License-Identifier: Apache-2.0
#pragma once
// Options of the simulator source (a source's "options" object in the daemon config):
//
//   { "gearbox": "",              // gearbox JSON (configs/paper-gearbox.json shape); "" = the shipped
//                                 //   <data_dir>/configs/paper-gearbox.json
//     "fault": "config",          // config | none | inner | outer | ball | slip: "config" keeps the
//                                 //   gearbox file's faults, the others replace them with the default
//                                 //   spall (model::default_spall) or slip on `planet`
//     "planet": 1,                // 1-based planet carrying the fault
//     "seed": 1,                  // model randomness (slip)
//     "mode": "realtime",         // realtime: paced to the wall clock | free_running: as fast as the
//                                 //   model runs, blocking (never dropping) when the reader is slow
//     "speed_factor": 1.0,        // time compression k: the gearbox runs k times faster (all speeds and
//                                 //   frequencies x k, orders unchanged): k x the edge rate
//     "loop_s": 0,                // > 0: simulate this many seconds once at start-up and replay them
//                                 //   cyclically (angle continued) — for rates the live model cannot reach
//     "emit_ias": false,          // also deliver the model's IAS on channel 1 (output rate x k)
//     "encoder": { ... },         // encoder::EncoderConfig: lines_per_rev, counter_clock_hz, line errors
//     "initial_counter": 0,       // counter value at the first sample (exercise wrap-around)
//     "buffer_samples": 262144 }  // plugin-internal queue between the model thread and read()

#include <cstdint>
#include <string>

#include "config/json_reader.hpp"
#include "encoder/encoder_config.hpp"
#include "model/gearbox_config.hpp"

namespace torsion::plugins::simulator {

enum class FaultChoice { config, none, inner, outer, ball, slip };
enum class Mode { realtime, free_running };

struct SimulatorOptions {
  std::string gearbox;
  FaultChoice fault = FaultChoice::config;
  int planet = 1;
  std::uint64_t seed = 1;
  Mode mode = Mode::realtime;
  double speed_factor = 1.0;
  double loop_s = 0.0;
  bool emit_ias = false;
  encoder::EncoderConfig encoder;
  std::uint32_t initial_counter = 0;
  std::size_t buffer_samples = 262144;
};

// Reads every key with defaults, reports problems through `r`, calls r.finish().
void parse_simulator_options(config::ObjectReader& r, SimulatorOptions& out);

// The gearbox file (default: <data_dir>/configs/paper-gearbox.json) with the fault choice applied.
// Throws config::ConfigError (the file's problems) or std::runtime_error.
model::GearboxConfig resolve_gearbox(const SimulatorOptions& o, const std::string& data_dir);

}  // namespace torsion::plugins::simulator
