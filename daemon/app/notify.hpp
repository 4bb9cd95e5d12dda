// SPDX-License-Identifier: Apache-2.0
#pragma once
// The service manager protocol (sd_notify(3)): READY=1, RELOADING=1, STOPPING=1, WATCHDOG=1 and
// STATUS=. Without NOTIFY_SOCKET every call is a no-op, so torsiond runs the same in a terminal.

#include <chrono>
#include <optional>
#include <string>

namespace torsion::daemon::app {

class ServiceNotifier {
 public:
  // Reads NOTIFY_SOCKET and the watchdog settings (WATCHDOG_USEC/WATCHDOG_PID,
  // sd_watchdog_enabled(3)). The environment is left in place: reloads notify again.
  ServiceNotifier();

  [[nodiscard]] bool enabled() const noexcept { return enabled_; }
  // The service's WatchdogSec, when the manager expects WATCHDOG=1 pings.
  [[nodiscard]] std::optional<std::chrono::microseconds> watchdog_timeout() const noexcept {
    return watchdog_timeout_;
  }

  void ready(const std::string& status) const;
  void reloading(const std::string& status) const;
  void stopping(const std::string& status) const;
  void watchdog() const;
  void status(const std::string& status) const;

 private:
  void send(const std::string& message) const;

  bool enabled_ = false;
  std::optional<std::chrono::microseconds> watchdog_timeout_;
};

}  // namespace torsion::daemon::app
