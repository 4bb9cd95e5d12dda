// SPDX-License-Identifier: Apache-2.0
#pragma once
// Decides whether the systemd watchdog may be petted: only while the pipeline's progress counter
// has advanced within the last `stall_limit`. A stalled pipeline therefore stops the pings, and
// systemd (WatchdogSec, Restart=on-failure) restarts the service. Pure logic, clock injected.

#include <chrono>
#include <cstdint>

namespace torsion::daemon::app {

class ProgressWatchdog {
 public:
  using Clock = std::chrono::steady_clock;

  ProgressWatchdog(std::chrono::nanoseconds stall_limit, std::uint64_t progress, Clock::time_point now) noexcept
      : stall_limit_(stall_limit), last_progress_(progress), last_advance_(now) {}

  // Feeds the current progress counter; returns true while it advanced within the stall limit.
  bool update(std::uint64_t progress, Clock::time_point now) noexcept {
    if (progress != last_progress_) {
      last_progress_ = progress;
      last_advance_ = now;
    }
    return now - last_advance_ <= stall_limit_;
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
