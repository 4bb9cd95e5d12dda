// SPDX-License-Identifier: Apache-2.0
#pragma once
// The machine a channel watches: which bearing, which race turns, how fast, and - for a planet
// bearing - the gear set around it. Same JSON shape as a signal sidecar's rotating_race /
// shaft_speed_hz / bearing / gearbox blocks (docs/signal-metadata.md), so a recorded file and a
// live channel describe their machine the same way.
//
//   "machine": {
//     "rotating_race": "inner",          // inner | outer: the race that turns relative to the load
//     "shaft_speed_hz": 29.95,           // speed of the rotating race relative to the fixed one
//     "bearing": { "rolling_elements": 9, "element_diameter_m": 0.00794,
//                  "pitch_diameter_m": 0.03904, "contact_angle_deg": 0.0, "designation": "..." },
//     "gearbox": { "sun_teeth": 21, "planet_teeth": 39, "ring_teeth": 99, "planets": 3,
//                  "carrier_speed_hz": 4.3933 }                    // optional: planet bearing
//   }
//
// With a gearbox block the bearing is a planet bearing seen in the carrier frame (paper eqs
// 32-39): the inner race sits on the pin (fixed), the outer race turns with the planet at
// f_o^c = (Z_r / Z_p) f_c, so rotating_race must be "outer", and the measured speed that scales
// every family is the carrier's (the IAS is the carrier's). Without it the bearing is an ordinary
// one and the measured speed is the rotating race's.

#include <string>

#include "config/json_reader.hpp"
#include "model/kinematics.hpp"

namespace torsion::diag {

enum class RotatingRace { inner, outer };

const char* to_string(RotatingRace r) noexcept;

struct GearboxInfo {
  model::GearTeeth teeth;         // Z_s, Z_p, Z_r
  int planets = 3;
  double carrier_speed_hz = 0.0;  // nominal carrier speed f_c (0: derived from shaft_speed_hz)
};

struct MachineConfig {
  RotatingRace rotating_race = RotatingRace::inner;
  double shaft_speed_hz = 0.0;  // nominal rotating-race speed relative to the fixed race (f_o^c for a planet bearing)
  model::BearingGeometry bearing;
  std::string designation;
  bool has_gearbox = false;
  GearboxInfo gearbox;

  // The speed the families scale with, and that WindowContext::speed_hz measures: the carrier's
  // for a planet bearing, else the rotating race's. Nominal value from the config.
  [[nodiscard]] double nominal_reference_hz() const noexcept;
  // Rotating-race speed (relative to the fixed race) at a given reference speed.
  [[nodiscard]] double race_speed_hz(double reference_hz) const noexcept;
};

// Reads rotating_race, shaft_speed_hz, bearing and gearbox from `r` without calling finish(), so a
// sidecar reader can read its own keys beside them. Required: rotating_race, bearing (with
// rolling_elements, element_diameter_m, pitch_diameter_m), and shaft_speed_hz unless the gearbox
// block gives carrier_speed_hz. Geometry and consistency problems are reported at their keys.
void read_machine_fields(config::ObjectReader& r, MachineConfig& out);

// The "machine" object of a channel: read_machine_fields() then finish().
void parse_machine_config(config::ObjectReader& r, MachineConfig& out);

}  // namespace torsion::diag
