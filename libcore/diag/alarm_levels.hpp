// SPDX-License-Identifier: Apache-2.0
#pragma once
// Alert and danger levels of the fault scores, with hysteresis (HealthMonitor applies them after
// its confirming windows). Per fault kind k, against the baseline of the window's band:
//
//   excess_k  = max(margin_db, baseline_sigma x std_k)      the baseline-relative margin
//   alert_k   = max(detect_db, mean_k + excess_k)           the threshold a window votes a fault at
//   danger_k  = alert_k + excess_k                          twice the margin above the baseline
//   release_k = level threshold - hysteresis_k, hysteresis_k = excess_k / 2
//
// so the defaults add no number of their own. Without a baseline (use_baseline false) the mean is
// 0, excess_k = margin_db and alert_k = detect_db. Each may be set per channel (dB above the baseline mean, so one setting fits every band):
//
//   "levels": { "hysteresis_db": 3.0,
//               "inner_race": { "alert_margin_db": 6.0, "danger_margin_db": 15.0 }, ... }
//
// A level is entered when the score reaches its threshold and left only when it falls below the
// release; a fault state is likewise held while its score stays above alert_k's release.

#include <array>
#include <cstdint>
#include <optional>

#include "config/json_reader.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

enum class AlarmLevel : std::uint8_t { cleared, alert, danger };
const char* to_string(AlarmLevel l) noexcept;

struct FaultLevelParams {
  std::optional<double> alert_margin_db;   // dB above the baseline mean; absent: derived (above)
  std::optional<double> danger_margin_db;  // dB above the baseline mean; > alert_margin_db
};

struct AlarmLevelParams {
  std::optional<double> hysteresis_db;  // absent: half the baseline-relative margin, per kind
  std::array<FaultLevelParams, kFaultKinds> faults{};  // inner_race, outer_race, ball
};

// Reads the "levels" object of a diagnosis section (r.finish() of the nested readers included).
void parse_alarm_levels(config::ObjectReader& levels, AlarmLevelParams& out);

// Throws std::invalid_argument when a margin is negative or not finite, or danger <= alert.
void check_alarm_levels(const AlarmLevelParams& p);

// The thresholds of one fault kind in dB.
struct LevelThresholds {
  double alert_db = 0;
  double danger_db = 0;
  double hysteresis_db = 0;
  [[nodiscard]] double entry(AlarmLevel l) const noexcept { return l == AlarmLevel::danger ? danger_db : alert_db; }
  [[nodiscard]] double release(AlarmLevel l) const noexcept { return entry(l) - hysteresis_db; }
};

// The thresholds from a baseline mean, the derived margin excess_db and the derived alert
// threshold (max(detect_db, mean + excess) with a baseline, detect_db without; see above).
[[nodiscard]] LevelThresholds level_thresholds(const FaultLevelParams& p, const std::optional<double>& hysteresis_db,
                                               double mean_db, double excess_db, double derived_alert_db) noexcept;

// The level a window's score votes for, given the level now held: a higher level from its entry
// threshold, the held level while the score stays at or above its release, else the highest
// lower level the score still holds (entering from below needs the entry threshold again).
[[nodiscard]] AlarmLevel level_vote(double score_db, AlarmLevel held, const LevelThresholds& t) noexcept;

}  // namespace torsion::diag
