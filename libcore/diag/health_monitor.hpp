// SPDX-License-Identifier: Apache-2.0
#pragma once
// Health state of one channel over time: a baseline teach-in, then hysteresis.
//
// Teach-in: the first baseline_windows analysable windows are taken as the healthy machine; the
// monitor learns each fault score's mean and spread there (a healthy planet bearing already
// shows lines at multiples of BPFI^c, NOTES.md, so absolute scores would over-call it). After
// teach-in a window votes for a fault when its score exceeds the baseline mean by more than
// max(margin_db, baseline_sigma x std), else for healthy; the state changes only after
// hysteresis_windows consecutive windows vote for the same new state. Each change is returned
// once from update() (the Alarm topic); the end of teach-in is the change unknown -> healthy.
// Windows carrying fatal quality flags are skipped: they neither vote nor break a run.
//
// With use_baseline = false there is no teach-in and windows are judged by their absolute
// diagnosis (as torsion-analyze does offline); hysteresis still applies.
//
//   "diagnosis": { "baseline_windows": 20, "hysteresis_windows": 3, "margin_db": 6.0,
//                  "baseline_sigma": 3.0, "use_baseline": true }

#include <array>
#include <cstdint>
#include <optional>

#include "config/json_reader.hpp"
#include "diag/chain_params.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

struct HealthMonitorParams {
  int baseline_windows = 20;
  int hysteresis_windows = 3;
  double margin_db = 6.0;
  double baseline_sigma = 3.0;
  bool use_baseline = true;
};

void parse_health_params(config::ObjectReader& r, HealthMonitorParams& out);

struct StateChange {
  DiagnosisState from = DiagnosisState::unknown;
  DiagnosisState to = DiagnosisState::unknown;
  double confidence = 0;
  std::uint64_t window_sequence = 0;  // WindowResult::sequence of the window that completed the run
  std::array<double, kFaultKinds> scores_db{};
  std::array<double, kFaultKinds> baseline_db{};  // the thresholds the scores were judged against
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
  // hysteresis_windows >= 1, margin_db >= 0, baseline_sigma >= 0).
  explicit HealthMonitor(const HealthMonitorParams& params, const ClassifierParams& classifier = {});

  std::optional<StateChange> update(const WindowResult& w) noexcept;

  void restart_baseline() noexcept;  // forget the baseline and teach in again

  // The baseline as taught so far (complete when !teaching()).
  [[nodiscard]] Baseline baseline() const noexcept { return {taught_, mean_, m2_}; }
  // Adopts a complete baseline taught earlier: no teach-in, the next window is judged; the state
  // stays unknown until hysteresis_windows windows agree on a verdict. Returns false and changes
  // nothing when it does not fit (use_baseline off, windows != baseline_windows, non-finite or
  // negative values), so a stale or damaged file can never half-configure the monitor.
  bool adopt_baseline(const Baseline& b) noexcept;

  [[nodiscard]] DiagnosisState state() const noexcept { return state_; }
  [[nodiscard]] double confidence() const noexcept { return confidence_; }
  [[nodiscard]] bool teaching() const noexcept { return params_.use_baseline && taught_ < params_.baseline_windows; }
  [[nodiscard]] int baseline_windows_seen() const noexcept { return taught_; }
  [[nodiscard]] std::uint64_t skipped() const noexcept { return skipped_; }
  [[nodiscard]] std::array<double, kFaultKinds> baseline_mean() const noexcept { return mean_; }
  [[nodiscard]] std::array<double, kFaultKinds> baseline_std() const noexcept;
  // Thresholds a window's scores are compared with after teach-in.
  [[nodiscard]] std::array<double, kFaultKinds> thresholds() const noexcept;
  // The state the last window voted for (after teach-in).
  [[nodiscard]] DiagnosisState last_vote() const noexcept { return vote_; }

 private:
  HealthMonitorParams params_;
  ClassifierParams classifier_;
  DiagnosisState state_ = DiagnosisState::unknown;
  DiagnosisState pending_ = DiagnosisState::unknown;
  DiagnosisState vote_ = DiagnosisState::unknown;
  double confidence_ = 0;
  int streak_ = 0;
  int taught_ = 0;
  std::uint64_t skipped_ = 0;
  std::array<double, kFaultKinds> mean_{};
  std::array<double, kFaultKinds> m2_{};
};

}  // namespace torsion::diag
