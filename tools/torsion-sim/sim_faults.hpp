// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-sim's fault arguments → the gearbox's faults: the one-fault options (--fault, --planet,
// --depth-mm, --length-mm, optionally --fault-onset-s and --growth-mm-per-h: a schedule of one
// onset for all of them) or a schedule file (--faults FILE, model/fault_schedule.hpp).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "model/gearbox_config.hpp"

namespace torsion::sim {

struct FaultArgs {
  std::vector<std::string> kinds;  // --fault: none, slip, inner, outer, ball
  int planet = 1;
  double depth_mm = 0;  // 0: the default spall's
  double length_mm = 0;
  double onset_s = -1;          // --fault-onset-s; < 0: not given (onset 0)
  double growth_mm_per_h = -1;  // --growth-mm-per-h; < 0: not given (no growth)
  std::string schedule_path;    // --faults FILE
  bool depth_sweep = false;     // --depth-sweep makes its own spalls
};

// Replaces cfg.faults as the arguments say (no fault argument: the gearbox file's faults stay).
// Throws std::invalid_argument for contradicting arguments and config::ConfigError (naming the
// file and each entry's JSON pointer) for a bad schedule file.
void apply_fault_args(const FaultArgs& a, model::GearboxConfig& cfg);

// The record of a run's faults in its sidecar: one string per schedule entry, each the entry's
// JSON (model::fault_schedule_json; a sidecar reader takes only strings in a *_comment key).
nlohmann::json fault_schedule_comment(const model::FaultConfig& faults);

}  // namespace torsion::sim
