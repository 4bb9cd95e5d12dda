// SPDX-License-Identifier: Apache-2.0
// A well-behaved test source: a ramp on N channels, paced to the wall clock (rate_hz) or as fast as
// the host reads (rate_hz = 0), optionally finite (total), optionally throwing from read() after
// `throw_after_reads` calls (to test that a failing source is contained), optionally losing
// `lose_count` edges at the end of every `lose_every` (sequence jumps, as after a lost frame).
#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "source/plugin.hpp"

namespace {

using Clock = std::chrono::steady_clock;

class TestGood final : public torsion::source::Source {
 public:
  TestGood(torsion::config::ObjectReader& r, const torsion::source::HostContext& /*host*/) {
    r.optional("rate_hz", rate_hz_, torsion::config::Range::non_negative());
    std::size_t channels = 1;
    r.optional("channels", channels, torsion::config::Range::closed(1, 8));
    r.optional("total", total_, torsion::config::Range::non_negative());
    r.optional("throw_after_reads", throw_after_reads_, torsion::config::Range::non_negative());
    r.optional("ias", ias_);
    r.optional("lose_every", lose_every_, torsion::config::Range::non_negative());
    r.optional("lose_count", lose_count_, torsion::config::Range::non_negative());
    if (lose_every_ > 0 && lose_count_ >= lose_every_) r.report("lose_count", "must be less than lose_every");
    r.finish();
    for (std::size_t i = 0; i < channels; ++i) {
      torsion::source::ChannelInfo c;
      c.name = "ch" + std::to_string(i);
      c.kind = ias_ ? TORSION_CHANNEL_IAS : TORSION_CHANNEL_ENCODER_LATCH;
      c.nominal_rate_hz = rate_hz_;
      c.counter_clock_hz = ias_ ? 0.0 : 80e6;
      c.lines_per_rev = ias_ ? 0 : 5000;
      channels_.push_back(c);
    }
    gap_counter_ = counters_.add("test_gap", torsion::source::CounterSet::Kind::loss);
    reads_counter_ = counters_.add("test_reads", torsion::source::CounterSet::Kind::info);
  }
  const std::vector<torsion::source::ChannelInfo>& channels() const noexcept override { return channels_; }
  void start() override { t0_ = Clock::now(); }
  torsion::source::ReadStatus read(std::span<torsion_sample> out, std::size_t& count,
                                   std::chrono::milliseconds timeout) override {
    if (throw_after_reads_ > 0 && ++reads_ > throw_after_reads_) throw std::runtime_error("test_good: injected failure");
    counters_.bump(reads_counter_);
    const std::uint64_t per_ch = channels_.size();
    std::uint64_t due = total_ > 0 ? total_ * per_ch : ~std::uint64_t{0};
    if (rate_hz_ > 0) {
      auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0_).count(); };
      auto pace_due = [&] { return static_cast<std::uint64_t>(elapsed() * rate_hz_) * per_ch; };
      const auto deadline = Clock::now() + timeout;
      while (pace_due() <= emitted_ && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::microseconds(200));
      due = std::min(due, pace_due());
    }
    count = 0;
    while (count < out.size() && emitted_ < due) {
      const std::uint64_t ch = emitted_ % per_ch;
      const std::uint64_t seq = emitted_ / per_ch;
      if (lose_every_ > 0 && seq % lose_every_ >= lose_every_ - lose_count_) {
        ++emitted_;  // lost upstream: the sequence jumps
        continue;
      }
      // ticks: a counter value advancing 16000 counts per edge (80 MHz / (5000 x 1 rev/s))
      const double v = ias_ ? 27.6 : static_cast<double>(static_cast<std::uint32_t>(seq * 16000U));
      out[count++] = torsion_sample{seq * 100'000ULL, seq, v, static_cast<std::uint32_t>(ch), 0U};
      ++emitted_;
    }
    if (total_ > 0 && emitted_ >= total_ * per_ch) return torsion::source::ReadStatus::end_of_stream;
    return count > 0 ? torsion::source::ReadStatus::ok : torsion::source::ReadStatus::timeout;
  }
  void stop() override {}
  void fill_stats(torsion_source_stats& out) const noexcept override { counters_.fill(out); }

 private:
  double rate_hz_ = 0.0;
  std::uint64_t total_ = 0;
  std::uint64_t throw_after_reads_ = 0;
  std::uint64_t reads_ = 0;
  bool ias_ = false;
  std::uint64_t lose_every_ = 0;
  std::uint64_t lose_count_ = 0;
  std::uint64_t emitted_ = 0;
  Clock::time_point t0_;
  std::vector<torsion::source::ChannelInfo> channels_;
  torsion::source::CounterSet counters_;
  std::size_t gap_counter_ = 0;
  std::size_t reads_counter_ = 0;
};

}  // namespace

TORSION_SOURCE_PLUGIN(TestGood, "test_good", "1.0", "test: ramp source")
