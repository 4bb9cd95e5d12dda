// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/notify.hpp"

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include <spdlog/spdlog.h>
#include <systemd/sd-daemon.h>

namespace torsion::daemon::app {

ServiceNotifier::ServiceNotifier() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  enabled_ = socket != nullptr && *socket != '\0';
  std::uint64_t usec = 0;
  const int r = sd_watchdog_enabled(0, &usec);
  if (r > 0 && usec > 0) watchdog_timeout_ = std::chrono::microseconds(usec);
  if (r < 0) spdlog::warn("ignoring invalid watchdog settings in WATCHDOG_USEC/WATCHDOG_PID: {}", std::strerror(-r));
}

void ServiceNotifier::send(const std::string& message) const {
  if (!enabled_) return;
  const int r = sd_notify(0, message.c_str());
  if (r < 0) spdlog::warn("sd_notify(\"{}\") failed: {}", message, std::strerror(-r));
}

void ServiceNotifier::ready(const std::string& status) const { send("READY=1\nSTATUS=" + status); }
void ServiceNotifier::reloading(const std::string& status) const { send("RELOADING=1\nSTATUS=" + status); }
void ServiceNotifier::stopping(const std::string& status) const { send("STOPPING=1\nSTATUS=" + status); }
void ServiceNotifier::watchdog() const { send("WATCHDOG=1"); }
void ServiceNotifier::status(const std::string& status) const { send("STATUS=" + status); }

}  // namespace torsion::daemon::app
