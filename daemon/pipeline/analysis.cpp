// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/analysis.hpp"

#include <pthread.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>

#include "daemon/pipeline/clock.hpp"

namespace torsion::daemon::pipeline {
namespace {

void bump(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) noexcept {
  c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
}

void name_thread(const std::string& channel) noexcept {
  std::string n = "ana/" + channel;  // daemon/app/threads.hpp
  if (n.size() > 15) n.resize(15);
  pthread_setname_np(pthread_self(), n.c_str());
}

}  // namespace

ChannelAnalysis::ChannelAnalysis(std::size_t index, const ChannelSpec& spec, const std::string& source_name,
                                 ChannelLink& link, ResultRing& results, const AnalyzerFactory& factory,
                                 double sample_rate_hz, const Timing& timing, history::HistoryWriter* history)
    : index_(index), name_(spec.name), source_name_(source_name), spec_(spec), link_(link), results_(results),
      history_(history), timing_(timing), input_(spec.input) {
  const std::string where = spec.pointer + " (channel '" + spec.name + "')";
  try {
    if (input_ == ChannelInput::encoder_ticks) {
      ias_.emplace(spec.encoder);
      samples_per_rev_ = spec.encoder.lines_per_rev;
    } else {
      sample_rate_hz_ = sample_rate_hz;
    }
    scheduler_.emplace(spec.window, samples_per_rev_);
    scheduler_->set_stagger(static_cast<std::size_t>(
        std::llround(std::clamp(spec.window_phase, 0.0, 1.0) * static_cast<double>(scheduler_->hop_samples()))));
  } catch (const std::exception& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  AnalyzerSetup setup;
  setup.spec = &spec_;
  setup.window_samples = scheduler_->length_samples();
  setup.sample_rate_hz = sample_rate_hz_;
  setup.samples_per_rev = samples_per_rev_;
  try {
    analyzer_ = factory(setup);
  } catch (const std::exception& e) {
    throw std::invalid_argument(where + ": analysis chain: " + e.what());
  }
  if (!analyzer_) throw std::invalid_argument(where + ": no analyzer");
  batch_.resize(std::max<std::size_t>(timing.pop_batch, 1));
  std::strncpy(record_.channel_name.data(), name_.c_str(), kRecordNameLength);
  record_.channel_index = static_cast<std::uint32_t>(index_);
}

ChannelAnalysis::~ChannelAnalysis() {
  request_stop();
  join();
}

void ChannelAnalysis::start() {
  if (thread_.joinable()) return;
  stop_.store(false);
  running_.store(true);
  thread_ = std::thread([this] {
    name_thread(name_);
    while (!stop_.load(std::memory_order_relaxed)) {
      bump(heartbeat_);
      if (step() == 0) std::this_thread::sleep_for(idle_wait());
    }
    running_.store(false);
  });
}

// How long to sleep with the ring empty. Polling every idle_sleep (1 ms) costs a wake-up a
// millisecond per channel, which on 64 channels was most of a core: so while the next window is
// still far off, the thread sleeps for most of the time its samples need to arrive at the
// measured input rate (each wake-up then takes what came), capped at kMaxIdleWait so that a
// stop or a speed-up is seen soon, and polls again every idle_sleep over the last kPollAhead.
// An encoder channel's IAS samples come one per edge, as its input does.
std::chrono::microseconds ChannelAnalysis::idle_wait() const noexcept {
  constexpr double kPollAhead_s = 0.005;
  constexpr std::chrono::microseconds kMaxIdleWait{50'000};
  const double rate = link_.input_rate_hz.load(std::memory_order_relaxed);
  if (!(rate > 0.0)) return timing_.idle_sleep;
  const double due_s = static_cast<double>(scheduler_->samples_to_next_window()) / rate;
  const double wait_s = std::min(0.8 * due_s, due_s - kPollAhead_s);
  if (!(wait_s * 1e6 > static_cast<double>(timing_.idle_sleep.count()))) return timing_.idle_sleep;
  return std::min(kMaxIdleWait, std::chrono::microseconds(static_cast<std::int64_t>(wait_s * 1e6)));
}

void ChannelAnalysis::join() noexcept {
  if (thread_.joinable()) thread_.join();
}

std::size_t ChannelAnalysis::step() noexcept {
  const std::size_t n = link_.ring.pop_n(std::span<io::Sample>(batch_));
  if (n == 0) return 0;
  const std::int64_t t = steady_ns();
  for (std::size_t i = 0; i < n; ++i) process(batch_[i], t);
  publish_scheduler_stats();
  return n;
}

void ChannelAnalysis::process(const io::Sample& s, std::int64_t popped) noexcept {
  if (input_ == ChannelInput::encoder_ticks) {
    to_ias(s, popped);
    return;
  }
  if (scheduler_->push(s)) window_ready(popped);
}

// eq. 40 through IasFromTicks. A jump in the edge index means edges were lost upstream (CAN frame
// loss, ring eviction): mark_gap() advances the angle so windows stay aligned to the true angle
// (in the latch form the latch after the loss spans lost+1 lines: IasFromTicks counts it once, as
// time, and yields no sample). Disorder (a restarted source) restarts the latch reference.
void ChannelAnalysis::to_ias(const io::Sample& s, std::int64_t popped) noexcept {
  std::uint64_t lost = 0;
  if (have_index_ && s.index > last_index_ + 1) lost = s.index - last_index_ - 1;
  const bool disorder = have_index_ && s.index <= last_index_;
  have_index_ = true;
  last_index_ = s.index;
  // A plugin's value outside the counter's range must not reach an undefined conversion.
  const std::uint32_t raw = s.value >= 4294967295.0 ? 0xFFFFFFFFu
                            : s.value > 0.0        ? static_cast<std::uint32_t>(s.value)
                                                   : 0u;
  const std::uint32_t extra = s.flags & ~encoder::kIasGapBefore;
  if (lost > 0) ias_->mark_gap(lost);
  encoder::IasSample out;
  if (s.kind == io::SampleKind::latch) {
    if (disorder) ias_->restart_latch();
    if (!ias_->push_latch(raw, out, extra)) return;  // a reference, or the latch spanning a loss
  } else {
    out = ias_->push_ticks(raw, extra);
  }
  io::Sample w;
  w.index = out.angle_index;
  w.timestamp_ns = s.timestamp_ns;
  w.value = out.speed_rad_s;
  w.flags = out.flags;
  // The source said "loss before this sample" without saying how much: the angle is uncertain.
  if ((s.flags & io::kSampleGapBefore) != 0U && lost == 0) {
    w.flags |= io::kSampleInvalid;
    bump(unsized_gaps_);
  }
  w.channel = s.channel;
  w.kind = io::SampleKind::ias;
  if (scheduler_->push(w)) window_ready(popped);
}

void ChannelAnalysis::window_ready(std::int64_t popped) noexcept {
  const io::Window win = scheduler_->window();
  diag::WindowContext ctx;
  double sum = 0.0;
  for (const float v : win.values) sum += v;
  const double mean = win.values.empty() ? 0.0 : sum / static_cast<double>(win.values.size());
  ctx.sample_rate_hz = sample_rate_hz_;
  ctx.samples_per_rev = samples_per_rev_;
  ctx.speed_hz = mean / (2.0 * std::numbers::pi);
  if ((win.info.flags & (io::kWindowGap | io::kWindowDisorder)) != 0U) ctx.quality |= diag::quality::kGap;
  if ((win.info.flags & io::kWindowBadSample) != 0U) ctx.quality |= diag::quality::kEncoderErrors;

  AnalysisRecord& r = record_;
  r.window_index = win.info.sequence + 1;
  r.window_start_ns = win.info.first_timestamp_ns;
  r.window_end_ns = win.info.last_timestamp_ns;
  r.first_sample_index = win.info.first_index;
  r.last_sample_index = win.info.last_index;
  r.window_flags = win.info.flags;
  r.gap_samples = win.info.lost_samples;
  r.revolutions = win.info.revolutions;
  r.mean_speed_rad_s = mean;
  r.alarm = AlarmEvent{};
  analyzer_->analyze(win.values, ctx, r);
  r.analyzed_ns = realtime_ns();
  const std::int64_t done = steady_ns();
  r.latency_ms = static_cast<double>(done - popped) * 1e-6;
  if (r.alarm.present) {
    bump(alarms_);
    r.alarm.alarm_index = alarms_.load(std::memory_order_relaxed);
  }
  if (!results_.push(index_, r)) bump(result_drops_);
  if (history_ != nullptr) (void)history_->push(index_, history::make_history_row(r));  // a full queue counts it
  bump(windows_);
  health_.store(analyzer_->health(), std::memory_order_relaxed);
  level_.store(r.level, std::memory_order_relaxed);
  out_of_band_.store(r.out_of_band_windows, std::memory_order_relaxed);
  band_.store(r.band_index, std::memory_order_relaxed);
  latency_last_ms_.store(r.latency_ms, std::memory_order_relaxed);
  latency_sum_ms_.store(latency_sum_ms_.load(std::memory_order_relaxed) + r.latency_ms, std::memory_order_relaxed);
  if (r.latency_ms > latency_max_ms_.load(std::memory_order_relaxed))
    latency_max_ms_.store(r.latency_ms, std::memory_order_relaxed);
  last_window_steady_ns_.store(done, std::memory_order_relaxed);
}

void ChannelAnalysis::publish_scheduler_stats() noexcept {
  const io::WindowStats& w = scheduler_->stats();
  windows_skipped_.store(w.windows_skipped, std::memory_order_relaxed);
  windows_flagged_.store(w.windows_flagged, std::memory_order_relaxed);
  gaps_.store(w.gaps + w.disorders, std::memory_order_relaxed);
  lost_samples_.store(w.lost_samples, std::memory_order_relaxed);
  bad_samples_.store(w.bad_samples, std::memory_order_relaxed);
  if (ias_) {
    const encoder::IasStats& s = ias_->stats();
    missing_edges_.store(s.missing_edges, std::memory_order_relaxed);
    extra_edges_.store(s.extra_edges, std::memory_order_relaxed);
    outliers_.store(s.outliers, std::memory_order_relaxed);
  }
}

ChannelStatus ChannelAnalysis::status() const {
  ChannelStatus c;
  c.name = name_;
  c.source = source_name_;
  const io::RingStats rs = link_.ring.stats();
  const std::int64_t last = link_.last_data_ns.load(std::memory_order_relaxed);
  const std::int64_t now = steady_ns();
  const std::int64_t stall = std::chrono::duration_cast<std::chrono::nanoseconds>(timing_.stall_after).count();
  if (link_.source_failed.load(std::memory_order_relaxed)) c.state = RunState::failed;
  else if (!running_.load(std::memory_order_relaxed)) c.state = RunState::stopped;
  else if (last == 0) c.state = RunState::starting;
  else if (now - last > stall) c.state = RunState::stalled;
  else c.state = RunState::running;
  c.diagnosis = diag::to_string(health_.load(std::memory_order_relaxed));
  c.input_rate_hz = link_.input_rate_hz.load(std::memory_order_relaxed);
  c.ring_capacity = link_.ring.capacity();
  c.ring_fill = static_cast<double>(link_.ring.size_approx()) / static_cast<double>(link_.ring.capacity());
  c.samples = link_.samples_in.load(std::memory_order_relaxed);
  c.gaps = gaps_.load(std::memory_order_relaxed);
  c.lost_samples = lost_samples_.load(std::memory_order_relaxed);
  c.windows = windows_.load(std::memory_order_relaxed);
  c.windows_skipped = windows_skipped_.load(std::memory_order_relaxed);
  c.windows_flagged = windows_flagged_.load(std::memory_order_relaxed);
  c.alarms = alarms_.load(std::memory_order_relaxed);
  c.level = diag::to_string(level_.load(std::memory_order_relaxed));
  c.out_of_band_windows = out_of_band_.load(std::memory_order_relaxed);
  const int band = band_.load(std::memory_order_relaxed);
  const auto& bands = spec_.diagnosis.speed_bands;
  c.in_band = band >= 0;
  if (band >= 0 && static_cast<std::size_t>(band) < bands.size()) c.band = bands[static_cast<std::size_t>(band)].name;
  auto baseline = analyzer_->baseline_info();
  c.baseline = std::move(baseline.state);
  c.baseline_note = std::move(baseline.note);
  c.latency_last_ms = latency_last_ms_.load(std::memory_order_relaxed);
  c.latency_max_ms = latency_max_ms_.load(std::memory_order_relaxed);
  c.latency_mean_ms = c.windows > 0 ? latency_sum_ms_.load(std::memory_order_relaxed) / static_cast<double>(c.windows) : 0.0;
  c.drops = {
      {"ring_overrun_newest", rs.dropped_newest},
      {"ring_overrun_oldest", rs.dropped_oldest},
      {"result_ring_full", result_drops_.load(std::memory_order_relaxed)},
      {"sequence_gap", link_.sequence_lost.load(std::memory_order_relaxed)},
      {"unsized_gap", unsized_gaps_.load(std::memory_order_relaxed)},
      {"encoder_missing_edge", missing_edges_.load(std::memory_order_relaxed)},
      {"encoder_extra_edge", extra_edges_.load(std::memory_order_relaxed)},
      {"encoder_outlier", outliers_.load(std::memory_order_relaxed)},
  };
  if (history_ != nullptr) {
    c.drops.push_back({"history_queue_full", history_->dropped(index_)});
    c.drops.push_back({"history_write_failed", history_->failed(index_)});
  }
  return c;
}

}  // namespace torsion::daemon::pipeline
