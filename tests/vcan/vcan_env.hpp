// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers for the tests that need a (virtual) CAN interface. They run where the harness
// (tests/vcan/run-in-qemu.sh) created vcan0 and set TORSION_VCAN_IF: inside the QEMU guest, or
// natively in a private network namespace on a host with CAN. Elsewhere they skip with a reason.

#include <linux/can.h>

#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace torsion::testing {

// The interface to use, or nullopt with `why` set to the reason it cannot be used here.
std::optional<std::string> vcan_interface(std::string& why);

// Administrative up/down (SIOCSIFFLAGS); throws std::system_error on failure.
void set_link_up(const std::string& interface, bool up);
// Runs `ip ARGS` (busybox in the guest, iproute2 natively); returns its exit status.
int run_ip(const std::string& args);

// A raw CAN socket for sending test traffic (FD enabled).
class CanSender {
 public:
  explicit CanSender(const std::string& interface);
  ~CanSender();
  CanSender(const CanSender&) = delete;
  CanSender& operator=(const CanSender&) = delete;
  void send_classic(std::uint32_t id, std::span<const std::uint8_t> data);
  void send_fd(std::uint32_t id, std::span<const std::uint8_t> data, bool bit_rate_switch = true);
  void send_raw(const canfd_frame& frame, bool fd);  // e.g. error frames (CAN_ERR_FLAG)

 private:
  int fd_ = -1;
};

}  // namespace torsion::testing

// Skips the current test unless a vcan interface is available; binds `name` to it.
#define TORSION_REQUIRE_VCAN(name)                                  \
  std::string name;                                                 \
  {                                                                 \
    std::string why_;                                               \
    auto found_ = ::torsion::testing::vcan_interface(why_);         \
    if (!found_) GTEST_SKIP() << why_;                              \
    name = *found_;                                                 \
  }
