// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/acquisition.hpp"

#include <pthread.h>

#include <algorithm>
#include <chrono>
#include <cstring>

#include <spdlog/spdlog.h>

#include "daemon/pipeline/clock.hpp"
#include "source/plugin.hpp"

namespace torsion::daemon::pipeline {

struct Acquisition::Shared {
  SourceSpec spec;
  Timing timing;
  std::shared_ptr<SourceInstance> inst;
  std::vector<std::shared_ptr<ChannelLink>> routes;  // owned with the Pipeline (see the constructor)
  std::vector<torsion_clock> clocks;

  std::atomic<bool> stop{false};
  std::atomic<bool> abandoned{false};
  std::atomic<bool> done{false};
  std::atomic<RunState> state{RunState::stopped};
  std::atomic<std::uint64_t> heartbeat{0};
  std::atomic<std::uint64_t> samples{0};
  std::atomic<std::uint64_t> unrouted{0};
  std::atomic<std::uint64_t> restarts{0};
  std::atomic<std::uint64_t> stalls{0};
  std::atomic<std::uint64_t> errors{0};
  std::atomic<std::int64_t> in_call_since_ns{0};  // steady ns when the current plugin call began; 0: none
  std::atomic<std::int64_t> delivering_since_ns{0};
  std::atomic<double> rate_hz{0.0};

  // Plugin counters, copied every stats period. Names are written once, before counter_count.
  std::array<std::array<char, 32>, TORSION_SOURCE_MAX_COUNTERS> counter_names{};
  std::array<std::atomic<std::uint64_t>, TORSION_SOURCE_MAX_COUNTERS> counter_values{};
  std::array<std::uint8_t, TORSION_SOURCE_MAX_COUNTERS> counter_kinds{};  // torsion_counter_kind, with the names
  std::atomic<std::uint32_t> counter_count{0};

  mutable std::mutex error_mutex;  // error path only (never taken per sample)
  std::string last_error;

  // Thread-private.
  std::vector<torsion_sample> buf;
  std::vector<std::uint64_t> next_seq;
  std::vector<std::uint8_t> have_seq;
  std::vector<std::int64_t> offset_ns;  // source timestamp → CLOCK_REALTIME
  std::vector<std::uint8_t> have_offset;
  std::vector<std::uint64_t> rate_mark;  // samples_in per route at the last rate measurement
  std::vector<std::uint8_t> got_data;    // per route: a sample arrived in this batch

  void set_error(const std::string& e) {
    const std::lock_guard<std::mutex> lock(error_mutex);
    last_error = e;
  }
  void set_state(RunState s) noexcept { state.store(s, std::memory_order_relaxed); }
  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) noexcept {
    c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
};

namespace {

std::uint32_t map_flags(std::uint32_t f) noexcept {
  std::uint32_t out = 0;
  if ((f & TORSION_SAMPLE_GAP_BEFORE) != 0U) out |= io::kSampleGapBefore;
  if ((f & TORSION_SAMPLE_LINE_ERROR) != 0U) out |= io::kSampleOutlier;
  if ((f & TORSION_SAMPLE_SATURATED) != 0U) out |= io::kSampleSaturated;
  return out;
}

void name_thread(const std::string& source) noexcept {
  std::string n = "acq/" + source;  // daemon/app/threads.hpp
  if (n.size() > 15) n.resize(15);
  pthread_setname_np(pthread_self(), n.c_str());
}

void route(Acquisition::Shared& s, std::size_t n) noexcept {
  const std::int64_t now_rt = realtime_ns();
  for (std::size_t i = 0; i < n; ++i) {
    const torsion_sample& x = s.buf[i];
    ChannelLink* link = x.channel < s.routes.size() ? s.routes[x.channel].get() : nullptr;
    if (link == nullptr) {
      Acquisition::Shared::bump(s.unrouted);
      continue;
    }
    const std::uint32_t c = x.channel;
    if (s.have_seq[c] != 0U && x.sequence != s.next_seq[c]) {
      if (x.sequence > s.next_seq[c]) {
        ChannelLink::bump(link->sequence_gaps);
        ChannelLink::bump(link->sequence_lost, x.sequence - s.next_seq[c]);
      } else {
        ChannelLink::bump(link->disorders);
      }
    }
    s.next_seq[c] = x.sequence + 1;
    s.have_seq[c] = 1;
    if ((x.flags & TORSION_SAMPLE_GAP_BEFORE) != 0U) ChannelLink::bump(link->flagged_gaps);
    if (s.have_offset[c] == 0U) {
      // Monotonic: one offset for the source's life. Source clock: anchored at its first sample.
      const std::int64_t ts = static_cast<std::int64_t>(x.timestamp_ns);
      s.offset_ns[c] = s.clocks[c] == TORSION_CLOCK_MONOTONIC ? now_rt - steady_ns() : now_rt - ts;
      s.have_offset[c] = 1;
    }
    io::Sample out;
    out.index = x.sequence;
    out.timestamp_ns = static_cast<std::int64_t>(x.timestamp_ns) + s.offset_ns[c];
    out.value = x.value;
    out.flags = map_flags(x.flags);
    out.channel = static_cast<std::uint16_t>(c);
    out.kind = link->kind;
    (void)link->ring.push(out);  // drops are counted by the ring itself, per policy
    ChannelLink::bump(link->samples_in);
    s.got_data[c] = 1;
  }
  const std::int64_t now = steady_ns();
  for (std::size_t c = 0; c < s.routes.size(); ++c) {
    if (s.got_data[c] == 0U) continue;
    s.got_data[c] = 0;
    s.routes[c]->last_data_ns.store(now, std::memory_order_relaxed);
  }
}

// Sleeps up to `d`, returning early when a stop is requested. Not on the hot path.
void interruptible_sleep(const Acquisition::Shared& s, std::chrono::milliseconds d) noexcept {
  const auto end = std::chrono::steady_clock::now() + d;
  while (!s.stop.load(std::memory_order_relaxed) && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
}

void poll_stats(Acquisition::Shared& s) noexcept {
  torsion_source_stats st{};
  s.in_call_since_ns.store(steady_ns(), std::memory_order_relaxed);
  const std::int32_t rc = s.inst->stats(st);
  s.in_call_since_ns.store(0, std::memory_order_relaxed);
  if (rc != TORSION_SOURCE_OK) return;
  const std::uint32_t n = std::min<std::uint32_t>(st.counter_count, TORSION_SOURCE_MAX_COUNTERS);
  const std::uint32_t known = s.counter_count.load(std::memory_order_relaxed);
  for (std::uint32_t i = known; i < n; ++i) {  // names are fixed once published
    const char* name = st.counters[i].name != nullptr ? st.counters[i].name : "unnamed";
    std::strncpy(s.counter_names[i].data(), name, s.counter_names[i].size() - 1);
    s.counter_kinds[i] = st.counter_kinds[i];
  }
  for (std::uint32_t i = 0; i < n; ++i) s.counter_values[i].store(st.counters[i].value, std::memory_order_relaxed);
  if (n > known) s.counter_count.store(n, std::memory_order_release);
}

// start() with E_IO retries. Returns false when the source cannot run (state set, error logged).
bool start_plugin(Acquisition::Shared& s, bool restart) noexcept {
  auto backoff = s.timing.restart_backoff_min;
  for (;;) {
    if (s.stop.load(std::memory_order_relaxed)) return false;
    s.in_call_since_ns.store(steady_ns(), std::memory_order_relaxed);
    const std::int32_t rc = s.inst->start();
    s.in_call_since_ns.store(0, std::memory_order_relaxed);
    if (rc == TORSION_SOURCE_OK) {
      if (restart) {
        Acquisition::Shared::bump(s.restarts);
        spdlog::info("source '{}': restarted", s.spec.name);
      }
      return true;
    }
    Acquisition::Shared::bump(s.errors);
    std::string err;
    try {
      err = std::string("start failed: ") + source::status_name(rc) + ": " + s.inst->last_error();
      s.set_error(err);
    } catch (...) {
    }
    if (rc != TORSION_SOURCE_E_IO) {
      spdlog::error("source '{}': {}; source disabled", s.spec.name, err);
      s.set_state(RunState::failed);
      return false;
    }
    spdlog::warn("source '{}': {}; retrying in {} ms", s.spec.name, err, backoff.count());
    s.set_state(RunState::failed);
    interruptible_sleep(s, backoff);
    backoff = std::min(backoff * 2, s.timing.restart_backoff_max);
    restart = true;
  }
}

void run_acquisition(const std::shared_ptr<Acquisition::Shared>& sp) noexcept {
  Acquisition::Shared& s = *sp;
  name_thread(s.spec.name);
  s.set_state(RunState::starting);
  bool ok = start_plugin(s, false);
  std::int64_t last_data = steady_ns();
  std::int64_t last_stats = 0;
  std::int64_t rate_t0 = last_data;
  std::uint64_t rate_n0 = 0;
  bool have_rate = false;  // a full rate period has been measured
  bool stalled = false;
  const std::int64_t stall_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(s.timing.stall_after).count();
  const std::int64_t stats_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(s.timing.stats_period).count();
  while (ok && !s.stop.load(std::memory_order_relaxed)) {
    Acquisition::Shared::bump(s.heartbeat);
    std::size_t n = 0;
    s.in_call_since_ns.store(steady_ns(), std::memory_order_relaxed);
    const std::int32_t rc = s.inst->read(s.buf.data(), s.buf.size(), n, s.timing.read_timeout_ms);
    s.in_call_since_ns.store(0, std::memory_order_relaxed);
    if (s.abandoned.load(std::memory_order_acquire)) return;  // the pipeline is gone: touch nothing
    const std::int64_t now = steady_ns();
    if (n > 0) {
      route(s, std::min(n, s.buf.size()));
      Acquisition::Shared::bump(s.samples, n);
      last_data = now;
      if (s.state.load(std::memory_order_relaxed) != RunState::running) {
        if (stalled) spdlog::info("source '{}': data flows again", s.spec.name);
        stalled = false;
        s.delivering_since_ns.store(now, std::memory_order_relaxed);
        s.set_state(RunState::running);
      }
    }
    if (now - last_stats >= stats_ns) {
      poll_stats(s);
      last_stats = now;
      // Rates over ~1 s periods; until the first period is complete, the running rate since start
      // (from the first stats period on), so Status does not read 0 for the first second.
      const bool full = now - rate_t0 >= 1'000'000'000;
      if (full || (!have_rate && now - rate_t0 >= stats_ns)) {
        const double dt = static_cast<double>(now - rate_t0);
        const std::uint64_t total = s.samples.load(std::memory_order_relaxed);
        s.rate_hz.store(static_cast<double>(total - rate_n0) * 1e9 / dt, std::memory_order_relaxed);
        for (std::size_t c = 0; c < s.routes.size(); ++c) {
          ChannelLink* l = s.routes[c].get();
          if (l == nullptr) continue;
          const std::uint64_t in = l->samples_in.load(std::memory_order_relaxed);
          l->input_rate_hz.store(static_cast<double>(in - s.rate_mark[c]) * 1e9 / dt, std::memory_order_relaxed);
          if (full) s.rate_mark[c] = in;
        }
        if (full) {
          have_rate = true;
          rate_t0 = now;
          rate_n0 = total;
        }
      }
    }
    if (rc == TORSION_SOURCE_OK || rc == TORSION_SOURCE_TIMEOUT) {
      if (!stalled && now - last_data > stall_ns) {
        stalled = true;
        Acquisition::Shared::bump(s.stalls);
        s.set_state(RunState::stalled);
        spdlog::warn("source '{}': no data for {} ms: stalled", s.spec.name, (now - last_data) / 1'000'000);
      }
      continue;
    }
    if (rc == TORSION_SOURCE_END_OF_STREAM) {
      s.set_state(RunState::finished);
      spdlog::info("source '{}': end of stream after {} samples", s.spec.name,
                   s.samples.load(std::memory_order_relaxed));
      break;
    }
    // A failed read: contain it here.
    Acquisition::Shared::bump(s.errors);
    std::string err;
    try {
      err = std::string("read failed: ") + source::status_name(rc) + ": " + s.inst->last_error();
      s.set_error(err);
    } catch (...) {
    }
    (void)s.inst->stop();
    if (rc == TORSION_SOURCE_E_IO) {
      spdlog::warn("source '{}': {}; restarting", s.spec.name, err);
      s.set_state(RunState::failed);
      interruptible_sleep(s, s.timing.restart_backoff_min);
      ok = start_plugin(s, true);
      last_data = steady_ns();
      continue;
    }
    spdlog::error("source '{}': {}; source disabled", s.spec.name, err);
    s.set_state(RunState::failed);
    poll_stats(s);
    s.done.store(true, std::memory_order_release);
    return;
  }
  if (ok) {
    (void)s.inst->stop();
    poll_stats(s);  // after stop(): what the plugin discards at stop is counted too
  }
  if (s.state.load(std::memory_order_relaxed) != RunState::finished &&
      s.state.load(std::memory_order_relaxed) != RunState::failed)
    s.set_state(RunState::stopped);
  s.done.store(true, std::memory_order_release);
}

}  // namespace

Acquisition::Acquisition(const SourceSpec& spec, std::shared_ptr<SourceInstance> instance, std::string load_error,
                         std::vector<std::shared_ptr<ChannelLink>> routes, const Timing& timing)
    : shared_(std::make_shared<Shared>()), heartbeat_(shared_->heartbeat) {
  Shared& s = *shared_;
  s.spec = spec;
  s.timing = timing;
  s.inst = std::move(instance);
  s.routes = std::move(routes);
  s.last_error = std::move(load_error);
  s.buf.resize(std::max<std::size_t>(timing.read_batch, 1));
  const std::size_t n = s.routes.size();
  s.next_seq.assign(n, 0);
  s.have_seq.assign(n, 0);
  s.offset_ns.assign(n, 0);
  s.have_offset.assign(n, 0);
  s.rate_mark.assign(n, 0);
  s.got_data.assign(n, 0);
  s.clocks.assign(n, TORSION_CLOCK_MONOTONIC);
  if (s.inst != nullptr)
    for (std::size_t i = 0; i < n && i < s.inst->channels().size(); ++i) s.clocks[i] = s.inst->channels()[i].clock;
  if (s.inst == nullptr) {
    s.set_state(RunState::failed);
    s.done.store(true);
    for (const auto& l : s.routes)
      if (l != nullptr) l->source_failed.store(true);
  }
}

Acquisition::~Acquisition() {
  request_stop();
  join();
}

void Acquisition::start() {
  if (shared_->inst == nullptr || thread_.joinable()) return;
  shared_->done.store(false);
  shared_->stop.store(false);
  thread_ = std::thread([sp = shared_] { run_acquisition(sp); });
}

void Acquisition::request_stop() noexcept { shared_->stop.store(true, std::memory_order_relaxed); }

void Acquisition::join() noexcept {
  if (!thread_.joinable()) return;
  const auto deadline = std::chrono::steady_clock::now() + shared_->timing.stop_grace;
  while (!shared_->done.load(std::memory_order_acquire) && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  if (shared_->done.load(std::memory_order_acquire)) {
    thread_.join();
    return;
  }
  // The plugin is wedged inside a call: leave the thread (and the module's code) behind.
  shared_->abandoned.store(true, std::memory_order_release);
  shared_->inst->abandon();
  thread_.detach();
  shared_->set_state(RunState::failed);
  try {
    shared_->set_error("a plugin call did not return within stop_grace; thread abandoned");
    spdlog::error("source '{}': plugin call did not return within {} ms; its thread is abandoned", shared_->spec.name,
                  shared_->timing.stop_grace.count());
  } catch (...) {
  }
}

RunState Acquisition::state() const noexcept {
  const RunState st = shared_->state.load(std::memory_order_relaxed);
  const std::int64_t since = shared_->in_call_since_ns.load(std::memory_order_relaxed);
  const std::int64_t limit = std::chrono::duration_cast<std::chrono::nanoseconds>(shared_->timing.stall_after).count() +
                             static_cast<std::int64_t>(shared_->timing.read_timeout_ms) * 1'000'000;
  if (since != 0 && steady_ns() - since > limit && st != RunState::failed) return RunState::stalled;  // wedged call
  return st;
}

std::int64_t Acquisition::in_call_for_ns() const noexcept {
  const std::int64_t since = shared_->in_call_since_ns.load(std::memory_order_relaxed);
  return since == 0 ? 0 : std::max<std::int64_t>(0, steady_ns() - since);
}

SourceStatus Acquisition::status() const {
  const Shared& s = *shared_;
  SourceStatus out;
  out.name = s.spec.name;
  out.plugin = s.spec.plugin;
  out.state = state();
  {
    const std::lock_guard<std::mutex> lock(s.error_mutex);
    out.last_error = s.last_error;
  }
  out.input_rate_hz = s.rate_hz.load(std::memory_order_relaxed);
  out.samples = s.samples.load(std::memory_order_relaxed);
  out.restarts = s.restarts.load(std::memory_order_relaxed);
  out.stalls = s.stalls.load(std::memory_order_relaxed);
  out.errors = s.errors.load(std::memory_order_relaxed);
  for (const auto& l : s.routes)
    if (l != nullptr)
      out.gaps += l->sequence_gaps.load(std::memory_order_relaxed) + l->flagged_gaps.load(std::memory_order_relaxed);
  const std::int64_t since = s.delivering_since_ns.load(std::memory_order_relaxed);
  if (since != 0 && out.state == RunState::running) out.uptime_s = static_cast<double>(steady_ns() - since) * 1e-9;
  out.drops.push_back({"unrouted_channel", s.unrouted.load(std::memory_order_relaxed)});
  const std::uint32_t n = s.counter_count.load(std::memory_order_acquire);
  for (std::uint32_t i = 0; i < n; ++i) {
    // Losses (and counters of a plugin that does not say what they count) are drops; the rest
    // (errors, information) are reported beside them, so that drops add up to what was lost.
    DropCount c{s.counter_names[i].data(), s.counter_values[i].load(std::memory_order_relaxed)};
    const auto kind = static_cast<torsion_counter_kind>(s.counter_kinds[i]);
    if (kind == TORSION_COUNTER_ERROR || kind == TORSION_COUNTER_INFO)
      out.counters.push_back(std::move(c));
    else
      out.drops.push_back(std::move(c));
  }
  return out;
}

}  // namespace torsion::daemon::pipeline
