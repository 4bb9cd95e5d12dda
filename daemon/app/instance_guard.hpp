// SPDX-License-Identifier: Apache-2.0
#pragma once
// One torsiond per DDS identity on a host. Two daemons started on the same config publish the
// same Status and indicator keys (node, channel) in the same domain and partition, and
// subscribers see their samples interleaved with no warning (issue 13). So the daemon holds, for
// its life, a listening Unix socket in the abstract namespace named after its identity
// (domain, partition, node): a second daemon cannot bind the same name, asks the holder for its
// pid (SO_PEERCRED) and refuses to start. The kernel releases the name when the process dies, so
// a crash leaves nothing stale behind. The abstract namespace is per network namespace: daemons in
// separate namespaces (tests, containers) do not see each other, as their DDS traffic does not.
// Not covered: the same node name on two hosts (a DDS-level check would be needed for that).

#include <cstdint>
#include <stdexcept>
#include <string>

namespace torsion::daemon::app {

class InstanceGuard {
 public:
  InstanceGuard() = default;
  // Claims the identity; throws std::runtime_error naming the other daemon when it is taken.
  InstanceGuard(std::uint32_t domain_id, const std::string& partition, const std::string& node);
  ~InstanceGuard();
  InstanceGuard(InstanceGuard&& other) noexcept;
  InstanceGuard& operator=(InstanceGuard&& other) noexcept;
  InstanceGuard(const InstanceGuard&) = delete;
  InstanceGuard& operator=(const InstanceGuard&) = delete;

  [[nodiscard]] bool held() const noexcept { return fd_ >= 0; }

 private:
  int fd_ = -1;
};

}  // namespace torsion::daemon::app
