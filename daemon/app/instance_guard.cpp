// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/instance_guard.hpp"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <sstream>
#include <utility>

namespace torsion::daemon::app {
namespace {

// FNV-1a, 64 bit: the same on every build, so daemons of different versions still see each other.
std::uint64_t fnv1a(const std::string& s) noexcept {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3ull;
  return h;
}

// "\0torsiond/<domain>/<hash of partition and node>": fits sun_path whatever the names' lengths.
sockaddr_un address_of(std::uint32_t domain_id, const std::string& partition, const std::string& node,
                       socklen_t& len) {
  std::ostringstream name;
  name << "torsiond/" << domain_id << '/' << std::hex << fnv1a(partition + '\0' + node);
  const std::string text = name.str();
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  std::memcpy(a.sun_path + 1, text.data(), text.size());  // sun_path[0] = 0: the abstract namespace
  len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + text.size());
  return a;
}

// The pid listening on the name, or 0 when it cannot be told.
pid_t holder_pid(const sockaddr_un& a, socklen_t len) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return 0;
  pid_t pid = 0;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&a), len) == 0) {
    ucred cred{};
    socklen_t n = sizeof cred;
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &cred, &n) == 0) pid = cred.pid;
  }
  ::close(fd);
  return pid;
}

}  // namespace

InstanceGuard::InstanceGuard(std::uint32_t domain_id, const std::string& partition, const std::string& node) {
  socklen_t len = 0;
  const sockaddr_un a = address_of(domain_id, partition, node, len);
  fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("instance check: socket: ") + std::strerror(errno));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), len) == 0 && ::listen(fd_, 4) == 0) return;
  const int err = errno;
  ::close(fd_);
  fd_ = -1;
  if (err != EADDRINUSE) throw std::runtime_error(std::string("instance check: bind: ") + std::strerror(err));
  const pid_t pid = holder_pid(a, len);
  throw std::runtime_error("another torsiond" + (pid > 0 ? " (pid " + std::to_string(pid) + ")" : std::string()) +
                           " already publishes node '" + node + "' in DDS domain " + std::to_string(domain_id) +
                           ", partition '" + partition +
                           "' on this host; two daemons on one identity interleave their Status and indicator "
                           "samples under the same keys. Stop it, or give this one another dds.node");
}

InstanceGuard::~InstanceGuard() {
  if (fd_ >= 0) ::close(fd_);
}

InstanceGuard::InstanceGuard(InstanceGuard&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}

InstanceGuard& InstanceGuard::operator=(InstanceGuard&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}

}  // namespace torsion::daemon::app
