// SPDX-License-Identifier: Apache-2.0
#pragma once
// One acquisition thread per source ("acq/<source>", daemon/app/threads.hpp): calls the plugin's
// read() in a loop and routes each sample to its channel's SPSC ring.
//
// Containment: every plugin failure stays inside this object. read() errors are counted and logged
// (once per transition, never per sample); E_IO stops the plugin and restarts it with exponential
// backoff; E_INTERNAL / E_STATE end the source (state failed). No data for Timing::stall_after makes
// the source and its channels "stalled" until data flows again. A read() that never returns is seen
// by status() (the call's start time is published) and, at stop(), the thread is abandoned after
// Timing::stop_grace instead of blocking the daemon's shutdown.
// Hot path (the read loop): no allocation, no lock, no log; counters are single-writer atomics.

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "daemon/pipeline/channel_link.hpp"
#include "daemon/pipeline/pipeline_config.hpp"
#include "daemon/pipeline/plugin_loader.hpp"
#include "daemon/pipeline/status.hpp"

namespace torsion::daemon::pipeline {

class Acquisition {
 public:
  // `instance` may be null: the source failed to load; `load_error` says why (state failed).
  // routes[i] is the link of plugin channel i, or null when no configured channel reads it. The
  // thread holds them shared: abandoned in a plugin call, it may still write to them when the call
  // returns, after the Pipeline is gone.
  Acquisition(const SourceSpec& spec, std::shared_ptr<SourceInstance> instance, std::string load_error,
              std::vector<std::shared_ptr<ChannelLink>> routes, const Timing& timing);
  ~Acquisition();
  Acquisition(const Acquisition&) = delete;
  Acquisition& operator=(const Acquisition&) = delete;

  void start();                 // spawns the thread (no-op for a failed source)
  void request_stop() noexcept; // asks the loop to end; returns at once
  void join() noexcept;         // waits up to stop_grace, then abandons a wedged thread

  [[nodiscard]] SourceStatus status() const;
  [[nodiscard]] std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_relaxed); }
  [[nodiscard]] RunState state() const noexcept;
  // How long the plugin's read() now in progress has lasted; 0 when the thread is not inside one.
  // read() waits at most Timing::read_timeout_ms, so anything much longer is a wedged call.
  [[nodiscard]] std::int64_t in_call_for_ns() const noexcept;

 struct Shared;  // state the thread owns; outlives this object if the thread is abandoned

 private:

  std::shared_ptr<Shared> shared_;
  std::thread thread_;
  std::atomic<std::uint64_t>& heartbeat_;
};

}  // namespace torsion::daemon::pipeline
