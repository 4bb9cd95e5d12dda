// SPDX-License-Identifier: Apache-2.0
#pragma once
// The trend history's writer (docs/history.md): the analysis threads hand one HistoryRow per
// window to a bounded lock-free queue per channel (push() never blocks; a full queue drops the
// row and counts it); the "history" thread (daemon/app/threads.hpp) drains the queues into
// <state_dir>/history.sqlite, one transaction per drain, so a committed window survives the
// process being killed and at most the window in flight is lost. It also records events (a
// restart, each confirmed health change, with the reason) and runs the data aging once per hour
// of window time (aging.hpp).
//
// Construction opens or creates the database and throws HistoryError (with the path) when it
// cannot: unwritable directory, a file that is not a torsion history, a newer schema. After
// start() nothing throws: write errors roll the batch back, are counted per channel (failed())
// and logged at most once a minute.

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "daemon/history/aging.hpp"
#include "daemon/history/columns.hpp"
#include "daemon/history/history_config.hpp"
#include "daemon/history/sqlite.hpp"
#include "io/spsc_ring.hpp"

namespace torsion::daemon::history {

struct WriterOptions {
  std::size_t queue_capacity = 64;                 // rows per channel (power of two): ~1.5 min at 1.5 s windows
  std::chrono::milliseconds idle_sleep{50};        // the thread's poll period when the queues are empty
  std::chrono::seconds warn_period{60};            // at most one drop / failure warning this often
};

class HistoryWriter {
 public:
  HistoryWriter(const std::string& state_dir, const HistoryConfig& cfg, const std::vector<std::string>& channels,
                WriterOptions options = {});
  ~HistoryWriter();  // stop()
  HistoryWriter(const HistoryWriter&) = delete;
  HistoryWriter& operator=(const HistoryWriter&) = delete;

  void start();
  // Joins the thread after it wrote what was queued; closes the database (a checkpoint). Idempotent.
  void stop() noexcept;

  // ---- the analysis thread of `channel` only ----
  // false: the channel's queue was full, the row is dropped and counted (dropped()).
  bool push(std::size_t channel, const HistoryRow& row) noexcept;

  // ---- the writing side: the thread, or the caller when start() was not called ----
  // Writes every queued row in one transaction, ages if an hour of window time has passed.
  // Returns the rows taken from the queues.
  std::size_t write_pending() noexcept;
  // Runs the aging now, for window time `now_ns` (tests, benchmarks). Throws HistoryError.
  AgingResult age(std::int64_t now_ns);

  // ---- any thread ----
  [[nodiscard]] std::uint64_t dropped(std::size_t channel) const noexcept;  // queue full
  [[nodiscard]] std::uint64_t failed(std::size_t channel) const noexcept;   // lost to a write error
  [[nodiscard]] std::uint64_t committed() const noexcept { return committed_.load(std::memory_order_acquire); }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  struct Channel;
  void run() noexcept;
  void write_batch(std::size_t rows);
  void insert(const HistoryRow& row);
  void insert_event(const HistoryRow& row, const char* kind, const std::string& reason);
  void maybe_age(std::int64_t newest_ns) noexcept;
  void warn_losses() noexcept;

  std::string path_;
  HistoryConfig cfg_;
  WriterOptions options_;
  std::optional<Database> db_;
  std::optional<Statement> insert_window_;
  std::optional<Statement> insert_event_;
  std::vector<std::unique_ptr<Channel>> channels_;
  std::vector<HistoryRow> batch_;
  std::int64_t next_aging_ns_ = INT64_MIN;
  std::chrono::steady_clock::time_point last_warning_{};
  std::uint64_t losses_warned_ = 0;

  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> committed_{0};
};

}  // namespace torsion::daemon::history
