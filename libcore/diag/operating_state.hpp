// SPDX-License-Identifier: Apache-2.0
#pragma once
// Operating states of a channel: speed bands. A planet bearing's fault lines scale with the carrier
// speed, and their height with the load that speed comes with, so a baseline taught at one speed
// says little about another. Each band gets its own baseline and teach-in (HealthMonitor); a window
// whose reference speed (WindowResult::reference_speed_hz: the measured carrier speed for a planet
// bearing, the shaft for a plain one) lies in no band is not judged, only counted.
//
//   "diagnosis": { "speed_bands": [ { "name": "low",  "min_hz": 3.4, "max_hz": 4.0 },
//                                   { "name": "high", "min_hz": 4.0, "max_hz": 4.8 } ] }
//
// A band holds [min_hz, max_hz): a speed on a shared edge belongs to the upper band. Bands may
// leave gaps but never overlap. No bands: one band holding every speed (the pre-band behaviour).
// Load bands need a load signal, which no source delivers today (docs/configuration.md).

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "config/json_reader.hpp"

namespace torsion::diag {

inline constexpr std::size_t kMaxSpeedBands = 16;

struct SpeedBand {
  std::string name;  // [A-Za-z0-9_-]{1,32}: part of the baseline file's name
  double min_hz = 0;
  double max_hz = 0;
  [[nodiscard]] bool holds(double speed_hz) const noexcept { return speed_hz >= min_hz && speed_hz < max_hz; }
};

// Reads the "speed_bands" array of a diagnosis section through `r` (its reader), reporting bad
// names, duplicates, min_hz >= max_hz and overlaps at their pointers.
void parse_speed_bands(config::ObjectReader& r, std::vector<SpeedBand>& out);

// The index of the band holding `speed_hz`; with no bands, 0 for every finite speed. nullopt: no
// band holds it (or the speed is not finite).
[[nodiscard]] std::optional<std::size_t> band_of(const std::vector<SpeedBand>& bands, double speed_hz) noexcept;

// Throws std::invalid_argument when the bands are not a valid set (as parse_speed_bands checks).
void check_speed_bands(const std::vector<SpeedBand>& bands);

}  // namespace torsion::diag
