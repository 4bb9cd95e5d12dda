// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/parts.hpp"

#include <chrono>

#include <spdlog/spdlog.h>

#ifndef TORSIOND_HAVE_PIPELINE
#define TORSIOND_HAVE_PIPELINE 0
#endif
#ifndef TORSIOND_HAVE_PUBLISHER
#define TORSIOND_HAVE_PUBLISHER 0
#endif

#if TORSIOND_HAVE_PIPELINE
#include "daemon/pipeline/pipeline.hpp"
#endif
#if TORSIOND_HAVE_PUBLISHER
#include "daemon/dds/publisher.hpp"
#endif

namespace torsion::daemon::app {

struct Parts::Impl {
#if TORSIOND_HAVE_PIPELINE
  std::unique_ptr<pipeline::Pipeline> pipeline;
#endif
#if TORSIOND_HAVE_PUBLISHER
  std::unique_ptr<dds::Publisher> publisher;
#endif
};

Parts::Parts([[maybe_unused]] const DaemonConfig& cfg) : impl_(std::make_unique<Impl>()) {
#if TORSIOND_HAVE_PIPELINE
  impl_->pipeline = std::make_unique<pipeline::Pipeline>(cfg);
#endif
#if TORSIOND_HAVE_PUBLISHER
  impl_->publisher = std::make_unique<dds::Publisher>(
      cfg.dds, std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(cfg.status_period_s)));
#endif
}

Parts::~Parts() { stop(); }

void Parts::start() {
  if (running_) return;
#if TORSIOND_HAVE_PIPELINE
  impl_->pipeline->start();
#endif
  running_ = true;  // from here stop() undoes what started
#if TORSIOND_HAVE_PUBLISHER
  impl_->publisher->start(*impl_->pipeline);
#endif
}

void Parts::stop() noexcept {
  if (!running_) return;
  running_ = false;
#if TORSIOND_HAVE_PIPELINE
  impl_->pipeline->stop();
#endif
#if TORSIOND_HAVE_PUBLISHER
  impl_->publisher->stop();
#endif
}

std::optional<std::uint64_t> Parts::progress() const noexcept {
#if TORSIOND_HAVE_PIPELINE
  return impl_->pipeline->progress();
#else
  return std::nullopt;
#endif
}

std::string Parts::status_line() const {
  std::string line;
#if TORSIOND_HAVE_PIPELINE
  const pipeline::StatusSnapshot snapshot = impl_->pipeline->status();
  line += snapshot.summary();
  if (!line.empty() && line.back() != ' ') line += ' ';
  line += "progress " + std::to_string(snapshot.progress) + ", drops " + std::to_string(snapshot.total_drops());
#else
  line += "no pipeline";
#endif
#if TORSIOND_HAVE_PUBLISHER
  line += ", published " + std::to_string(impl_->publisher->published()) + ", publish errors " +
          std::to_string(impl_->publisher->errors());
#endif
  return line;
}

std::string Parts::describe_build() {
#if TORSIOND_HAVE_PIPELINE && TORSIOND_HAVE_PUBLISHER
  return "pipeline and DDS publisher";
#elif TORSIOND_HAVE_PIPELINE
  return "pipeline only (no DDS publisher in this build: results are not published)";
#else
  return "no parts (neither pipeline nor DDS publisher in this build): the daemon runs its lifecycle only";
#endif
}

}  // namespace torsion::daemon::app
