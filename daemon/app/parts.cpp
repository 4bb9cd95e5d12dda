// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/parts.hpp"

#include <chrono>

#include "daemon/app/drop_watch.hpp"
#include "daemon/dds/publisher.hpp"
#include "daemon/pipeline/pipeline.hpp"

namespace torsion::daemon::app {

// Declaration order is construction order (pipeline first) and reverse destruction order.
struct Parts::Impl {
  explicit Impl(const DaemonConfig& cfg)
      : pipeline(cfg),
        publisher(cfg.dds, std::chrono::duration_cast<std::chrono::nanoseconds>(
                               std::chrono::duration<double>(cfg.status_period_s))) {}
  pipeline::Pipeline pipeline;
  dds::Publisher publisher;
  DropWatch drops{std::chrono::seconds(10)};  // at most one warning per source/channel per 10 s
};

Parts::Parts(const DaemonConfig& cfg) : impl_(std::make_unique<Impl>(cfg)) {}

Parts::~Parts() { stop(); }

void Parts::start() {
  if (running_) return;
  impl_->pipeline.start();
  running_ = true;  // from here stop() undoes what started
  impl_->publisher.start(impl_->pipeline);
}

void Parts::stop() noexcept {
  if (!running_) return;
  running_ = false;
  impl_->pipeline.stop();
  impl_->publisher.stop();
}

std::uint64_t Parts::progress() const noexcept { return impl_->pipeline.progress(); }
std::chrono::nanoseconds Parts::longest_plugin_call() const noexcept { return impl_->pipeline.longest_plugin_call(); }

std::string Parts::status_line() const {
  const pipeline::StatusSnapshot snapshot = impl_->pipeline.status();
  std::string line = snapshot.summary();
  if (!line.empty() && line.back() != ' ') line += ' ';
  line += "progress " + std::to_string(snapshot.progress) + ", drops " + std::to_string(snapshot.total_drops());
  line += ", published " + std::to_string(impl_->publisher.published()) + ", publish errors " +
          std::to_string(impl_->publisher.errors());
  return line;
}

std::vector<std::string> Parts::drop_warnings() {
  return impl_->drops.update(impl_->pipeline.status(), std::chrono::steady_clock::now());
}

}  // namespace torsion::daemon::app
