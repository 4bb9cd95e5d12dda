// SPDX-License-Identifier: Apache-2.0
#pragma once
// The publishing thread ("dds-pub", daemon/app/threads.hpp): drains the pipeline's result ring and
// writes torsion/indicators, torsion/spectra and torsion/alarms for every record, and
// torsion/status every status period. No DDS call ever happens on an analysis thread.
//
// Construction creates the domain (loopback profile unless the config names another), the
// participant, the topics and the writers, and throws DdsError / std::runtime_error with context
// when any of it fails. After start(), failures are counted (published(), errors()) and appear
// in the Status sample; the thread never throws.
//
// Stopping: stop() lets the thread drain what is left in the source (the pipeline is stopped
// first, so the last windows are not lost), publishes a final Status and joins. Idempotent.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>

#include "daemon/dds/dds_config.hpp"
#include "daemon/dds/entity.hpp"
#include "daemon/dds/mapping.hpp"

namespace torsion::daemon::dds {

// What the publisher drains: the pipeline (see start(Pipeline&)) or a stand-in in tests.
// pop() is called only from the publisher thread; status() from it once per status period.
class ResultSource {
 public:
  virtual ~ResultSource() = default;
  [[nodiscard]] virtual bool pop(pipeline::AnalysisRecord& out) noexcept = 0;
  [[nodiscard]] virtual pipeline::StatusSnapshot status() const = 0;
};

class Publisher {
 public:
  explicit Publisher(const DdsConfig& config,
                     std::chrono::nanoseconds status_period = std::chrono::seconds(1));
  ~Publisher();
  Publisher(const Publisher&) = delete;
  Publisher& operator=(const Publisher&) = delete;

  // Starts the thread draining the pipeline's result ring (its single consumer). Call once.
  // A template so that this header needs no pipeline.hpp and the calls into the pipeline are
  // compiled (and linked) where the daemon wires both: P is pipeline::Pipeline, which has
  // `ResultRing& results()` (try_pop) and `StatusSnapshot status() const`.
  template <class P>
    requires(!std::is_base_of_v<ResultSource, P>)
  void start(P& pipeline);
  // The same over any source; `source` must outlive stop().
  void start(ResultSource& source);
  void stop() noexcept;

  // Samples written (all topics) / failed writes and Status snapshots that threw, since start.
  [[nodiscard]] std::uint64_t published() const noexcept { return published_.load(std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t errors() const noexcept { return errors_.load(std::memory_order_relaxed); }
  // The domain the publisher created; other participants of this process join it through this.
  [[nodiscard]] const Domain& domain() const noexcept { return domain_; }
  // Matched subscribers of torsion/indicators (e.g. to wait for a dashboard in a test).
  [[nodiscard]] std::uint32_t indicator_subscribers() const noexcept { return indicators_.matched(); }

  // Writes one record's samples from the calling thread (the thread does this; exposed for
  // benchmarks). Not thread-safe against the running thread.
  void publish(const pipeline::AnalysisRecord& record) noexcept;
  void publish_status(const pipeline::StatusSnapshot& snapshot) noexcept;

 private:
  void run(ResultSource& source) noexcept;
  void count(bool ok) noexcept;
  void status_now(ResultSource& source) noexcept;

  DdsConfig config_;
  std::chrono::nanoseconds status_period_;
  std::string node_;
  Domain domain_;
  Participant participant_;
  Topic indicators_topic_;
  Topic spectra_topic_;
  Topic status_topic_;
  Topic alarms_topic_;
  Entity publisher_;
  Writer indicators_;
  Writer spectra_;
  Writer status_;
  Writer alarms_;

  // Sample storage reused for every write (no allocation per window).
  FaultIndicators indicator_sample_{};
  FamilyBuffer families_{};
  OrderSpectrum spectrum_sample_{};
  Alarm alarm_sample_{};
  Status status_sample_{};
  StatusBuffers status_buffers_;

  std::unique_ptr<ResultSource> owned_source_;  // the pipeline adapter, when started on one
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> published_{0};
  std::atomic<std::uint64_t> errors_{0};
  std::thread thread_;
};

template <class P>
  requires(!std::is_base_of_v<ResultSource, P>)
void Publisher::start(P& pipeline) {
  class PipelineSource final : public ResultSource {
   public:
    explicit PipelineSource(P& p) : pipeline_(p) {}
    bool pop(pipeline::AnalysisRecord& out) noexcept override { return pipeline_.results().try_pop(out); }
    pipeline::StatusSnapshot status() const override { return pipeline_.status(); }

   private:
    P& pipeline_;
  };
  owned_source_ = std::make_unique<PipelineSource>(pipeline);
  start(*owned_source_);
}

}  // namespace torsion::daemon::dds
