// SPDX-License-Identifier: Apache-2.0
#pragma once
// Sustained data loss, made visible in the log. Status reports every drop counter, but an
// operator watching the journal saw "torsiond ready" and then nothing while millions of samples
// were dropped (issue 13: speed_factor 1000). DropWatch compares successive status snapshots and
// returns one warning per source or channel whose drop counters grew, at most once per `period`
// for each, with the counts by reason, the total since start and the input rate.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "daemon/pipeline/status.hpp"

namespace torsion::daemon::app {

class DropWatch {
 public:
  explicit DropWatch(std::chrono::nanoseconds period) : period_(period) {}

  // Warning lines for what dropped since the last line about the same source or channel.
  [[nodiscard]] std::vector<std::string> update(const pipeline::StatusSnapshot& s, std::chrono::steady_clock::time_point now);

 private:
  struct Seen {
    std::map<std::string, std::uint64_t> reported;  // per reason, at the last warning
    std::chrono::steady_clock::time_point last_warning{};
    bool warned = false;
  };
  std::string check(const std::string& what, const std::vector<pipeline::DropCount>& drops, double rate_hz,
                    std::chrono::steady_clock::time_point now);

  std::chrono::nanoseconds period_;
  std::map<std::string, Seen> seen_;
};

}  // namespace torsion::daemon::app
