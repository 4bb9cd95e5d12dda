// SPDX-License-Identifier: Apache-2.0
// A source whose constructor throws: create() must return E_INTERNAL with the message, not crash.
#include <stdexcept>

#include "source/plugin.hpp"

namespace {
class TestThrow final : public torsion::source::Source {
 public:
  TestThrow(torsion::config::ObjectReader& /*r*/, const torsion::source::HostContext& /*host*/) {
    throw std::runtime_error("test_throw: constructor always throws");
  }
  const std::vector<torsion::source::ChannelInfo>& channels() const noexcept override { return channels_; }
  void start() override {}
  torsion::source::ReadStatus read(std::span<torsion_sample>, std::size_t& count, std::chrono::milliseconds) override {
    count = 0;
    return torsion::source::ReadStatus::timeout;
  }
  void stop() override {}
  void fill_stats(torsion_source_stats&) const noexcept override {}

 private:
  std::vector<torsion::source::ChannelInfo> channels_;
};
}  // namespace

TORSION_SOURCE_PLUGIN(TestThrow, "test_throw", "1.0", "test: throws in create")
