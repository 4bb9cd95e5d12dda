// SPDX-License-Identifier: Apache-2.0
#pragma once
// The history database's layout (docs/history.md), versioned with PRAGMA user_version and marked
// as torsion's with PRAGMA application_id:
//
//   channels(id INTEGER PRIMARY KEY, name TEXT UNIQUE)
//   windows(channel_id, t_ns, <columns()>)                 one row per analysed window
//   hourly(channel_id, hour_ns, windows, <aggregates>)     one row per channel and hour, once aged
//   events(channel_id, t_ns, kind, previous, state, confidence, window_index, reason)
//
// t_ns / hour_ns: CLOCK_REALTIME, ns since the epoch (hour_ns: the hour's start).

#include <cstdint>
#include <string>
#include <vector>

#include "daemon/history/sqlite.hpp"

namespace torsion::daemon::history {

inline constexpr int kSchemaVersion = 1;
inline constexpr std::int64_t kApplicationId = 0x54525348;  // "TRSH"
inline constexpr const char* kDatabaseFile = "history.sqlite";

[[nodiscard]] std::string history_path(const std::string& state_dir);

// The writer's connection: WAL, synchronous=NORMAL (a committed window survives the process being
// killed; docs/history.md on power loss), a busy timeout, incremental auto-vacuum. Creates the
// schema in a new file; migrates an older one (columns are only ever added: an old database gains
// the new ones, NULL in its old rows); throws HistoryError for a newer version or a file that is
// not a torsion history.
void prepare_for_writing(Database& db);

// A reader's check: throws HistoryError for a file that is not a torsion history or has a newer
// schema than this build knows. Returns the file's version.
int check_for_reading(Database& db);

// The id of each channel name, adding the missing ones (writer).
[[nodiscard]] std::vector<std::int64_t> register_channels(Database& db, const std::vector<std::string>& names);

// Names of the columns a table of this file has (PRAGMA table_info).
[[nodiscard]] std::vector<std::string> table_columns(Database& db, const std::string& table);

}  // namespace torsion::daemon::history
