// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/history_writer.hpp"

#include <pthread.h>
#include <sys/stat.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>

#include <spdlog/spdlog.h>

#include "daemon/history/schema.hpp"
#include "daemon/pipeline/result_ring.hpp"
#include "diag/alarm_levels.hpp"
#include "diag/window_result.hpp"

namespace torsion::daemon::history {

struct HistoryWriter::Channel {
  Channel(std::string n, std::int64_t i, std::size_t capacity)
      : name(std::move(n)), id(i), queue(capacity, io::OverrunPolicy::drop_newest) {}
  std::string name;
  std::int64_t id;
  io::SpscRing<HistoryRow> queue;
  std::atomic<std::uint64_t> failed{0};
  bool seen = false;       // a row committed since this writer started (the first gets a "start" event)
  bool in_batch = false;   // the batch being written holds its first row
};

namespace {

const char* state_name(std::uint8_t s) noexcept { return diag::to_string(static_cast<diag::DiagnosisState>(s)); }

// The events table's kind of an Alarm event (docs/history.md).
const char* event_kind(const HistoryEvent& e) noexcept {
  switch (static_cast<pipeline::AlarmKind>(e.kind)) {
    case pipeline::AlarmKind::state_change: return "health";
    case pipeline::AlarmKind::level_change: return "level";
    case pipeline::AlarmKind::taught: return "teach_in";
    case pipeline::AlarmKind::reteach: return "reteach";
  }
  return "health";
}

std::string health_reason(const HistoryEvent& e) {
  char text[240];
  // The level is named when there is one (a change to healthy clears it: nothing to add).
  const auto level = static_cast<diag::AlarmLevel>(e.level);
  char level_text[24] = "";
  if (level != diag::AlarmLevel::cleared) std::snprintf(level_text, sizeof level_text, " (%s)", diag::to_string(level));
  int n = std::snprintf(text, sizeof text, "%s -> %s%s after %u confirming windows (confidence %.2f)",
                        state_name(e.previous), state_name(e.state), level_text, e.windows_confirming, e.confidence);
  if (e.has_score && n > 0 && static_cast<std::size_t>(n) < sizeof text)
    std::snprintf(text + n, sizeof text - static_cast<std::size_t>(n), ": score %.1f dB, threshold %.1f, baseline %.1f",
                  e.score_db, e.threshold_db, e.baseline_db);
  return text;
}

void make_directory(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST)
    throw HistoryError("state_dir " + dir + ": cannot create: " + std::strerror(errno));
}

std::string insert_window_sql() {
  std::string names = "channel_id, t_ns", params = "?1, ?2";
  int i = 3;
  for (const Column& c : columns()) {
    names += std::string(", ") + c.name;
    params += ", ?" + std::to_string(i++);
  }
  return "INSERT INTO windows (" + names + ") VALUES (" + params + ")";
}

}  // namespace

HistoryWriter::HistoryWriter(const std::string& state_dir, const HistoryConfig& cfg,
                             const std::vector<std::string>& channels, WriterOptions options)
    : path_(history_path(state_dir)), cfg_(cfg), options_(options) {
  make_directory(state_dir);
  db_.emplace(path_, Database::Mode::read_write_create);
  prepare_for_writing(*db_);
  const std::vector<std::int64_t> ids = register_channels(*db_, channels);
  for (std::size_t i = 0; i < channels.size(); ++i)
    channels_.push_back(std::make_unique<Channel>(channels[i], ids[i], options_.queue_capacity));
  insert_window_.emplace(*db_, insert_window_sql());
  insert_event_.emplace(*db_,
                        "INSERT INTO events (channel_id, t_ns, kind, previous, state, confidence, window_index, reason) "
                        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)");
  batch_.reserve(channels_.size() * options_.queue_capacity);
}

HistoryWriter::~HistoryWriter() { stop(); }

void HistoryWriter::start() {
  if (thread_.joinable() || !db_) return;
  stop_.store(false);
  thread_ = std::thread([this] {
    pthread_setname_np(pthread_self(), "history");  // daemon/app/threads.hpp
    run();
  });
}

void HistoryWriter::stop() noexcept {
  stop_.store(true);
  if (thread_.joinable()) thread_.join();
  if (!db_) return;
  (void)write_pending();
  insert_window_.reset();
  insert_event_.reset();
  db_.reset();
}

void HistoryWriter::run() noexcept {
  while (!stop_.load(std::memory_order_relaxed)) {
    if (write_pending() == 0) std::this_thread::sleep_for(options_.idle_sleep);
    warn_losses();
  }
}

bool HistoryWriter::push(std::size_t channel, const HistoryRow& row) noexcept {
  return channels_[channel]->queue.push(row) != io::PushResult::dropped;
}

std::size_t HistoryWriter::write_pending() noexcept {
  batch_.clear();
  for (auto& c : channels_) {
    HistoryRow row;
    while (batch_.size() < batch_.capacity() && c->queue.try_pop(row)) batch_.push_back(row);
  }
  if (batch_.empty() || !db_) return batch_.size();
  std::int64_t newest = INT64_MIN;
  for (const HistoryRow& r : batch_) newest = std::max(newest, r.t_ns);
  try {
    write_batch(batch_.size());
  } catch (const std::exception& e) {
    db_->rollback();
    for (auto& c : channels_) c->in_batch = false;  // the start event goes with the next row written
    for (const HistoryRow& r : batch_)
      if (r.channel < channels_.size()) channels_[r.channel]->failed.fetch_add(1, std::memory_order_relaxed);
    if (std::chrono::steady_clock::now() - last_warning_ >= options_.warn_period) {
      last_warning_ = std::chrono::steady_clock::now();
      spdlog::error("history: {} window(s) not written: {}", batch_.size(), e.what());
    }
    return batch_.size();
  }
  maybe_age(newest);
  return batch_.size();
}

void HistoryWriter::write_batch(std::size_t rows) {
  db_->exec("BEGIN IMMEDIATE");
  for (std::size_t i = 0; i < rows; ++i) {
    const HistoryRow& r = batch_[i];
    if (r.channel >= channels_.size()) continue;
    Channel& c = *channels_[r.channel];
    if (!c.seen && !c.in_batch) {
      insert_event(r, "start", "torsiond started or reloaded: window_index restarts at 1");
      c.in_batch = true;
    }
    insert(r);
    if (r.event.present) insert_event(r, event_kind(r.event), health_reason(r.event));
  }
  db_->exec("COMMIT");
  for (auto& c : channels_) {
    c->seen = c->seen || c->in_batch;
    c->in_batch = false;
  }
  committed_.fetch_add(rows, std::memory_order_release);
}

void HistoryWriter::insert(const HistoryRow& row) {
  Statement& s = *insert_window_;
  s.bind(1, channels_[row.channel]->id);
  s.bind(2, row.t_ns);
  const auto cols = columns();
  for (std::size_t i = 0; i < kColumnCount; ++i) {
    const int p = static_cast<int>(i) + 3;
    const double v = row.values[i];
    switch (cols[i].type) {
      case ColumnType::real: s.bind(p, v); break;
      case ColumnType::integer:
        if (std::isfinite(v)) s.bind(p, static_cast<std::int64_t>(std::llround(v)));
        else s.bind_null(p);
        break;
      case ColumnType::state: s.bind(p, std::string_view(state_name(static_cast<std::uint8_t>(v)))); break;
    }
  }
  (void)s.step();
  s.reset();
}

void HistoryWriter::insert_event(const HistoryRow& row, const char* kind, const std::string& reason) {
  Statement& s = *insert_event_;
  const bool health = row.event.present && std::strcmp(kind, "start") != 0;
  s.bind(1, channels_[row.channel]->id);
  s.bind(2, row.t_ns);
  s.bind(3, std::string_view(kind));
  if (health) {
    s.bind(4, std::string_view(state_name(row.event.previous)));
    s.bind(5, std::string_view(state_name(row.event.state)));
    s.bind(6, row.event.confidence);
  } else {
    s.bind_null(4);
    s.bind_null(5);
    s.bind_null(6);
  }
  s.bind(7, static_cast<std::int64_t>(row.values[kWindowIndexColumn]));
  s.bind(8, std::string_view(reason));
  (void)s.step();
  s.reset();
}

void HistoryWriter::maybe_age(std::int64_t newest_ns) noexcept {
  if (newest_ns < next_aging_ns_) return;
  next_aging_ns_ = (newest_ns / kHourNs + 1) * kHourNs;
  try {
    const AgingResult r = age(newest_ns);
    if (r.windows_aged + r.hours_deleted + r.events_deleted > 0)
      spdlog::debug("history: aged {} window(s) into hourly rows, deleted {} hourly row(s) and {} event(s)",
                    r.windows_aged, r.hours_deleted, r.events_deleted);
  } catch (const std::exception& e) {
    spdlog::error("history: data aging failed (retried in an hour of windows): {}", e.what());
  }
}

AgingResult HistoryWriter::age(std::int64_t now_ns) { return Aging(*db_).run(cfg_, now_ns); }

void HistoryWriter::warn_losses() noexcept {
  std::uint64_t losses = 0;
  for (std::size_t i = 0; i < channels_.size(); ++i) losses += dropped(i) + failed(i);
  if (losses == losses_warned_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_warning_ < options_.warn_period) return;
  last_warning_ = now;
  for (std::size_t i = 0; i < channels_.size(); ++i)
    if (dropped(i) + failed(i) > 0)
      spdlog::warn("history: channel {}: {} window(s) not kept so far ({} dropped: the queue was full, {} lost to "
                   "write errors)",
                   channels_[i]->name, dropped(i) + failed(i), dropped(i), failed(i));
  losses_warned_ = losses;
}

std::uint64_t HistoryWriter::dropped(std::size_t channel) const noexcept {
  return channels_[channel]->queue.stats().dropped_newest;
}

std::uint64_t HistoryWriter::failed(std::size_t channel) const noexcept {
  return channels_[channel]->failed.load(std::memory_order_relaxed);
}

}  // namespace torsion::daemon::history
