// SPDX-License-Identifier: Apache-2.0
#pragma once
// Data aging (docs/history.md): windows older than full_resolution_days become one row per
// channel and hour (min, mean and max of each aggregated column, fault and flag counts); hourly
// rows and events older than aggregate_months are deleted. The full-resolution cutoff is on an
// hour boundary, so an hour is aggregated whole; a window that arrives late into an hour already
// aggregated is merged into it (weighted mean, min of the minima, max of the maxima).
// A month here is 1/12 of a Gregorian year (30.44 days).

#include <cstdint>

#include "daemon/history/history_config.hpp"
#include "daemon/history/sqlite.hpp"

namespace torsion::daemon::history {

inline constexpr std::int64_t kHourNs = 3'600'000'000'000;
inline constexpr std::int64_t kDayNs = 24 * kHourNs;
inline constexpr std::int64_t kMonthNs = 2'629'746'000'000'000;  // 365.2425 days / 12

struct AgingCutoffs {
  std::int64_t windows_before_ns = 0;  // windows older than this are aggregated and deleted
  std::int64_t hourly_before_ns = 0;   // hourly rows older than this are deleted
  std::int64_t events_before_ns = 0;   // events older than this are deleted
};

[[nodiscard]] AgingCutoffs aging_cutoffs(const HistoryConfig& cfg, std::int64_t now_ns) noexcept;

struct AgingResult {
  std::int64_t windows_aged = 0;    // window rows aggregated (or, without aggregates, deleted)
  std::int64_t hours_deleted = 0;   // hourly rows deleted
  std::int64_t events_deleted = 0;
};

class Aging {
 public:
  explicit Aging(Database& db) : db_(db) {}
  // One transaction. Throws HistoryError (the transaction rolled back).
  AgingResult run(const HistoryConfig& cfg, std::int64_t now_ns);

 private:
  Database& db_;
};

}  // namespace torsion::daemon::history
