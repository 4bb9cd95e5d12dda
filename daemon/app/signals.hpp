// SPDX-License-Identifier: Apache-2.0
#pragma once
// SIGTERM, SIGINT and SIGHUP delivered through a signalfd, read by the main loop: no code runs in
// a signal handler. The constructor blocks those signals in the calling thread, so it must run
// before any other thread starts (threads inherit the mask and never see them). SIGPIPE is
// ignored: a closed socket is an error return, not a death.

#include <optional>

namespace torsion::daemon::app {

class SignalChannel {
 public:
  SignalChannel();
  ~SignalChannel();
  SignalChannel(const SignalChannel&) = delete;
  SignalChannel& operator=(const SignalChannel&) = delete;

  [[nodiscard]] int fd() const noexcept { return fd_; }
  // The next pending signal number, or nullopt when none is pending (non-blocking).
  std::optional<int> next();

 private:
  int fd_ = -1;
};

}  // namespace torsion::daemon::app
