// SPDX-License-Identifier: Apache-2.0
// Replay source: plays a recorded signal (WAV/CSV/MAT/raw float32, signal::read_signal) as one
// time-sampled channel ("signal", kind IAS: the value is delivered as recorded), in real time
// (paced by its sample rate) or as fast as the host reads, optionally looped.
//
// Options:
//   { "path": "rec.wav",         // required
//     "meta": "",                // sidecar JSON; "" = signal::default_sidecar_path(path) when it exists
//     "format": "auto",          // auto | wav | sndfile | csv | mat | raw | f32
//     "variable": "", "channel": 0, "column": 0,   // as torsion-analyze (signal::ReadOptions)
//     "sample_rate_hz": 0,       // > 0 overrides file and sidecar (signal::reconcile_sample_rate)
//     "replay": "realtime",      // realtime | fast
//     "loop": false,             // start again at the end (sequence and time continue)
//     "max_samples": 33554432 }  // a longer file is refused (see below); [1, 2^30]
// The whole file is read at create(); read() copies from memory (no allocation, no I/O). Because
// it is held whole, its length is bounded: a highly compressible FLAC of a few MB would otherwise
// expand to GB at start-up. The default 2^25 samples (128 MB; 11 min at 50 kHz) is checked against
// the file's header before anything is decoded.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"
#include "source/plugin.hpp"

namespace torsion::plugins::replay {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::size_t kDefaultMaxSamples = std::size_t{1} << 25;
enum class Replay { realtime, fast };

class ReplaySource final : public source::Source {
 public:
  ReplaySource(config::ObjectReader& r, const source::HostContext& /*host*/) {
    std::string path, meta, format = "auto";
    signal::ReadOptions ro;
    double rate_override = 0.0;
    r.required("path", path);
    r.optional("meta", meta);
    r.optional("format", format);
    r.optional("variable", ro.variable);
    r.optional("channel", ro.channel);
    r.optional("column", ro.column);
    r.optional("sample_rate_hz", rate_override, config::Range::non_negative());
    r.optional_enum("replay", replay_, {{"realtime", Replay::realtime}, {"fast", Replay::fast}});
    r.optional("loop", loop_);
    ro.max_samples = kDefaultMaxSamples;
    r.optional("max_samples", ro.max_samples, config::Range::closed(1, 1u << 30));
    r.finish();
    if (!r.problems().empty()) return;
    try {
      ro.format = signal::parse_format(format);
    } catch (const std::exception& e) {
      r.report("format", e.what());
      return;
    }
    double sidecar_hz = 0.0;
    std::error_code ec;
    if (meta.empty() && std::filesystem::exists(signal::default_sidecar_path(path), ec)) meta = signal::default_sidecar_path(path);
    if (!meta.empty()) {
      try {
        sidecar_hz = signal::load_signal_meta(meta).sample_rate_hz;
      } catch (const config::ConfigError& e) {
        for (const auto& p : e.problems()) r.report("meta", config::describe(e.source(), p));
        return;
      }
    }
    try {
      signal::Signal sig = signal::read_signal(path, ro);
      rate_hz_ = signal::reconcile_sample_rate(path, sig.sample_rate_hz, sidecar_hz, rate_override);
      samples_ = std::move(sig.samples);
    } catch (const std::exception& e) {
      r.report("path", e.what());
      return;
    }
    if (samples_.empty()) {
      r.report("path", "'" + path + "' holds no samples");
      return;
    }
    source::ChannelInfo c;
    c.name = "signal";
    c.kind = TORSION_CHANNEL_IAS;
    c.clock = TORSION_CLOCK_SOURCE;
    c.nominal_rate_hz = rate_hz_;
    channels_.push_back(c);
    loops_ = counters_.add("replay_loops", source::CounterSet::Kind::info);
  }

  const std::vector<source::ChannelInfo>& channels() const noexcept override { return channels_; }

  void start() override {
    t0_ = Clock::now();
    released_at_start_ = next_;
  }

  source::ReadStatus read(std::span<torsion_sample> out, std::size_t& count, std::chrono::milliseconds timeout) override {
    count = 0;
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      std::uint64_t limit = ~std::uint64_t{0};
      if (replay_ == Replay::realtime) {
        const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0_).count();
        limit = released_at_start_ + static_cast<std::uint64_t>(elapsed_s * rate_hz_) + 1;
      }
      while (count < out.size() && next_ < limit) {
        const std::size_t i = static_cast<std::size_t>(next_ % samples_.size());
        if (i == 0 && next_ > 0) {
          if (!loop_) return source::ReadStatus::end_of_stream;
          counters_.bump(loops_);
        }
        const auto ts = static_cast<std::uint64_t>(static_cast<double>(next_) / rate_hz_ * 1e9);
        out[count++] = torsion_sample{ts, next_, static_cast<double>(samples_[i]), 0U, 0U};
        ++next_;
      }
      if (!loop_ && next_ >= samples_.size()) return source::ReadStatus::end_of_stream;
      if (count > 0) return source::ReadStatus::ok;
      if (Clock::now() >= deadline) return source::ReadStatus::timeout;
      std::this_thread::sleep_for(std::chrono::microseconds(
          std::clamp<std::int64_t>(static_cast<std::int64_t>(1e6 / rate_hz_), 50, 2000)));
    }
  }

  void stop() override {}
  void fill_stats(torsion_source_stats& out) const noexcept override { counters_.fill(out); }

 private:
  std::vector<float> samples_;
  double rate_hz_ = 0.0;
  Replay replay_ = Replay::realtime;
  bool loop_ = false;
  std::uint64_t next_ = 0;
  std::uint64_t released_at_start_ = 0;
  Clock::time_point t0_;
  std::vector<source::ChannelInfo> channels_;
  source::CounterSet counters_;
  std::size_t loops_ = 0;
};

}  // namespace
}  // namespace torsion::plugins::replay

TORSION_SOURCE_PLUGIN(torsion::plugins::replay::ReplaySource, "replay", "0.1.0",
                      "recorded signal (WAV/CSV/MAT/raw + sidecar) replayed in real time or as fast as possible")
