// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/schema.hpp"

#include <sqlite3.h>

#include <algorithm>

#include "daemon/history/columns.hpp"

namespace torsion::daemon::history {
namespace {

struct TableColumn {
  std::string name;
  const char* type;
};

const char* sql_type(ColumnType t) {
  switch (t) {
    case ColumnType::real: return "REAL";
    case ColumnType::integer: return "INTEGER";
    case ColumnType::state: return "TEXT";
  }
  return "REAL";
}

std::vector<TableColumn> window_value_columns() {
  std::vector<TableColumn> out;
  for (const Column& c : columns()) out.push_back({c.name, sql_type(c.type)});
  return out;
}

std::vector<TableColumn> hourly_value_columns() {
  std::vector<TableColumn> out;
  for (const std::string& n : aggregate_column_names())
    out.push_back({n, n.ends_with("_windows") ? "INTEGER" : "REAL"});
  return out;
}

std::string column_list(const std::vector<TableColumn>& cols) {
  std::string s;
  for (const auto& c : cols) s += ", " + c.name + " " + c.type;
  return s;
}

void create_schema(Database& db) {
  db.exec("PRAGMA auto_vacuum = INCREMENTAL");  // before the first table: aged pages go back to the OS
  db.exec("BEGIN IMMEDIATE");
  db.exec("CREATE TABLE channels (id INTEGER PRIMARY KEY, name TEXT NOT NULL UNIQUE)");
  db.exec("CREATE TABLE windows (channel_id INTEGER NOT NULL, t_ns INTEGER NOT NULL" +
          column_list(window_value_columns()) + ")");
  db.exec("CREATE INDEX windows_by_time ON windows (channel_id, t_ns)");
  db.exec("CREATE TABLE hourly (channel_id INTEGER NOT NULL, hour_ns INTEGER NOT NULL, windows INTEGER NOT NULL" +
          column_list(hourly_value_columns()) + ", PRIMARY KEY (channel_id, hour_ns)) WITHOUT ROWID");
  db.exec("CREATE TABLE events (channel_id INTEGER NOT NULL, t_ns INTEGER NOT NULL, kind TEXT NOT NULL, "
          "previous TEXT, state TEXT, confidence REAL, window_index INTEGER, reason TEXT NOT NULL)");
  db.exec("CREATE INDEX events_by_time ON events (channel_id, t_ns)");
  db.exec("PRAGMA application_id = " + std::to_string(kApplicationId));
  db.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  db.exec("COMMIT");
}

// Columns are only ever added (columns.hpp): an older file gains the missing ones.
void add_missing_columns(Database& db, const std::string& table, const std::vector<TableColumn>& wanted) {
  const std::vector<std::string> have = table_columns(db, table);
  for (const auto& c : wanted)
    if (std::find(have.begin(), have.end(), c.name) == have.end())
      db.exec("ALTER TABLE " + table + " ADD COLUMN " + c.name + " " + c.type);
}

void migrate(Database& db) {
  db.exec("BEGIN IMMEDIATE");
  add_missing_columns(db, "windows", window_value_columns());
  add_missing_columns(db, "hourly", hourly_value_columns());
  db.exec("PRAGMA user_version = " + std::to_string(kSchemaVersion));
  db.exec("COMMIT");
}

// 0 for a new, empty file; else the checked version.
int checked_version(Database& db) {
  const std::int64_t app = db.scalar("PRAGMA application_id");
  const std::int64_t version = db.scalar("PRAGMA user_version");
  const std::int64_t objects = db.scalar("SELECT count(*) FROM sqlite_schema");
  if (app == 0 && version == 0 && objects == 0) return 0;
  if (app != kApplicationId)
    throw HistoryError(db.path() + ": not a torsion history database (application_id " + std::to_string(app) +
                       ", expected " + std::to_string(kApplicationId) + ")");
  if (version > kSchemaVersion)
    throw HistoryError(db.path() + ": history schema version " + std::to_string(version) + " is newer than this build's (" +
                       std::to_string(kSchemaVersion) + "): written by a newer torsion; use that, or move the file aside");
  if (version < 1)
    throw HistoryError(db.path() + ": history schema version " + std::to_string(version) +
                       " is not one torsion wrote; move the file aside to start a new history");
  return static_cast<int>(version);
}

}  // namespace

std::string history_path(const std::string& state_dir) { return state_dir + "/" + kDatabaseFile; }

void prepare_for_writing(Database& db) {
  sqlite3_busy_timeout(db.handle(), 5000);
  const int version = checked_version(db);
  if (version == 0) create_schema(db);
  if (db.scalar_text("PRAGMA journal_mode = WAL") != "wal") throw db.error("cannot switch to WAL mode");
  db.exec("PRAGMA synchronous = NORMAL");
  db.exec("PRAGMA journal_size_limit = 4194304");  // the WAL is cut back to 4 MiB after a checkpoint
  if (version != 0 && version < kSchemaVersion) migrate(db);
}

int check_for_reading(Database& db) {
  sqlite3_busy_timeout(db.handle(), 2000);
  const int version = checked_version(db);
  if (version == 0) throw HistoryError(db.path() + ": empty file, not a torsion history database");
  return version;
}

std::vector<std::int64_t> register_channels(Database& db, const std::vector<std::string>& names) {
  Statement insert(db, "INSERT OR IGNORE INTO channels (name) VALUES (?1)");
  Statement find(db, "SELECT id FROM channels WHERE name = ?1");
  std::vector<std::int64_t> ids;
  for (const auto& n : names) {
    insert.bind(1, n);
    (void)insert.step();
    insert.reset();
    find.bind(1, n);
    if (!find.step()) throw db.error("channel " + n + " not registered");
    ids.push_back(find.integer(0));
    find.reset();
  }
  return ids;
}

std::vector<std::string> table_columns(Database& db, const std::string& table) {
  Statement s(db, "SELECT name FROM pragma_table_info(?1)");
  s.bind(1, table);
  std::vector<std::string> out;
  while (s.step()) out.emplace_back(s.text(0));
  return out;
}

}  // namespace torsion::daemon::history
