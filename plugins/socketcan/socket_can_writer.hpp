// SPDX-License-Identifier: Apache-2.0
#pragma once
// Sending side of SocketCAN, for torsion-canplay and the tests: one CAN_RAW socket bound to one
// interface, FD frames enabled on request. A full transmit queue (ENOBUFS: the bus is slower than
// the writer) is waited out, so "as fast as the bus allows" means exactly that.

#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <string>

namespace torsion::plugins::socketcan {

class SocketCanWriter {
 public:
  // Throws std::system_error (no PF_CAN, no such interface, no FD support when fd is requested).
  SocketCanWriter(const std::string& interface, bool fd);
  ~SocketCanWriter();
  SocketCanWriter(const SocketCanWriter&) = delete;
  SocketCanWriter& operator=(const SocketCanWriter&) = delete;

  // Writes one frame (CANFD_MTU bytes when is_fd, else CAN_MTU). Waits up to `busy_timeout` while
  // the queue is full. Throws std::system_error for anything else (interface down, no FD MTU).
  // Returns false when the queue stayed full for the whole timeout (frame not sent).
  bool write(const canfd_frame& frame, bool is_fd,
             std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{1000});

  [[nodiscard]] std::uint64_t frames_sent() const noexcept { return sent_; }
  [[nodiscard]] std::uint64_t busy_waits() const noexcept { return busy_waits_; }
  [[nodiscard]] std::uint64_t frames_dropped() const noexcept { return dropped_; }
  // The interface's MTU is CANFD_MTU (it can carry FD frames).
  [[nodiscard]] bool interface_supports_fd() const;

 private:
  std::string interface_;
  int fd_ = -1;
  std::uint64_t sent_ = 0;
  std::uint64_t busy_waits_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace torsion::plugins::socketcan
