// SPDX-License-Identifier: Apache-2.0
#pragma once
// The fault schedule: faults that appear at a time and grow, several at once, in the units a user
// thinks in. The simulator source takes it as its "faults" option, torsion-sim as --faults FILE;
// both turn it into the FaultConfig the virtual gearbox runs (SpallConfig::onset_s and
// growth_m_per_s, SlipConfig::onset_s).
//
//   [ {"kind": "inner", "planet": 1, "onset_s": 60, "depth_mm": 0.05, "growth_mm_per_h": 0.5},
//     {"kind": "ball", "planet": 2, "ball": 3, "onset_s": 120, "length_mm": 1.0},
//     {"kind": "slip", "onset_s": 30} ]
//
// Every entry:
//   kind             required: "inner" | "outer" | "ball" | "slip" ("inner_race", "outer_race" too)
//   onset_s          s, >= 0, default 0. The simulated time of the output (0 = the first sample);
//                    before it the gearbox is healthy. 0: present from the start, start-up included.
// Spalls (inner, outer, ball):
//   planet           1-based, default 1
//   ball             kind "ball" only: 1-based ball, default 1
//   depth_mm         > 0, default 0.1: depth C_d at the onset
//   growth_mm_per_h  >= 0, default 0: the depth grows by this from the onset on (capped at the
//                    ball radius; the drop a ball sees stays limited by the length, eqs 28-30:
//                    ~0.066 mm on the inner race for the default 1.5 mm)
//   length_mm        > 0, default 1.5: circumferential extent
//   taper            [0, 1], default 0.5: Tukey taper of the depth profile
//   angle_deg        degrees in the bearing frame, or "load_zone" (default)
// Slip (at most one entry):
//   planet / planets one 1-based planet, or a list; absent: every planet
//   model            "jitter" (default, the paper's eq. 2) | "memory"
//   amplitude_rad    >= 0, default 0.0157;  correlation_time_s > 0, default 0.01;
//   update_hz        > 0, default 1e4
//
// A key of the other family (depth_mm on slip, model on a spall, ball on a race spall) is refused
// with a message saying so; everything else with the config reader's messages and pointers.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"
#include "model/gearbox_config.hpp"

namespace torsion::model {

struct FaultSchedule {
  FaultConfig faults;                       // what the virtual gearbox runs
  std::vector<std::string> spall_pointers;  // JSON pointer of the entry of each faults.spalls[i]
  std::string slip_pointer;                 // of the slip entry; "" when there is none
};

// Reads the array `value` found at JSON pointer `pointer`; problems go to `problems` with the
// pointer of the offending value (e.g. "/sources/0/options/faults/1/depth_mm").
void parse_fault_schedule(const nlohmann::json& value, const std::string& pointer, config::Problems& problems,
                          FaultSchedule& out);

// The checks that need the gearbox (the planet and the ball exist, the spall fits its race, is not
// deeper than the ball radius), reported at the schedule's own pointers and keys.
void check_fault_schedule(const GearboxConfig& gearbox, const FaultSchedule& schedule,
                          config::Problems& problems);

// A schedule file: the array itself, or an object {"faults": [...]} (comments allowed). Throws
// config::ConfigError naming the file and every problem.
FaultSchedule load_fault_schedule(const std::string& path);

// The faults in the schedule's form (mm, mm/h; resolved angles included when known): what a run
// records of its faults.
nlohmann::json fault_schedule_json(const FaultConfig& faults);

// One line for logs and notes, e.g. "inner_race spall on planet 1 from t = 60 s (0.05 mm deep,
// growing 0.5 mm/h, 1.5 mm long)"; "none" without faults.
std::string describe_faults(const FaultConfig& faults);

}  // namespace torsion::model
