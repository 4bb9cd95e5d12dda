// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/publisher.hpp"

#include <pthread.h>

#include <stdexcept>

namespace torsion::daemon::dds {
namespace {

// The result ring has no wake-up: poll it. 1 ms bounds the added latency (target: p99 <= 20 ms
// from the window's last sample to a subscriber) at ~1000 cheap wake-ups per second.
constexpr auto kIdlePoll = std::chrono::milliseconds(1);
// Records written per pass before the status clock is looked at again.
constexpr int kBatch = 64;

}  // namespace

Publisher::Publisher(const DdsConfig& config, std::chrono::nanoseconds status_period)
    : config_(config),
      status_period_(status_period),
      node_(node_name(config)),
      domain_(config),
      participant_(domain_),
      indicators_topic_(make_topic<FaultIndicators>(participant_, config_)),
      spectra_topic_(make_topic<OrderSpectrum>(participant_, config_)),
      status_topic_(make_topic<Status>(participant_, config_)),
      alarms_topic_(make_topic<Alarm>(participant_, config_)),
      publisher_(make_publisher(participant_, config_.partition)),
      indicators_(publisher_.handle(), indicators_topic_, topic_qos(TopicKind::kIndicators, config_)),
      spectra_(publisher_.handle(), spectra_topic_, topic_qos(TopicKind::kSpectra, config_)),
      status_(publisher_.handle(), status_topic_, topic_qos(TopicKind::kStatus, config_)),
      alarms_(publisher_.handle(), alarms_topic_, topic_qos(TopicKind::kAlarms, config_)) {
  if (status_period_ <= std::chrono::nanoseconds::zero()) {
    throw std::invalid_argument("dds::Publisher: status period must be > 0");
  }
}

Publisher::~Publisher() { stop(); }

void Publisher::start(ResultSource& source) {
  if (thread_.joinable()) throw std::logic_error("dds::Publisher::start called twice");
  stop_.store(false);
  thread_ = std::thread([this, &source] { run(source); });
}

void Publisher::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
}

void Publisher::count(bool ok) noexcept {
  (ok ? published_ : errors_).fetch_add(1, std::memory_order_relaxed);
}

void Publisher::publish(const pipeline::AnalysisRecord& record) noexcept {
  const dds_time_t source_time = record.analyzed_ns > 0 ? record.analyzed_ns : dds_time();
  to_fault_indicators(record, indicator_sample_, families_);
  count(indicators_.write(&indicator_sample_, source_time));
  if (config_.publish_spectra) {
    for (auto kind : {torsion_topics_SPECTRUM_RAW_IAS, torsion_topics_SPECTRUM_ENVELOPE}) {
      if (to_order_spectrum(record, kind, spectrum_sample_)) count(spectra_.write(&spectrum_sample_, source_time));
    }
  }
  if (to_alarm(record, alarm_sample_)) count(alarms_.write(&alarm_sample_, source_time));
}

void Publisher::publish_status(const pipeline::StatusSnapshot& snapshot) noexcept {
  const PublisherCounters counters{published(), errors()};
  to_status(snapshot, node_, counters, status_buffers_, status_sample_);
  count(status_.write(&status_sample_));
}

void Publisher::status_now(ResultSource& source) noexcept {
  try {
    publish_status(source.status());
  } catch (...) {  // status() allocates; a failure must not end publishing
    count(false);
  }
}

void Publisher::run(ResultSource& source) noexcept {
  (void)pthread_setname_np(pthread_self(), "dds-pub");
  pipeline::AnalysisRecord* record = nullptr;
  // AnalysisRecord is large (spectra inline): keep one on the heap, allocated once.
  std::unique_ptr<pipeline::AnalysisRecord> storage;
  try {
    storage = std::make_unique<pipeline::AnalysisRecord>();
  } catch (...) {
    count(false);
    return;
  }
  record = storage.get();
  auto next_status = std::chrono::steady_clock::now();
  while (true) {
    const bool stopping = stop_.load(std::memory_order_acquire);
    int n = 0;
    while ((n < kBatch || stopping) && source.pop(*record)) {
      publish(*record);
      ++n;
    }
    const auto now = std::chrono::steady_clock::now();
    if (stopping) {
      status_now(source);  // the final counters
      return;
    }
    if (now >= next_status) {
      status_now(source);
      next_status = now + status_period_;
    }
    if (n == 0) std::this_thread::sleep_for(kIdlePoll);
  }
}

}  // namespace torsion::daemon::dds
