// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/result_ring.hpp"

namespace torsion::daemon::pipeline {

ResultRing::ResultRing(std::size_t channels, std::size_t capacity_per_channel) {
  rings_.reserve(channels);
  for (std::size_t i = 0; i < channels; ++i)
    rings_.push_back(std::make_unique<io::SpscRing<AnalysisRecord>>(capacity_per_channel, io::OverrunPolicy::drop_newest));
}

bool ResultRing::push(std::size_t channel, const AnalysisRecord& record) noexcept {
  return rings_[channel]->push(record) != io::PushResult::dropped;
}

bool ResultRing::try_pop(AnalysisRecord& out) noexcept {
  for (std::size_t k = 0; k < rings_.size(); ++k) {
    const std::size_t c = (next_ + k) % rings_.size();
    if (rings_[c]->try_pop(out)) {
      next_ = (c + 1) % rings_.size();
      return true;
    }
  }
  return false;
}

std::uint64_t ResultRing::dropped(std::size_t channel) const noexcept {
  return rings_[channel]->stats().dropped_newest;
}

std::uint64_t ResultRing::pushed(std::size_t channel) const noexcept { return rings_[channel]->stats().pushed; }

std::size_t ResultRing::size_approx() const noexcept {
  std::size_t n = 0;
  for (const auto& r : rings_) n += r->size_approx();
  return n;
}

}  // namespace torsion::daemon::pipeline
