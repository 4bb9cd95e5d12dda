// SPDX-License-Identifier: Apache-2.0
#pragma once
// A point-in-time copy of every pipeline counter, for the Status topic and the periodic log.
// Built by Pipeline::status() from atomics (relaxed loads: each number is exact, the set is not a
// single instant). Counters are since start; rates are over the last measurement period (~1 s).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace torsion::daemon::pipeline {

enum class RunState : std::uint8_t {
  starting,  // opened, no data yet
  running,   // delivering / analysing
  stalled,   // no input for longer than Timing::stall_after (or a plugin call did not return)
  failed,    // stopped after an error; last_error says why
  stopped,   // not running (before start, after stop)
  finished,  // a finite source delivered its last sample
};
const char* to_string(RunState s) noexcept;

struct DropCount {
  std::string reason;  // snake_case, e.g. "ring_overrun_oldest", "sequence_gap"
  std::uint64_t count = 0;
};

struct SourceStatus {
  std::string name;
  std::string plugin;
  RunState state = RunState::stopped;
  std::string last_error;        // "" when none
  double input_rate_hz = 0.0;    // samples/s from the plugin
  std::uint64_t samples = 0;     // samples read from the plugin
  std::uint64_t gaps = 0;        // sequence jumps + samples flagged GAP_BEFORE, over its channels
  std::uint64_t restarts = 0;    // restarts after E_IO
  std::uint64_t stalls = 0;      // times the source went stalled
  std::uint64_t errors = 0;      // failed plugin calls
  double uptime_s = 0.0;         // since the source last started delivering
  std::vector<DropCount> drops;     // host-side reasons (unrouted_channel) + the plugin's loss counters
  std::vector<DropCount> counters;  // the plugin's error and information counters
};

struct ChannelStatus {
  std::string name;
  std::string source;
  RunState state = RunState::stopped;
  std::string diagnosis = "unknown";  // hysteresis-filtered health state (diag::HealthMonitor)
  double input_rate_hz = 0.0;         // samples/s into the ring
  double ring_fill = 0.0;             // fraction of ring capacity in use, [0, 1]
  std::uint64_t ring_capacity = 0;
  std::uint64_t samples = 0;          // pushed into the ring (incl. those evicted later)
  std::uint64_t gaps = 0;             // index gaps seen by the window scheduler
  std::uint64_t lost_samples = 0;     // samples inside those gaps
  std::uint64_t windows = 0;          // windows analysed
  std::uint64_t windows_skipped = 0;  // windows dropped by the gap policy
  std::uint64_t windows_flagged = 0;  // windows analysed with a defect flag (flag policy)
  std::uint64_t alarms = 0;           // Alarm events (state and level changes, teach-ins, re-teaches)
  std::string level = "cleared";      // alarm level of the health state: cleared|alert|danger
  std::string band;                   // speed band of the last window ("" none configured, or out of band)
  bool in_band = true;                // the last window fell in a band
  std::uint64_t out_of_band_windows = 0;  // windows in no speed band (not judged)
  std::string baseline = "off";       // persisted baseline: off|teaching|loaded|saved|save_failed
  std::string baseline_note;          // why it teaches in: a refused file, a re-teach; or a failed save
  double latency_last_ms = 0.0;       // window complete (batch popped) → record in the result ring
  double latency_max_ms = 0.0;        // maximum since start
  double latency_mean_ms = 0.0;
  std::vector<DropCount> drops;       // ring_overrun_newest/oldest, result_ring_full, ias_* reasons
};

struct StatusSnapshot {
  std::int64_t timestamp_ns = 0;  // CLOCK_REALTIME, ns since epoch
  double uptime_s = 0.0;          // since Pipeline::start()
  std::uint64_t progress = 0;     // Pipeline::progress()
  std::vector<SourceStatus> sources;
  std::vector<ChannelStatus> channels;

  // Total samples dropped anywhere (rings, result ring, plugins' loss counters): 0 = lossless.
  [[nodiscard]] std::uint64_t total_drops() const noexcept;
  // One line for the periodic log.
  [[nodiscard]] std::string summary() const;
};

}  // namespace torsion::daemon::pipeline
