// SPDX-License-Identifier: Apache-2.0
#pragma once
// The JSON sidecar beside a recorded signal (docs/signal-metadata.md): what was measured, at
// which rate, on which machine. The shape of ../shared/data/holdout/*.json, optionally with a
// gearbox block for a planet bearing (../shared/data/simulated/*.json); torsion-sim writes it,
// torsion-analyze reads it.
//
//   { "signal": "h01.wav", "quantity": "acceleration", "unit": "g", "sample_rate_hz": 48828.0,
//     "shaft_speed_hz": 25.0, "rotating_race": "inner",
//     "bearing": { "rolling_elements": 8, "element_diameter_m": 0.005969, "pitch_diameter_m": 0.031623,
//                  "contact_angle_deg": 0.0, "designation": "..." },
//     "gearbox": { ... },   // optional, see diag/machine_config.hpp
//     "fault_frequencies_hz": { "bpfi_hz": 50.8, ... },  // optional, informational
//     "note": "..." }       // optional
//
// Required: sample_rate_hz, rotating_race, bearing (+ its three geometry keys), shaft_speed_hz
// (unless gearbox.carrier_speed_hz gives it). Unknown keys are refused, as in every config.

#include <map>
#include <string>

#include "config/json_reader.hpp"
#include "diag/machine_config.hpp"

namespace torsion::signal {

struct SignalMeta {
  std::string signal;    // file name of the signal, relative to the sidecar ("" if not given)
  std::string quantity;  // e.g. "acceleration", "angular_speed"
  std::string unit;      // e.g. "g", "rad/s"
  std::string note;
  double sample_rate_hz = 0;
  diag::MachineConfig machine;
  // The writer's characteristic frequencies (torsion-sim: carrier-frame f_c, f_o^c, f_cg^c,
  // BPFO^c, BPFI^c, f_b^c, BSF^c, mesh), by name. For people and scripts reading the sidecar;
  // the chain always recomputes them from the geometry and the measured speed.
  std::map<std::string, double> fault_frequencies_hz;
};

void parse_signal_meta(config::ObjectReader& r, SignalMeta& out);

// Reads and parses a sidecar file. Throws config::ConfigError listing every problem (with JSON
// pointers) when the file is unreadable, not JSON, or has missing/invalid keys.
SignalMeta load_signal_meta(const std::string& path);

// The sidecar path torsion-analyze looks for by default: the signal's path with its extension
// replaced by ".json" (or ".json" appended when it has none).
std::string default_sidecar_path(const std::string& signal_path);

// Writes a sidecar as JSON text (pretty, 1-space indent, the same keys parse_signal_meta reads).
std::string to_json_text(const SignalMeta& meta);

}  // namespace torsion::signal
