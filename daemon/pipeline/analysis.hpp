// SPDX-License-Identifier: Apache-2.0
#pragma once
// One analysis thread per channel ("ana/<channel>", daemon/app/threads.hpp): drains the channel's
// sample ring, turns encoder ticks into angle-domain IAS (eq. 40, encoder::IasFromTicks; losses
// become mark_gap() so the angle index stays true), cuts windows (io::WindowScheduler, gap policy
// from the config), runs the WindowAnalyzer and pushes an AnalysisRecord into the result ring, and
// a history row into the history writer's queue when there is one (docs/history.md).
// Hot path: no allocation, lock or log; every defect is counted.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <thread>
#include <vector>

#include "daemon/history/history_writer.hpp"
#include "daemon/pipeline/channel_link.hpp"
#include "daemon/pipeline/pipeline_config.hpp"
#include "daemon/pipeline/result_ring.hpp"
#include "daemon/pipeline/status.hpp"
#include "daemon/pipeline/window_analyzer.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "io/window_scheduler.hpp"

namespace torsion::daemon::pipeline {

class ChannelAnalysis {
 public:
  // `sample_rate_hz`: the source's nominal rate for IAS input (time-sampled); ignored for encoder
  // input (angle-sampled, R samples per revolution). `history`: where each window's row goes (null:
  // nowhere), pushed as channel `index`. Throws with the channel's pointer when the window or
  // encoder config cannot work.
  ChannelAnalysis(std::size_t index, const ChannelSpec& spec, const std::string& source_name, ChannelLink& link,
                  ResultRing& results, const AnalyzerFactory& factory, double sample_rate_hz, const Timing& timing,
                  history::HistoryWriter* history = nullptr);
  ~ChannelAnalysis();
  ChannelAnalysis(const ChannelAnalysis&) = delete;
  ChannelAnalysis& operator=(const ChannelAnalysis&) = delete;

  void start();
  void request_stop() noexcept { stop_.store(true, std::memory_order_relaxed); }
  void join() noexcept;

  // One pass: pops up to a batch and processes it. Returns the number of samples popped.
  std::size_t step() noexcept;

  [[nodiscard]] ChannelStatus status() const;
  [[nodiscard]] std::uint64_t heartbeat() const noexcept { return heartbeat_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t windows() const noexcept { return windows_.load(std::memory_order_relaxed); }

 private:
  void process(const io::Sample& s, std::int64_t popped_steady_ns) noexcept;
  void to_ias(const io::Sample& s, std::int64_t popped_steady_ns) noexcept;
  void window_ready(std::int64_t popped_steady_ns) noexcept;
  void publish_scheduler_stats() noexcept;
  [[nodiscard]] std::chrono::microseconds idle_wait() const noexcept;

  std::size_t index_;
  std::string name_;
  std::string source_name_;
  const ChannelSpec& spec_;
  ChannelLink& link_;
  ResultRing& results_;
  history::HistoryWriter* history_;
  Timing timing_;
  ChannelInput input_;
  double sample_rate_hz_ = 0.0;
  double samples_per_rev_ = 0.0;

  std::optional<encoder::IasFromTicks> ias_;
  bool have_index_ = false;
  std::uint64_t last_index_ = 0;

  std::optional<io::WindowScheduler> scheduler_;
  std::unique_ptr<WindowAnalyzer> analyzer_;
  std::vector<io::Sample> batch_;
  AnalysisRecord record_{};

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> heartbeat_{0};
  // Published by the analysis thread (single writer), read by status().
  std::atomic<std::uint64_t> windows_{0};
  std::atomic<std::uint64_t> windows_skipped_{0};
  std::atomic<std::uint64_t> windows_flagged_{0};
  std::atomic<std::uint64_t> gaps_{0};
  std::atomic<std::uint64_t> lost_samples_{0};
  std::atomic<std::uint64_t> bad_samples_{0};
  std::atomic<std::uint64_t> unsized_gaps_{0};
  std::atomic<std::uint64_t> result_drops_{0};
  std::atomic<std::uint64_t> alarms_{0};
  std::atomic<std::uint64_t> missing_edges_{0};
  std::atomic<std::uint64_t> extra_edges_{0};
  std::atomic<std::uint64_t> outliers_{0};
  std::atomic<double> latency_last_ms_{0.0};
  std::atomic<double> latency_max_ms_{0.0};
  std::atomic<double> latency_sum_ms_{0.0};
  std::atomic<diag::DiagnosisState> health_{diag::DiagnosisState::unknown};
  std::atomic<diag::AlarmLevel> level_{diag::AlarmLevel::cleared};
  std::atomic<int> band_{0};  // index of the last window's speed band, -1 out of band
  std::atomic<std::uint64_t> out_of_band_{0};
  std::atomic<std::int64_t> last_window_steady_ns_{0};
};

}  // namespace torsion::daemon::pipeline
