// SPDX-License-Identifier: Apache-2.0
// The simulator source: the virtual gearbox (model::GearboxSimulator) and a virtual encoder +
// counter card (encoder::VirtualEncoder) in the plugin's own thread, delivering what a counter
// card would: one latched 32-bit counter value per encoder edge (channel 0, "carrier_edges"), and
// optionally the model's IAS (channel 1, "carrier_ias"). See simulator_options.hpp for the options.
//
// Threads: the generator thread (started by start(), joined by stop()) produces into a bounded
// SPSC queue; read() (the host's acquisition thread) drains it. Realtime mode paces the generator
// to the wall clock (sample time / speed_factor) and drops — counted as "queue_overrun" — when the
// host does not keep up; free-running mode blocks the generator instead and never drops.
//
// With a "can" option the same stream also goes out as CAN frames (can_output.hpp, its own sender
// thread); with "deliver": false it goes out only there and read() delivers nothing.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "encoder/virtual_encoder.hpp"
#include "simulator/can_output.hpp"
#include "io/spsc_ring.hpp"
#include "model/gearbox_simulator.hpp"
#include "simulator/simulator_options.hpp"
#include "source/plugin.hpp"

namespace torsion::plugins::simulator {
namespace {

using Clock = std::chrono::steady_clock;
using source::CounterSet;

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}

class SimulatorSource final : public source::Source {
 public:
  SimulatorSource(config::ObjectReader& r, const source::HostContext& host) : host_(host) {
    parse_simulator_options(r, opt_);
    if (!r.problems().empty()) return;  // the wrapper reports them
    model::GearboxConfig g;
    try {
      g = resolve_gearbox(opt_, host.data_dir());
    } catch (const config::ConfigError& e) {
      for (const auto& p : e.problems()) r.report("gearbox", config::describe(e.source(), p));
      return;
    }
    if (!check_faults(opt_, g, r)) return;
    deliver_ = !opt_.can.enabled || opt_.can.deliver;
    sim_ = std::make_unique<model::GearboxSimulator>(g, opt_.seed);
    encoder_ = std::make_unique<encoder::VirtualEncoder>(opt_.encoder, opt_.initial_counter);
    queue_ = std::make_unique<io::SpscRing<torsion_sample>>(round_up_pow2(opt_.buffer_samples), io::OverrunPolicy::drop_newest);
    const double k = opt_.speed_factor;
    const torsion_clock clock = opt_.mode == Mode::realtime ? TORSION_CLOCK_MONOTONIC : TORSION_CLOCK_SOURCE;
    const double carrier_hz = sim_->frequencies().carrier_hz;
    source::ChannelInfo edges;
    edges.name = "carrier_edges";
    edges.kind = TORSION_CHANNEL_ENCODER_LATCH;
    edges.clock = clock;
    edges.nominal_rate_hz = carrier_hz * k * opt_.encoder.lines_per_rev;
    edges.counter_clock_hz = opt_.encoder.counter_clock_hz;
    edges.lines_per_rev = opt_.encoder.lines_per_rev;
    channels_.push_back(edges);
    if (opt_.emit_ias) {
      source::ChannelInfo ias;
      ias.name = "carrier_ias";
      ias.kind = TORSION_CHANNEL_IAS;
      ias.clock = clock;
      ias.nominal_rate_hz = sim_->sample_rate_hz() * k;
      channels_.push_back(ias);
    }
    overrun_ = counters_.add("queue_overrun", CounterSet::Kind::loss);
    model_samples_ = counters_.add("model_samples", CounterSet::Kind::info);
    nonfinite_ = counters_.add("model_nonfinite", CounterSet::Kind::error);
    late_ = counters_.add("realtime_late", CounterSet::Kind::info);
    generated_ = counters_.add("samples_generated", CounterSet::Kind::info);
    discarded_ = counters_.add("discarded_at_stop", CounterSet::Kind::info);
    if (opt_.can.enabled) can_ = std::make_unique<CanOutput>(opt_.can, counters_, host_, opt_.mode == Mode::free_running);
    if (opt_.loop_s > 0) precompute_loop();
    host_.log(TORSION_LOG_INFO, "simulator: faults: " + model::describe_faults(sim_->faults()) + ", carrier " +
                                    std::to_string(carrier_hz * k) + " Hz, " + std::to_string(edges.nominal_rate_hz) +
                                    " edges/s, " + (opt_.mode == Mode::realtime ? "realtime" : "free running") +
                                    can_description());
  }

  ~SimulatorSource() override { stop(); }

  const std::vector<source::ChannelInfo>& channels() const noexcept override { return channels_; }

  void start() override {
    stop_.store(false);
    if (can_) can_->start();
    thread_ = std::thread([this] { generate(); });
  }

  source::ReadStatus read(std::span<torsion_sample> out, std::size_t& count, std::chrono::milliseconds timeout) override {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      count = queue_->pop_n(out);
      if (count > 0 || Clock::now() >= deadline) break;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    return count > 0 ? source::ReadStatus::ok : source::ReadStatus::timeout;
  }

  void stop() override {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
    if (can_) can_->stop();  // after the model thread: sends its partial frames
    // What the host never read: counted, so generated = read + queue_overrun + discarded_at_stop.
    torsion_sample sink{};
    std::uint64_t n = 0;
    while (queue_ && queue_->try_pop(sink)) ++n;
    counters_.bump(discarded_, n);
  }

  void fill_stats(torsion_source_stats& out) const noexcept override { counters_.fill(out); }

 private:
  std::string can_description() const {
    if (!opt_.can.enabled) return "";
    std::string d = ", CAN output on " + (opt_.can.interface.empty() ? "log " + opt_.can.log : opt_.can.interface);
    return d + (opt_.can.deliver ? " (samples also delivered)" : " only (no samples delivered to the host: status reads stalled)");
  }

  void precompute_loop() {
    const auto n = static_cast<std::size_t>(std::ceil(opt_.loop_s * sim_->sample_rate_hz()));
    loop_.resize(std::max<std::size_t>(n, 2));
    sim_->produce(loop_);
    loop_angle_step_ = loop_.back().angle_rad - loop_.front().angle_rad +
                       loop_.back().speed_rad_s / sim_->sample_rate_hz();
    loop_time_step_ = static_cast<double>(loop_.size()) / sim_->sample_rate_hz();
  }

  // Next chunk of carrier samples (live model, or the precomputed loop with angle continued).
  void next_chunk(std::span<model::CarrierSample> chunk) noexcept {
    if (loop_.empty()) {
      sim_->produce(chunk);
      return;
    }
    for (auto& s : chunk) {
      s = loop_[loop_pos_];
      s.t_s += loop_time_step_ * static_cast<double>(loop_round_);
      s.angle_rad += loop_angle_step_ * static_cast<double>(loop_round_);
      if (++loop_pos_ == loop_.size()) {
        loop_pos_ = 0;
        ++loop_round_;
      }
    }
  }

  // Blocks (free-running) or drops (realtime) when the queue is full.
  void emit(const torsion_sample& s) noexcept {
    if (!deliver_) return;
    if (opt_.mode == Mode::free_running) {
      while (queue_->size_approx() >= queue_->capacity() && !stop_.load(std::memory_order_relaxed))
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    counters_.bump(generated_);
    if (queue_->push(s) == io::PushResult::dropped) counters_.bump(overrun_);
  }

  // Model samples per step of the generator. Realtime mode hands samples over when their time has
  // come, one chunk at a time, so the chunk is what a window's last sample waits before the host
  // sees it: about 1 ms of stream (a counter card's DMA block), not the 12.8 ms of 256 samples.
  // Free-running mode has no clock to follow and takes the larger chunk.
  std::size_t chunk_samples() const noexcept {
    constexpr std::size_t kMaxChunk = 256;
    if (opt_.mode == Mode::free_running) return kMaxChunk;
    const double per_ms = sim_->sample_rate_hz() * opt_.speed_factor * 1e-3;
    return std::clamp<std::size_t>(static_cast<std::size_t>(std::llround(per_ms)), 8, kMaxChunk);
  }

  void generate() noexcept {
    std::vector<model::CarrierSample> chunk(chunk_samples());  // before the loop: no allocation inside it
    const std::size_t chunk_len = chunk.size();
    const double k = opt_.speed_factor;
    const auto wall0 = Clock::now();
    const std::int64_t mono0 = std::chrono::duration_cast<std::chrono::nanoseconds>(wall0.time_since_epoch()).count();
    std::uint64_t ias_seq = 0;
    std::uint64_t nonfinite_seen = 0;
    double t_first = -1.0;
    const double chunk_period_s = static_cast<double>(chunk_len) / (sim_->sample_rate_hz() * k);
    std::size_t torque_step = 0;
    while (!stop_.load(std::memory_order_relaxed)) {
      // The drive's torque steps fall on chunk boundaries (at most 256 samples, ~13 ms late).
      const auto& steps = opt_.torque_schedule;
      for (; torque_step < steps.size() && steps[torque_step].at_s <= sim_->time_s(); ++torque_step)
        if (steps[torque_step].at_s > 0) sim_->set_input_torque(steps[torque_step].input_torque_n_m);
      next_chunk(chunk);
      counters_.bump(model_samples_, chunk_len);
      if (t_first < 0) t_first = chunk.front().t_s;
      const double chunk_end_s = (chunk.back().t_s - t_first) / k;  // wall seconds since start
      if (opt_.mode == Mode::realtime) {
        const auto due = wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(chunk_end_s));
        const auto now = Clock::now();
        if (due > now) std::this_thread::sleep_until(due);
        else if (now - due > std::chrono::milliseconds(100)) counters_.bump(late_);
      }
      for (const auto& c : chunk) {
        const double t = (c.t_s - t_first) / k;  // time-compressed
        const std::int64_t ts_ns = static_cast<std::int64_t>(std::llround(t * 1e9));
        const std::uint64_t stamp = static_cast<std::uint64_t>(opt_.mode == Mode::realtime ? mono0 + ts_ns : ts_ns);
        encoder_->push(encoder::CarrierState{t, c.angle_rad, c.speed_rad_s * k}, [&](const encoder::EncoderEdge& e) {
          const std::int64_t edge_ns = static_cast<std::int64_t>(std::llround(e.t_s * 1e9));
          const auto edge_stamp = static_cast<std::uint64_t>(opt_.mode == Mode::realtime ? mono0 + edge_ns : edge_ns);
          emit(torsion_sample{edge_stamp, e.edge_index, static_cast<double>(e.latch), 0U, TORSION_SAMPLE_SYNTHETIC});
          if (can_) can_->push_edge(e.edge_index, e.ticks, e.latch, e.first_edge, e.t_s, stop_);
        });
        if (opt_.emit_ias) {
          emit(torsion_sample{stamp, ias_seq, c.speed_rad_s * k, 1U, TORSION_SAMPLE_SYNTHETIC});
          if (can_) can_->push_ias(ias_seq, c.speed_rad_s * k, t, stop_);
          ++ias_seq;
        }
      }
      if (can_) can_->end_chunk((chunk.back().t_s - t_first) / k, chunk_period_s, stop_);
      const std::uint64_t nf = sim_->stats().nonfinite_events;
      if (nf != nonfinite_seen) {
        counters_.bump(nonfinite_, nf - nonfinite_seen);
        nonfinite_seen = nf;
      }
    }
  }

  source::HostContext host_;
  SimulatorOptions opt_;
  std::unique_ptr<model::GearboxSimulator> sim_;
  std::unique_ptr<encoder::VirtualEncoder> encoder_;
  std::unique_ptr<io::SpscRing<torsion_sample>> queue_;
  bool deliver_ = true;
  std::vector<source::ChannelInfo> channels_;
  std::vector<model::CarrierSample> loop_;
  std::size_t loop_pos_ = 0;
  std::uint64_t loop_round_ = 0;
  double loop_angle_step_ = 0.0;
  double loop_time_step_ = 0.0;
  CounterSet counters_;
  std::unique_ptr<CanOutput> can_;  // after counters_: it bumps them until destroyed
  std::size_t overrun_ = 0, model_samples_ = 0, nonfinite_ = 0, late_ = 0, generated_ = 0, discarded_ = 0;
  std::thread thread_;
  std::atomic<bool> stop_{false};
};

}  // namespace
}  // namespace torsion::plugins::simulator

TORSION_SOURCE_PLUGIN(torsion::plugins::simulator::SimulatorSource, "simulator", "0.1.0",
                      "virtual planetary gearbox + encoder + counter card (Xue et al. 2019)")
