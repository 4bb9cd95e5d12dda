// SPDX-License-Identifier: Apache-2.0
#pragma once
// Decides whether the systemd watchdog may be petted. The watchdog covers torsiond's own threads,
// not its inputs (docs/operations.md, "Watchdog"): pings stop when
//  - the pipeline's progress counter has not advanced for `stall_limit` (an analysis thread is
//    wedged or far too slow), or
//  - a source plugin's read() has not returned for `stall_limit` (its acquisition thread is hung in
//    the plugin; read() honours a timeout of milliseconds, so that call will not come back).
// A source that is silent — read() keeps returning with no data — stops neither: the daemon keeps
// running and reports the source as stalled on the Status topic and in the log. systemd
// (WatchdogSec, Restart=on-failure) restarts a daemon whose pings stopped. Pure logic, clock injected.

#include <chrono>
#include <cstdint>

namespace torsion::daemon::app {

class ProgressWatchdog {
 public:
  using Clock = std::chrono::steady_clock;

  enum class Verdict {
    progressing,       // pings may go on
    analysis_stalled,  // the progress counter did not move for the stall limit
    plugin_call_hung,  // a plugin read() has not returned for longer than the stall limit
  };

  ProgressWatchdog(std::chrono::nanoseconds stall_limit, std::uint64_t progress, Clock::time_point now) noexcept
      : stall_limit_(stall_limit), last_progress_(progress), last_advance_(now) {}

  // Feeds the progress counter and the longest plugin call now in progress (0 when none).
  Verdict judge(std::uint64_t progress, std::chrono::nanoseconds longest_plugin_call, Clock::time_point now) noexcept {
    if (progress != last_progress_) {
      last_progress_ = progress;
      last_advance_ = now;
    }
    if (now - last_advance_ > stall_limit_) return Verdict::analysis_stalled;
    if (longest_plugin_call > stall_limit_) return Verdict::plugin_call_hung;
    return Verdict::progressing;
  }

  // The progress counter alone: true while it advanced within the stall limit.
  bool update(std::uint64_t progress, Clock::time_point now) noexcept {
    return judge(progress, std::chrono::nanoseconds::zero(), now) == Verdict::progressing;
  }

  // Time since the counter last moved (as of the last update's `now`).
  [[nodiscard]] std::chrono::nanoseconds since_advance(Clock::time_point now) const noexcept {
    return now - last_advance_;
  }

 private:
  std::chrono::nanoseconds stall_limit_;
  std::uint64_t last_progress_;
  Clock::time_point last_advance_;
};

}  // namespace torsion::daemon::app
