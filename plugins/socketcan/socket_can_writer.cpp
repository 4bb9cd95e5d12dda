// SPDX-License-Identifier: Apache-2.0
#include "socketcan/socket_can_writer.hpp"

#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace torsion::plugins::socketcan {
namespace {
[[noreturn]] void throw_errno(int err, const std::string& what) {
  throw std::system_error(err, std::generic_category(), what);
}
}  // namespace

SocketCanWriter::SocketCanWriter(const std::string& interface, bool fd) : interface_(interface) {
  if (interface.empty() || interface.size() >= IFNAMSIZ) {
    throw std::invalid_argument("socketcan: bad interface name '" + interface + "'");
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) throw_errno(errno, "socket(PF_CAN, SOCK_RAW, CAN_RAW) (does this kernel have CAN?)");
  try {
    if (fd) {
      const int one = 1;
      if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof one) != 0) {
        throw_errno(errno, "CAN_RAW_FD_FRAMES");
      }
      if (!interface_supports_fd()) {
        throw std::system_error(EINVAL, std::generic_category(),
                                interface + " is not CAN FD capable (MTU is not 72); set it with 'ip link set " +
                                    interface + " mtu 72' or send classic frames");
      }
    }
    // We never read: receive nothing, so the socket queue cannot fill up.
    if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, nullptr, 0) != 0) throw_errno(errno, "CAN_RAW_FILTER");
    const unsigned index = ::if_nametoindex(interface.c_str());
    if (index == 0) throw_errno(errno, "no CAN interface '" + interface + "'");
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(index);
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
      throw_errno(errno, "bind to " + interface);
    }
  } catch (...) {
    ::close(fd_);
    throw;
  }
}

SocketCanWriter::~SocketCanWriter() {
  if (fd_ >= 0) ::close(fd_);
}

bool SocketCanWriter::interface_supports_fd() const {
  ifreq req{};
  std::memcpy(req.ifr_name, interface_.c_str(), interface_.size());
  if (::ioctl(fd_, SIOCGIFMTU, &req) != 0) throw_errno(errno, "SIOCGIFMTU " + interface_);
  return req.ifr_mtu == static_cast<int>(CANFD_MTU);
}

bool SocketCanWriter::write(const canfd_frame& frame, bool is_fd, std::chrono::milliseconds busy_timeout) {
  const std::size_t size = is_fd ? CANFD_MTU : CAN_MTU;
  const auto deadline = std::chrono::steady_clock::now() + busy_timeout;
  for (;;) {
    const ssize_t n = ::send(fd_, &frame, size, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(size)) {
      ++sent_;
      return true;
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) continue;
    if (err != ENOBUFS && err != EAGAIN) throw_errno(err, "write to " + interface_);
    // Transmit queue full: the bus is the bottleneck. Wait for room (poll wakes when the socket's
    // send buffer drains; the queue itself gives no wake-up, hence the short period).
    ++busy_waits_;
    if (std::chrono::steady_clock::now() >= deadline) {
      ++dropped_;
      return false;
    }
    pollfd p{fd_, POLLOUT, 0};
    (void)::poll(&p, 1, 1);
  }
}

}  // namespace torsion::plugins::socketcan
