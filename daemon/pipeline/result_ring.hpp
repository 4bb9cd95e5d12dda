// SPDX-License-Identifier: Apache-2.0
#pragma once
// Analysis → publisher: fixed-size AnalysisRecords, one SPSC ring per channel (each analysis thread
// is the single producer of its channel's ring) behind one consumer-side facade, so the publisher
// (the single consumer) drains every channel with try_pop(). A full channel ring refuses the new
// record (drop_newest); the drop is counted in that channel's status as "result_ring_full".

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "diag/alarm_levels.hpp"
#include "diag/window_result.hpp"
#include "io/spsc_ring.hpp"

namespace torsion::daemon::pipeline {

inline constexpr std::size_t kRecordNameLength = 32;  // app::kMaxNameLength

// What an Alarm sample reports (docs/topics.md): a change diag::HealthMonitor confirmed on this
// window, the end of a band's teach-in, or an operator's re-teach (torsiond --reteach).
enum class AlarmKind : std::uint8_t { state_change, level_change, taught, reteach };

struct AlarmEvent {  // the first six members keep their order: brace-initialised by older code
  bool present = false;
  diag::DiagnosisState previous = diag::DiagnosisState::unknown;
  diag::DiagnosisState state = diag::DiagnosisState::unknown;
  double confidence = 0.0;                // of the new state, [0, 1]
  std::uint32_t windows_confirming = 0;   // windows that agreed before the change (hysteresis)
  std::uint64_t alarm_index = 0;          // 1-based, alarms raised on this channel since start
  AlarmKind kind = AlarmKind::state_change;
  diag::AlarmLevel previous_level = diag::AlarmLevel::cleared;
  diag::AlarmLevel level = diag::AlarmLevel::cleared;
  std::int8_t fault = -1;                 // score index the change is about (diag::StateChange::fault)
  double score_db = 0.0;                  // that score in this window
  double threshold_db = 0.0;              // the threshold it crossed
  double baseline_db = 0.0;               // the band's baseline mean of that score
};

struct AnalysisRecord {
  std::uint32_t channel_index = 0;                        // index into the config's channels
  std::array<char, kRecordNameLength + 1> channel_name{}; // NUL-terminated
  std::uint64_t window_index = 0;       // 1-based, windows analysed on this channel since start
  std::int64_t window_start_ns = 0;     // CLOCK_REALTIME of the window's first / last sample
  std::int64_t window_end_ns = 0;
  std::int64_t analyzed_ns = 0;         // CLOCK_REALTIME when the chain finished
  std::uint64_t first_sample_index = 0; // io::Sample::index range (angle index for encoder input)
  std::uint64_t last_sample_index = 0;
  std::uint32_t window_flags = 0;       // io::WindowFlag bits (flag policy)
  std::uint64_t gap_samples = 0;        // samples missing inside the window (flag policy)
  double revolutions = 0.0;             // window length in carrier revolutions (0 = unknown)
  double mean_speed_rad_s = 0.0;        // mean IAS over the window
  double latency_ms = 0.0;              // window complete → record pushed
  diag::DiagnosisState health = diag::DiagnosisState::unknown;  // hysteresis-filtered state after this window
  diag::AlarmLevel level = diag::AlarmLevel::cleared;            // its alarm level
  std::int32_t band_index = 0;          // the window's speed band (0 without bands), -1: in none (not judged)
  std::array<char, kRecordNameLength + 1> band{};  // that band's name ("" out of band or without bands)
  std::uint64_t out_of_band_windows = 0;  // windows in no band so far on this channel (not judged)
  diag::WindowResult result;            // the chain's output for this window
  AlarmEvent alarm;
};
static_assert(std::is_trivially_copyable_v<AnalysisRecord>);

class ResultRing {
 public:
  ResultRing(std::size_t channels, std::size_t capacity_per_channel);

  // ---- producer side (analysis thread of `channel` only) ----
  // false when the channel's ring is full (record dropped and counted).
  bool push(std::size_t channel, const AnalysisRecord& record) noexcept;

  // ---- consumer side (the publisher thread only) ----
  // Takes the next record of any channel (round robin, so a busy channel cannot starve others).
  bool try_pop(AnalysisRecord& out) noexcept;

  // ---- any thread ----
  [[nodiscard]] std::size_t channels() const noexcept { return rings_.size(); }
  [[nodiscard]] std::uint64_t dropped(std::size_t channel) const noexcept;
  [[nodiscard]] std::uint64_t pushed(std::size_t channel) const noexcept;
  [[nodiscard]] std::size_t size_approx() const noexcept;

 private:
  std::vector<std::unique_ptr<io::SpscRing<AnalysisRecord>>> rings_;
  std::size_t next_ = 0;  // consumer's round-robin position
};

}  // namespace torsion::daemon::pipeline
