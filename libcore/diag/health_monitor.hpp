// SPDX-License-Identifier: Apache-2.0
#pragma once
// Health state of one channel over time: a baseline teach-in per operating state, then alarm
// levels with hysteresis.
//
// Operating states (operating_state.hpp): each window falls in one speed band (by its reference
// speed) or in none. A window in no band is not judged: it is counted (out_of_band()) and neither
// votes nor breaks a run. Without bands every window is in the one implicit band 0.
//
// Teach-in, per band: the first baseline_windows analysable windows of the band are taken as the
// healthy machine; the monitor learns each fault score's mean and spread there (a healthy planet
// bearing already shows lines at multiples of BPFI^c, NOTES.md, so absolute scores would over-call
// it). The end of a band's teach-in is returned once as an event (`taught`); the first one is also
// the state change unknown -> healthy. Windows of a band still teaching do not vote.
//
// Judging: a window votes for a fault when its score reaches the band's alert threshold
// (alarm_levels.hpp: max(margin_db, baseline_sigma x std) above the band's mean), else for
// healthy; a confirmed fault is held while its score stays above the alert release. The vote also
// carries a level (alert, or danger at the danger threshold, held down to its release). The state
// changes only after hysteresis_windows consecutive windows vote for the same new state, at the
// lowest level that run voted; within a fault state, a level changes after hysteresis_windows
// consecutive windows vote for the same new level. Each change is returned once from update()
// (the Alarm topic). Windows carrying fatal quality flags are skipped like out-of-band ones.
//
// With use_baseline = false there is no teach-in and windows are judged by their absolute
// diagnosis (as torsion-analyze does offline); bands, levels and hysteresis still apply.
//
//   "diagnosis": { "baseline_windows": 20, "hysteresis_windows": 3, "margin_db": 6.0,
//                  "baseline_sigma": 3.0, "use_baseline": true, "speed_bands": [...],
//                  "levels": {...} }

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "config/json_reader.hpp"
#include "diag/alarm_levels.hpp"
#include "diag/chain_params.hpp"
#include "diag/operating_state.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

struct HealthMonitorParams {
  int baseline_windows = 20;
  int hysteresis_windows = 3;
  double margin_db = 6.0;
  double baseline_sigma = 3.0;
  bool use_baseline = true;
  std::vector<SpeedBand> speed_bands;  // empty: one band holding every speed
  AlarmLevelParams levels;
};

void parse_health_params(config::ObjectReader& r, HealthMonitorParams& out);

enum class MonitorEvent : std::uint8_t {
  state_change,  // the health state changed (and with it, maybe, the level)
  level_change,  // the level changed within a fault state
  taught,        // a band's teach-in ended (the first one: unknown -> healthy)
};

struct StateChange {
  MonitorEvent event = MonitorEvent::state_change;
  DiagnosisState from = DiagnosisState::unknown;
  DiagnosisState to = DiagnosisState::unknown;
  AlarmLevel level_from = AlarmLevel::cleared;
  AlarmLevel level_to = AlarmLevel::cleared;
  double confidence = 0;
  std::uint64_t window_sequence = 0;  // WindowResult::sequence of the window that completed the run
  std::size_t band = 0;               // the band the window fell in
  // The fault the change is about (`to`, or `from` when clearing; -1 for none, e.g. `taught`), its
  // score in this window, the threshold it crossed (entering a level: its entry; leaving one: the
  // release of the level left) and the band's baseline mean of that score. 0 when fault < 0.
  int fault = -1;
  double score_db = 0;
  double threshold_db = 0;
  double baseline_db = 0;
  std::array<double, kFaultKinds> scores_db{};
  std::array<double, kFaultKinds> alert_db{};  // the alert thresholds the scores were judged against
};

// What teach-in learned, enough to judge with (Welford sums): kept across restarts by the daemon
// (daemon/pipeline/baseline_store.hpp) so that a restart does not teach the machine in again.
struct Baseline {
  int windows = 0;                          // windows taught (== baseline_windows when complete)
  std::array<double, kFaultKinds> mean{};   // mean score [dB] per fault kind
  std::array<double, kFaultKinds> m2{};     // sum of squared deviations (std = sqrt(m2 / (windows - 1)))
};

class HealthMonitor {
 public:
  // Throws std::invalid_argument on out-of-range params (baseline_windows >= 1 when used,
  // hysteresis_windows >= 1, margin_db >= 0, baseline_sigma >= 0, valid bands and levels).
  explicit HealthMonitor(const HealthMonitorParams& params, const ClassifierParams& classifier = {});

  std::optional<StateChange> update(const WindowResult& w) noexcept;

  void restart_baseline() noexcept;  // forget every band's baseline and teach in again

  [[nodiscard]] std::size_t bands() const noexcept { return bands_.size(); }
  // The band of the last analysable window (nullopt: it was out of band, or none seen yet).
  [[nodiscard]] std::optional<std::size_t> current_band() const noexcept { return current_; }

  // The baseline of `band` as taught so far (complete when !teaching(band)).
  [[nodiscard]] Baseline baseline(std::size_t band = 0) const noexcept { return bands_.at(band); }
  // Adopts a complete baseline taught earlier for `band`: no teach-in there; the state becomes
  // unknown until hysteresis_windows windows agree on a verdict. Returns false and changes nothing
  // when it does not fit (use_baseline off, no such band, windows != baseline_windows, non-finite
  // or negative values), so a stale or damaged file can never half-configure the monitor.
  bool adopt_baseline(const Baseline& b, std::size_t band = 0) noexcept;

  [[nodiscard]] DiagnosisState state() const noexcept { return state_; }
  [[nodiscard]] AlarmLevel level() const noexcept { return level_; }
  [[nodiscard]] double confidence() const noexcept { return confidence_; }
  // The band of the last analysable window (band 0 before any) is still teaching in.
  [[nodiscard]] bool teaching() const noexcept { return teaching(current_.value_or(0)); }
  [[nodiscard]] bool teaching(std::size_t band) const noexcept;
  [[nodiscard]] int baseline_windows_seen(std::size_t band = 0) const noexcept { return bands_.at(band).windows; }
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }
  [[nodiscard]] std::uint64_t out_of_band() const noexcept { return out_of_band_; }
  [[nodiscard]] std::array<double, kFaultKinds> baseline_mean(std::size_t band = 0) const noexcept {
    return bands_.at(band).mean;
  }
  [[nodiscard]] std::array<double, kFaultKinds> baseline_std(std::size_t band = 0) const noexcept;
  // Alert thresholds a window's scores are compared with after teach-in.
  [[nodiscard]] std::array<double, kFaultKinds> thresholds(std::size_t band = 0) const noexcept;
  // Every level threshold of each fault kind in `band`.
  [[nodiscard]] std::array<LevelThresholds, kFaultKinds> level_thresholds(std::size_t band = 0) const noexcept;
  // The state the last judged window voted for.
  [[nodiscard]] DiagnosisState last_vote() const noexcept { return vote_; }

 private:
  std::optional<StateChange> learn(const WindowResult& w, std::size_t band) noexcept;
  std::optional<StateChange> judge(const WindowResult& w, std::size_t band) noexcept;
  std::optional<StateChange> level_step(AlarmLevel vote, const WindowResult& w, std::size_t band) noexcept;
  [[nodiscard]] StateChange change(MonitorEvent e, DiagnosisState to, AlarmLevel level_to, const WindowResult& w,
                                   std::size_t band) const noexcept;

  HealthMonitorParams params_;
  ClassifierParams classifier_;
  std::vector<Baseline> bands_;  // one per speed band (one without bands); sized at construction
  std::optional<std::size_t> current_;
  DiagnosisState state_ = DiagnosisState::unknown;
  DiagnosisState pending_ = DiagnosisState::unknown;
  DiagnosisState vote_ = DiagnosisState::unknown;
  AlarmLevel level_ = AlarmLevel::cleared;
  AlarmLevel run_level_ = AlarmLevel::cleared;      // lowest level voted in the run towards pending_
  AlarmLevel pending_level_ = AlarmLevel::cleared;  // the new level a run within state_ votes for
  double confidence_ = 0;
  int streak_ = 0;        // windows voting for pending_ (a new state)
  int level_streak_ = 0;  // windows voting for pending_level_ within state_
  std::uint64_t skipped_ = 0;
  std::uint64_t out_of_band_ = 0;
};

}  // namespace torsion::diag
