// SPDX-License-Identifier: Apache-2.0
#include "simulator/can_output.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <system_error>

namespace torsion::plugins::simulator {
namespace {

using source::CounterSet;
using Clock = std::chrono::steady_clock;

std::size_t round_up_pow2(std::size_t n) {
  std::size_t p = 2;
  while (p < n) p <<= 1;
  return p;
}

std::int64_t now_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

std::chrono::milliseconds to_ms(double ms) {
  return std::chrono::milliseconds(static_cast<std::int64_t>(std::llround(ms)));
}

}  // namespace

CanOutput::CanOutput(const CanOutputOptions& options, CounterSet& counters, const source::HostContext& host,
                     bool block_when_full)
    : opt_(options),
      counters_(counters),
      host_(host),
      block_(block_when_full),
      queue_(round_up_pow2(options.queue_frames), io::OverrunPolicy::drop_newest) {
  tick_map_ = opt_.find(0);
  ias_map_ = opt_.find(1);
  if (ias_map_ != nullptr) ias_.emplace(*ias_map_);
  if (!opt_.interface.empty()) {
    try {
      can_ = socketcan::make_can_sink(opt_.interface, opt_.any_fd(), to_ms(opt_.busy_timeout_ms));
    } catch (const std::exception& e) {
      throw source::IoError("simulator: cannot open CAN interface '" + opt_.interface +
                            "' (options can/interface) for the CAN output: " + e.what());
    }
  }
  if (!opt_.log.empty()) {
    log_file_.open(opt_.log, std::ios::out | std::ios::trunc);
    if (!log_file_) throw source::IoError("simulator: cannot write the CAN log '" + opt_.log + "' (options can/log)");
    // The log names the interface, or (log only) the source, as candump names its interface.
    const std::string name = !opt_.interface.empty() ? opt_.interface : host_.source_name();
    log_ = socketcan::make_log_sink(log_file_, name.empty() ? std::string("sim") : name);
  }
  sent_ = counters_.add("can_frames_sent", CounterSet::Kind::info);
  flushes_ = counters_.add("can_batch_flushes", CounterSet::Kind::info);
  overrun_ = counters_.add("can_queue_overrun", CounterSet::Kind::error);
  busy_ = counters_.add("can_bus_busy", CounterSet::Kind::error);
  down_ = counters_.add("can_interface_down", CounterSet::Kind::error);
  send_error_ = counters_.add("can_send_error", CounterSet::Kind::error);
  discarded_ = counters_.add("can_discarded_at_stop", CounterSet::Kind::info);
}

CanOutput::~CanOutput() { stop(); }

void CanOutput::start() {
  if (sender_.joinable()) return;
  finish_.store(false);
  sender_ = std::thread([this] { run_sender(); });
}

void CanOutput::stop() noexcept {
  if (!sender_.joinable()) return;
  flush_all(never_stop_);
  drain_deadline_ns_.store(now_ns() + 500'000'000, std::memory_order_relaxed);
  finish_.store(true, std::memory_order_release);
  sender_.join();
}

void CanOutput::enqueue(const io::CanFrame& f, const std::atomic<bool>& stop) noexcept {
  if (block_) {
    while (queue_.size_approx() >= queue_.capacity() && !stop.load(std::memory_order_relaxed))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (queue_.push(f) == io::PushResult::dropped) counters_.bump(overrun_);
}

// After a push: an emitted frame may have been closed before the new sample, which then starts the
// next batch — assume it does (a flush of an empty batch is a no-op).
void CanOutput::note_push(Batch& b, bool emitted, double t_s) noexcept {
  if (emitted || !b.open) {
    b.open = true;
    b.since_s = t_s;
  }
}

void CanOutput::push_edge(std::uint64_t edge_index, std::uint32_t ticks, std::uint32_t latch, bool first_edge,
                          double t_s, const std::atomic<bool>& stop) noexcept {
  if (tick_map_ == nullptr || first_edge) return;  // the first edge's count starts at the counter start
  if (!ticks_) ticks_.emplace(*tick_map_, 0, edge_index, latch - ticks);
  io::CanFrame f;
  const bool emitted = ticks_->push(ticks, f);
  if (emitted) enqueue(f, stop);
  note_push(tick_batch_, emitted, t_s);
}

void CanOutput::push_ias(std::uint64_t index, double speed_rad_s, double t_s, const std::atomic<bool>& stop) noexcept {
  if (!ias_) return;
  io::CanFrame f;
  const bool emitted = ias_->push(index, speed_rad_s, f);
  if (emitted) enqueue(f, stop);
  note_push(ias_batch_, emitted, t_s);
}

void CanOutput::end_chunk(double t_s, double chunk_period_s, const std::atomic<bool>& stop) noexcept {
  const double limit_s = opt_.batch_timeout_ms * 1e-3;
  io::CanFrame f;
  if (ticks_ && tick_batch_.open && t_s + chunk_period_s - tick_batch_.since_s > limit_s) {
    tick_batch_.open = false;
    if (ticks_->flush(f)) {
      enqueue(f, stop);
      counters_.bump(flushes_);
    }
  }
  if (ias_ && ias_batch_.open && t_s + chunk_period_s - ias_batch_.since_s > limit_s) {
    ias_batch_.open = false;
    if (ias_->flush(f)) {
      enqueue(f, stop);
      counters_.bump(flushes_);
    }
  }
}

void CanOutput::flush_all(const std::atomic<bool>& stop) noexcept {
  io::CanFrame f;
  if (ticks_ && ticks_->flush(f)) enqueue(f, stop);
  if (ias_ && ias_->flush(f)) enqueue(f, stop);
  tick_batch_.open = false;
  ias_batch_.open = false;
}

void CanOutput::run_sender() noexcept {
  io::CanFrame f;
  for (;;) {
    if (queue_.try_pop(f)) {
      send(f);
      if (finish_.load(std::memory_order_acquire) && now_ns() > drain_deadline_ns_.load(std::memory_order_relaxed)) {
        std::uint64_t n = 0;
        while (queue_.try_pop(f)) ++n;
        counters_.bump(discarded_, n);
        if (log_) log_file_.flush();
        return;
      }
      continue;
    }
    if (finish_.load(std::memory_order_acquire)) {
      if (!queue_.try_pop(f)) {  // the model thread is done: empty means drained
        if (log_) log_file_.flush();
        return;
      }
      send(f);
      continue;
    }
    if (log_) log_file_.flush();  // idle: let readers of the log see what was sent
    std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
}

void CanOutput::send(const io::CanFrame& f) noexcept {
  if (log_) {
    try {
      if (!log_->send(f)) counters_.bump(send_error_);
    } catch (...) {
      counters_.bump(send_error_);
    }
    if (!can_) {
      counters_.bump(sent_);
      return;
    }
  }
  std::size_t failure = send_error_;
  int err = 0;
  try {
    if (can_->send(f)) {
      counters_.bump(sent_);
      if (failing_) host_.log(TORSION_LOG_INFO, "simulator: CAN output on " + opt_.interface + " sends again");
      failing_ = false;
      return;
    }
    failure = busy_;
  } catch (const std::system_error& e) {
    err = e.code().value();
    if (err == ENETDOWN || err == ENODEV || err == ENXIO) failure = down_;
  } catch (...) {
  }
  counters_.bump(failure);
  if (failing_) return;
  failing_ = true;  // log once per episode (the error path may allocate; the counters never do)
  try {
    const std::string why = failure == busy_ ? "transmit queue full for " + std::to_string(opt_.busy_timeout_ms) + " ms"
                                             : std::system_category().message(err);
    host_.log(TORSION_LOG_WARN, "simulator: CAN output on " + opt_.interface + ": " + why +
                                    "; frames are dropped and counted until sending works again");
  } catch (...) {
  }
}

}  // namespace torsion::plugins::simulator
