// SPDX-License-Identifier: Apache-2.0
// A source that starts fine and then never delivers: read() honours its timeout and returns TIMEOUT.
// With "hang_after_reads": N, the read() after N such calls never returns (a plugin wedged in a
// driver call), for the watchdog tests (tests/daemon/test_torsiond_watchdog.cpp).
// With stats_block_ms, its first stats() call made stats_block_after_ms or later after start()
// does not return for that long (a plugin wedged in a call, for the host to abandon).
#include <atomic>
#include <cstddef>
#include <thread>

#include "source/plugin.hpp"

namespace {
class TestStall final : public torsion::source::Source {
 public:
  TestStall(torsion::config::ObjectReader& r, const torsion::source::HostContext& /*host*/) {
    r.optional("hang_after_reads", hang_after_reads_, torsion::config::Range::non_negative());
    r.optional("stats_block_ms", stats_block_ms_, torsion::config::Range::non_negative());
    r.optional("stats_block_after_ms", stats_block_after_ms_, torsion::config::Range::non_negative());
    r.finish();
    torsion::source::ChannelInfo c;
    c.name = "silent";
    c.kind = TORSION_CHANNEL_IAS;
    c.nominal_rate_hz = 1000.0;
    channels_.push_back(c);
  }
  const std::vector<torsion::source::ChannelInfo>& channels() const noexcept override { return channels_; }
  void start() override { t0_ = std::chrono::steady_clock::now(); }
  torsion::source::ReadStatus read(std::span<torsion_sample>, std::size_t& count,
                                   std::chrono::milliseconds timeout) override {
    if (hang_after_reads_ > 0 && ++reads_ > hang_after_reads_)
      for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
    std::this_thread::sleep_for(timeout);
    count = 0;
    return torsion::source::ReadStatus::timeout;
  }
  void stop() override {}
  void fill_stats(torsion_source_stats&) const noexcept override {
    const std::chrono::duration<double, std::milli> since = std::chrono::steady_clock::now() - t0_;
    if (stats_block_ms_ > 0 && since.count() >= stats_block_after_ms_ && !blocked_.exchange(true))
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(stats_block_ms_));
  }

 private:
  double stats_block_ms_ = 0;
  double stats_block_after_ms_ = 0;
  std::chrono::steady_clock::time_point t0_{};
  mutable std::atomic<bool> blocked_{false};
  std::vector<torsion::source::ChannelInfo> channels_;
  std::size_t hang_after_reads_ = 0;
  std::size_t reads_ = 0;
};
}  // namespace

TORSION_SOURCE_PLUGIN(TestStall, "test_stall", "1.0", "test: never delivers (or hangs in read())")
