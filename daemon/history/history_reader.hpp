// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reading the trend history (torsion-trend, benchmarks, tests). The connection is read-only and
// never blocks the daemon: in WAL mode a reader works on a snapshot while the writer appends, and
// waits (busy timeout) only for the moment the writer recovers or resets the WAL index.
//
// A trend row is either one window (resolution "window") or one aged hour (resolution "hour"),
// with the same fields, in trend_fields() order:
//   resolution, t_ns, channel, windows, then for each column of columns.hpp: <name> (an hour: the
//   mean), and for aggregated columns <name>_min and <name>_max, or <name>_fault_windows, or
//   <name>_nonzero_windows (windows: NULL).

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/history/sqlite.hpp"

namespace torsion::daemon::history {

struct TrendQuery {
  std::string channel;  // "" = every channel
  std::int64_t since_ns = std::numeric_limits<std::int64_t>::min();  // inclusive
  std::int64_t until_ns = std::numeric_limits<std::int64_t>::max();  // exclusive
};

struct FieldValue {
  enum class Kind : std::uint8_t { null, integer, real, text };
  Kind kind = Kind::null;
  std::int64_t integer = 0;
  double real = 0.0;
  std::string_view text;  // valid during the callback
};

struct TrendEvent {
  std::string channel;
  std::int64_t t_ns = 0;
  std::string kind;      // "start" | "health"
  std::string previous;  // health: the states, "" otherwise
  std::string state;
  std::optional<double> confidence;
  std::int64_t window_index = 0;
  std::string reason;
};

[[nodiscard]] const std::vector<std::string>& trend_fields();

class HistoryReader {
 public:
  // Throws HistoryError: no file ("no history database at PATH"), not a torsion history, newer schema.
  explicit HistoryReader(const std::string& path);

  [[nodiscard]] int schema_version() const noexcept { return version_; }
  [[nodiscard]] std::vector<std::string> channels();
  // Calls `each` for every trend row in [since, until), oldest first; returns how many.
  std::size_t rows(const TrendQuery& q, const std::function<void(std::span<const FieldValue>)>& each);
  [[nodiscard]] std::vector<TrendEvent> events(const TrendQuery& q);

 private:
  std::string rows_sql(bool hourly, bool one_channel, std::vector<std::size_t>& slots);
  void bind_query(Statement& s, const TrendQuery& q);

  Database db_;
  int version_ = 0;
  std::vector<std::string> window_columns_;  // what this file has (an older one may lack some)
  std::vector<std::string> hourly_columns_;
};

}  // namespace torsion::daemon::history
