// SPDX-License-Identifier: Apache-2.0
#include "vcan_env.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <system_error>

namespace torsion::testing {

std::optional<std::string> vcan_interface(std::string& why) {
  const char* name = std::getenv("TORSION_VCAN_IF");
  if (name == nullptr || *name == '\0') {
    why = "needs a vcan interface: this test runs inside QEMU through the ctest tests vcan.qemu.* "
          "(or natively on a host with CAN); TORSION_VCAN_IF is not set here";
    return std::nullopt;
  }
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) {
    why = std::string("TORSION_VCAN_IF is set but PF_CAN sockets fail (") + std::strerror(errno) +
          "): this kernel has no CAN";
    return std::nullopt;
  }
  ::close(s);
  if (::if_nametoindex(name) == 0) {
    why = std::string("TORSION_VCAN_IF=") + name + " does not exist";
    return std::nullopt;
  }
  return std::string(name);
}

void set_link_up(const std::string& interface, bool up) {
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s < 0) throw std::system_error(errno, std::generic_category(), "socket(PF_CAN)");
  ifreq req{};
  std::strncpy(req.ifr_name, interface.c_str(), IFNAMSIZ - 1);
  int rc = ::ioctl(s, SIOCGIFFLAGS, &req);
  if (rc == 0) {
    if (up) req.ifr_flags = static_cast<short>(req.ifr_flags | IFF_UP);
    else req.ifr_flags = static_cast<short>(req.ifr_flags & ~IFF_UP);
    rc = ::ioctl(s, SIOCSIFFLAGS, &req);
  }
  const int err = errno;
  ::close(s);
  if (rc != 0) throw std::system_error(err, std::generic_category(), "SIOCSIFFLAGS " + interface);
}

int run_ip(const std::string& args) {
  const std::string cmd = "ip " + args;
  return std::system(cmd.c_str());
}

CanSender::CanSender(const std::string& interface) {
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "socket(PF_CAN)");
  const int one = 1;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) != 0) {
    throw std::system_error(errno, std::generic_category(), "CAN_RAW_FD_FRAMES");
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex(interface.c_str()));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    throw std::system_error(errno, std::generic_category(), "bind " + interface);
  }
}

CanSender::~CanSender() {
  if (fd_ >= 0) ::close(fd_);
}

void CanSender::send_classic(std::uint32_t id, std::span<const std::uint8_t> data) {
  if (data.size() > CAN_MAX_DLEN) throw std::invalid_argument("classic payload > 8 bytes");
  canfd_frame f{};
  f.can_id = id > CAN_SFF_MASK ? (id | CAN_EFF_FLAG) : id;
  f.len = static_cast<std::uint8_t>(data.size());
  std::memcpy(f.data, data.data(), data.size());
  send_raw(f, false);
}

void CanSender::send_fd(std::uint32_t id, std::span<const std::uint8_t> data, bool bit_rate_switch) {
  if (data.size() > CANFD_MAX_DLEN) throw std::invalid_argument("FD payload > 64 bytes");
  canfd_frame f{};
  f.can_id = id > CAN_SFF_MASK ? (id | CAN_EFF_FLAG) : id;
  f.len = static_cast<std::uint8_t>(data.size());
  f.flags = bit_rate_switch ? CANFD_BRS : 0;
  std::memcpy(f.data, data.data(), data.size());
  send_raw(f, true);
}

void CanSender::send_raw(const canfd_frame& frame, bool fd) {
  const std::size_t size = fd ? CANFD_MTU : CAN_MTU;
  for (int attempt = 0;; ++attempt) {
    const auto n = ::write(fd_, &frame, size);
    if (n == static_cast<ssize_t>(size)) return;
    // vcan has no queue limit worth speaking of, but a real bus can push back: retry briefly.
    if (n < 0 && errno == ENOBUFS && attempt < 1000) {
      ::usleep(100);
      continue;
    }
    throw std::system_error(errno, std::generic_category(), "write CAN frame");
  }
}

}  // namespace torsion::testing
