// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the trend history keeps of each analysed window: one table of columns (history_row.cpp
// holds it, each column with the line that fills it from the pipeline's AnalysisRecord), from
// which the schema, the insert, the hourly aggregation and torsion-trend's output are all made.
// docs/history.md lists the columns. Adding one: a row in that table, kColumnCount + 1, and
// kSchemaVersion + 1 (schema.hpp: an older database gains the column, NULL in its old rows).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace torsion::daemon::pipeline {
struct AnalysisRecord;
}

namespace torsion::daemon::history {

enum class ColumnType : std::uint8_t {
  real,     // REAL; a non-finite value is stored as NULL
  integer,  // INTEGER (exact up to 2^53)
  state,    // TEXT: a diag::DiagnosisState name ("healthy", "inner_race", ...)
};

// What an hour of windows keeps of the column once the windows are older than full_resolution_days.
enum class Aggregate : std::uint8_t {
  none,           // dropped
  min_mean_max,   // <name>_min, <name> (the mean), <name>_max
  fault_windows,  // state: <name>_fault_windows, how many windows said inner_race, outer_race or ball
  nonzero,        // flags: <name>_nonzero_windows, how many windows had any bit set
};

struct Column {
  const char* name;
  ColumnType type;
  Aggregate aggregate;
  const char* meaning;  // unit and where it comes from
};

inline constexpr std::size_t kColumnCount = 23;
inline constexpr std::size_t kWindowIndexColumn = 0;  // "window_index", also kept with each event

[[nodiscard]] std::span<const Column> columns() noexcept;

// A health change confirmed on the window (pipeline::AlarmEvent), for the events table.
struct HistoryEvent {
  bool present = false;
  std::uint8_t previous = 0;  // diag::DiagnosisState
  std::uint8_t state = 0;
  double confidence = 0.0;
  std::uint32_t windows_confirming = 0;
  std::uint8_t kind = 0;      // pipeline::AlarmKind
  std::uint8_t level = 0;     // diag::AlarmLevel after the event
  bool has_score = false;     // score, threshold and baseline below are the change's (dB)
  double score_db = 0.0;
  double threshold_db = 0.0;
  double baseline_db = 0.0;
};

// One window, fixed size, handed from the analysis thread to the writer thread.
struct HistoryRow {
  std::uint32_t channel = 0;  // index into the writer's channel list (the config's channel order)
  std::int64_t t_ns = 0;      // CLOCK_REALTIME of the window's last sample
  std::array<double, kColumnCount> values{};  // in columns() order; states as their enum value
  HistoryEvent event;
};

// The one function that turns a pipeline record into a history row.
[[nodiscard]] HistoryRow make_history_row(const pipeline::AnalysisRecord& record) noexcept;

// The columns of an hourly aggregate row after channel_id, hour_ns and windows, in order.
[[nodiscard]] std::vector<std::string> aggregate_column_names();

}  // namespace torsion::daemon::history
