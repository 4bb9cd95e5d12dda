// SPDX-License-Identifier: Apache-2.0
#pragma once
// Where encoded frames go (torsion-canplay, the simulator source's CAN output): a SocketCAN
// interface, or a candump -L style log (one line per frame: "(sec.usec) IF ID#DATA", FD frames
// "ID##<flags>DATA") for hosts without CAN and for tests. `canplayer` from can-utils can replay
// such a log onto a bus.

#include <chrono>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <string_view>

#include "io/can_codec.hpp"

namespace torsion::plugins::socketcan {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  // false: the frame could not be sent (the bus stayed busy); counted by the caller.
  virtual bool send(const io::CanFrame& frame) = 0;
  [[nodiscard]] virtual std::uint64_t busy_waits() const noexcept { return 0; }
};

// Throws std::system_error / std::invalid_argument when the interface cannot be used. send() waits
// up to `busy_timeout` while the transmit queue is full (then returns false) and throws
// std::system_error for other socket errors (e.g. ENETDOWN: the interface is down).
std::unique_ptr<FrameSink> make_can_sink(const std::string& interface, bool fd,
                                         std::chrono::milliseconds busy_timeout = std::chrono::milliseconds{1000});
// Writes to `out` (which must outlive the sink), naming the interface `interface` in each line.
std::unique_ptr<FrameSink> make_log_sink(std::ostream& out, const std::string& interface);

// One candump -L line (no newline) for `frame` at `time_ns` (CLOCK_REALTIME).
std::string candump_line(const io::CanFrame& frame, const std::string& interface, std::int64_t time_ns);
// The inverse (also accepts candump -L output of can-utils). false for a malformed line.
bool parse_candump_line(std::string_view line, io::CanFrame& out);

}  // namespace torsion::plugins::socketcan
