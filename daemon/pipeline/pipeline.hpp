// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsiond's acquisition and analysis, wired:
//
//   plugin read() ──acq/<source>──► SpscRing<io::Sample> per channel ──ana/<channel>──► IasFromTicks
//   ──► WindowScheduler ──► diag::Chain ──► diag::HealthMonitor ──► ResultRing ──► (dds-pub)
//                                                                   └─► history queue ──► history.sqlite
//
// Threads (daemon/app/threads.hpp): one acquisition thread per source, one analysis thread per
// channel. Only the rings cross threads; status() reads atomics. docs/architecture.md has the
// whole picture (memory ownership, failure containment, shutdown order).
//
// Construction does everything that can fail: loads every plugin, validates its options, checks
// each channel against what its source declares, builds every chain (FFT plans, buffers). Option
// and channel problems are thrown together as one config::ConfigError. A plugin that cannot be
// *loaded or created* for any other reason (missing file, ABI mismatch, exception in create, device
// error) does not stop the daemon: it is logged, its source and channels report state `failed`,
// and every other source and channel runs. The same holds for the trend history
// (docs/history.md): a database that cannot be opened is logged and the channels run without it.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "daemon/history/history_writer.hpp"
#include "daemon/pipeline/pipeline_config.hpp"
#include "daemon/pipeline/result_ring.hpp"
#include "daemon/pipeline/status.hpp"
#include "daemon/pipeline/window_analyzer.hpp"

namespace torsion::daemon::pipeline {

class Acquisition;
class ChannelAnalysis;
struct ChannelLink;

class Pipeline {
 public:
  // The daemon's document (from_daemon_config + the product's analyzer).
  explicit Pipeline(const app::DaemonConfig& cfg);
  // Tests and benchmarks: a typed config and, optionally, a stand-in for the chain.
  explicit Pipeline(PipelineConfig cfg, AnalyzerFactory factory = &make_diag_analyzer);
  ~Pipeline();  // stop()
  Pipeline(const Pipeline&) = delete;
  Pipeline& operator=(const Pipeline&) = delete;

  // Starts the analysis threads, then the acquisition threads. Call once.
  void start();
  // Stops acquisition (plugins stopped, threads joined or — if wedged in a plugin call — abandoned
  // after Timing::stop_grace), then analysis. Idempotent. Records already in the result ring stay.
  void stop() noexcept;

  // Advances while every analysis thread cycles (each loops at least every 50 ms, data or
  // not), so a wedged analysis thread stops it; a silent source does not (it shows as stalled in
  // status()). With no channels: the acquisition threads' loop count.
  [[nodiscard]] std::uint64_t progress() const noexcept;
  // The longest plugin read() now in progress over all sources (0 when none is inside one): a
  // source thread wedged in its plugin, which progress() does not see while analysis cycles.
  [[nodiscard]] std::chrono::nanoseconds longest_plugin_call() const noexcept;

  // Single consumer: the publisher.
  [[nodiscard]] ResultRing& results() noexcept { return *results_; }

  [[nodiscard]] StatusSnapshot status() const;
  [[nodiscard]] const PipelineConfig& config() const noexcept { return cfg_; }

 private:
  void open_history() noexcept;

  PipelineConfig cfg_;
  std::unique_ptr<ResultRing> results_;
  std::unique_ptr<history::HistoryWriter> history_;  // null: no state_dir, disabled, or failed to open
  // Shared with the acquisition threads: one abandoned in a plugin call keeps its links alive.
  std::vector<std::shared_ptr<ChannelLink>> links_;
  std::vector<std::unique_ptr<Acquisition>> sources_;
  std::vector<std::unique_ptr<ChannelAnalysis>> channels_;
  std::int64_t started_steady_ns_ = 0;
  bool started_ = false;
  bool stopped_ = false;
};

}  // namespace torsion::daemon::pipeline
