// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's running parts — pipeline::Pipeline (sources, rings, windows, chains) and
// dds::Publisher (result ring → topics) — behind one start/stop interface for the lifecycle, which
// keeps their order right. The parts' headers (DDS, plugin ABI) stay out of this one.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

class Parts {
 public:
  // Constructs every part from `cfg` (plugins loaded, options validated, chains planned). Throws
  // config::ConfigError for problems in the config (e.g. plugin options), std::exception otherwise.
  explicit Parts(const DaemonConfig& cfg);
  ~Parts();  // stop()
  Parts(const Parts&) = delete;
  Parts& operator=(const Parts&) = delete;

  void start();          // pipeline first, then the publisher that drains it; throws on failure
  void stop() noexcept;  // pipeline first (no new results), then the publisher drains and stops

  // The pipeline's progress counter (pipeline::Pipeline::progress) for the stall watchdog.
  [[nodiscard]] std::uint64_t progress() const noexcept;
  // The longest source plugin call now in progress (pipeline::Pipeline::longest_plugin_call).
  [[nodiscard]] std::chrono::nanoseconds longest_plugin_call() const noexcept;
  // One line of counters for the periodic status log.
  [[nodiscard]] std::string status_line() const;
  // Sustained drops since the last call, as warning lines (drop_watch.hpp).
  [[nodiscard]] std::vector<std::string> drop_warnings();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  bool running_ = false;
};

}  // namespace torsion::daemon::app
