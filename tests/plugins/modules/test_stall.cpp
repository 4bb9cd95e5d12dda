// SPDX-License-Identifier: Apache-2.0
// A source that starts fine and then never delivers: read() honours its timeout and returns TIMEOUT.
#include <thread>

#include "source/plugin.hpp"

namespace {
class TestStall final : public torsion::source::Source {
 public:
  TestStall(torsion::config::ObjectReader& r, const torsion::source::HostContext& /*host*/) {
    r.finish();
    torsion::source::ChannelInfo c;
    c.name = "silent";
    c.kind = TORSION_CHANNEL_IAS;
    c.nominal_rate_hz = 1000.0;
    channels_.push_back(c);
  }
  const std::vector<torsion::source::ChannelInfo>& channels() const noexcept override { return channels_; }
  void start() override {}
  torsion::source::ReadStatus read(std::span<torsion_sample>, std::size_t& count,
                                   std::chrono::milliseconds timeout) override {
    std::this_thread::sleep_for(timeout);
    count = 0;
    return torsion::source::ReadStatus::timeout;
  }
  void stop() override {}
  void fill_stats(torsion_source_stats&) const noexcept override {}

 private:
  std::vector<torsion::source::ChannelInfo> channels_;
};
}  // namespace

TORSION_SOURCE_PLUGIN(TestStall, "test_stall", "1.0", "test: never delivers")
