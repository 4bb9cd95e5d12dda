// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/history_reader.hpp"

#include <algorithm>

#include "daemon/history/columns.hpp"
#include "daemon/history/schema.hpp"

namespace torsion::daemon::history {
namespace {

// Each field after the four leading ones: its expression in the windows and in the hourly table.
struct FieldSource {
  std::string name;
  std::string in_windows;  // column name or "NULL"
  std::string in_hourly;
};

const std::vector<FieldSource>& field_sources() {
  static const std::vector<FieldSource> sources = [] {
    std::vector<FieldSource> out;
    for (const Column& col : columns()) {
      const std::string c = col.name;
      switch (col.aggregate) {
        case Aggregate::none: out.push_back({c, c, "NULL"}); break;
        case Aggregate::min_mean_max:
          out.push_back({c, c, c});
          out.push_back({c + "_min", "NULL", c + "_min"});
          out.push_back({c + "_max", "NULL", c + "_max"});
          break;
        case Aggregate::fault_windows:
          out.push_back({c, c, "NULL"});
          out.push_back({c + "_fault_windows", "NULL", c + "_fault_windows"});
          break;
        case Aggregate::nonzero:
          out.push_back({c, c, "NULL"});
          out.push_back({c + "_nonzero_windows", "NULL", c + "_nonzero_windows"});
          break;
      }
    }
    return out;
  }();
  return sources;
}

// A column this file does not have (written before it was added) reads as NULL.
std::string present_or_null(const std::string& expr, const std::vector<std::string>& have, const char* alias) {
  if (expr == "NULL" || std::find(have.begin(), have.end(), expr) == have.end()) return "NULL";
  return std::string(alias) + "." + expr;
}

FieldValue value_of(const Statement& s, int i) {
  FieldValue v;
  switch (s.type(i)) {
    case Statement::Type::integer:
      v.kind = FieldValue::Kind::integer;
      v.integer = s.integer(i);
      break;
    case Statement::Type::real:
      v.kind = FieldValue::Kind::real;
      v.real = s.real(i);
      break;
    case Statement::Type::text:
      v.kind = FieldValue::Kind::text;
      v.text = s.text(i);
      break;
    case Statement::Type::blob:
    case Statement::Type::null: break;
  }
  return v;
}

}  // namespace

const std::vector<std::string>& trend_fields() {
  static const std::vector<std::string> fields = [] {
    std::vector<std::string> out = {"resolution", "t_ns", "channel", "windows"};
    for (const auto& f : field_sources()) out.push_back(f.name);
    return out;
  }();
  return fields;
}

HistoryReader::HistoryReader(const std::string& path) : db_(path, Database::Mode::read_only) {
  version_ = check_for_reading(db_);
  db_.exec("PRAGMA mmap_size = 268435456");  // a month of windows is ~60 MiB: read it mapped, not copied
  window_columns_ = table_columns(db_, "windows");
  hourly_columns_ = table_columns(db_, "hourly");
}

std::vector<std::string> HistoryReader::channels() {
  Statement s(db_, "SELECT name FROM channels ORDER BY id");
  std::vector<std::string> out;
  while (s.step()) out.emplace_back(s.text(0));
  return out;
}

// Selects only the fields the table has; `slots` says where each selected column goes in the
// row (the others stay NULL).
std::string HistoryReader::rows_sql(bool hourly, bool one_channel, std::vector<std::size_t>& slots) {
  std::string sql = hourly ? "SELECT 'hour', h.hour_ns, c.name, h.windows" : "SELECT 'window', w.t_ns, c.name, 1";
  slots = {0, 1, 2, 3};
  const auto& sources = field_sources();
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const std::string expr = hourly ? present_or_null(sources[i].in_hourly, hourly_columns_, "h")
                                    : present_or_null(sources[i].in_windows, window_columns_, "w");
    if (expr == "NULL") continue;
    sql += ", " + expr;
    slots.push_back(4 + i);
  }
  const std::string t = hourly ? "h.hour_ns" : "w.t_ns";
  sql += hourly ? " FROM hourly h JOIN channels c ON c.id = h.channel_id"
                : " FROM windows w JOIN channels c ON c.id = w.channel_id";
  sql += " WHERE " + t + " >= ?1 AND " + t + " < ?2";
  // One channel: the (channel_id, time) index yields the rows in time order, no sort.
  return sql + (one_channel ? " AND c.name = ?3 ORDER BY " + t : " ORDER BY " + t + ", c.name");
}

void HistoryReader::bind_query(Statement& s, const TrendQuery& q) {
  s.bind(1, q.since_ns);
  s.bind(2, q.until_ns);
  if (!q.channel.empty()) s.bind(3, std::string_view(q.channel));
}

// The hourly rows and the windows, each in time order, merged (a UNION ALL with one ORDER BY
// would sort the whole range in a temporary b-tree first).
std::size_t HistoryReader::rows(const TrendQuery& q, const std::function<void(std::span<const FieldValue>)>& each) {
  std::vector<std::size_t> hour_slots, window_slots;
  Statement hours(db_, rows_sql(true, !q.channel.empty(), hour_slots));
  Statement windows(db_, rows_sql(false, !q.channel.empty(), window_slots));
  bind_query(hours, q);
  bind_query(windows, q);
  bool have_hour = hours.step(), have_window = windows.step();
  std::vector<FieldValue> values(trend_fields().size());
  std::size_t n = 0;
  while (have_hour || have_window) {
    const bool hour_first = have_hour && (!have_window || hours.integer(1) < windows.integer(1) ||
                                          (hours.integer(1) == windows.integer(1) && hours.text(2) <= windows.text(2)));
    Statement& s = hour_first ? hours : windows;
    const std::vector<std::size_t>& slots = hour_first ? hour_slots : window_slots;
    std::fill(values.begin(), values.end(), FieldValue{});
    for (std::size_t i = 0; i < slots.size(); ++i) values[slots[i]] = value_of(s, static_cast<int>(i));
    each(values);
    ++n;
    (hour_first ? have_hour : have_window) = s.step();
  }
  return n;
}

std::vector<TrendEvent> HistoryReader::events(const TrendQuery& q) {
  std::string sql =
      "SELECT c.name, e.t_ns, e.kind, e.previous, e.state, e.confidence, e.window_index, e.reason FROM events e "
      "JOIN channels c ON c.id = e.channel_id WHERE e.t_ns >= ?1 AND e.t_ns < ?2";
  if (!q.channel.empty()) sql += " AND c.name = ?3";
  Statement s(db_, sql + " ORDER BY e.t_ns, c.name");
  bind_query(s, q);
  std::vector<TrendEvent> out;
  while (s.step()) {
    TrendEvent e;
    e.channel = s.text(0);
    e.t_ns = s.integer(1);
    e.kind = s.text(2);
    e.previous = s.text(3);
    e.state = s.text(4);
    if (!s.is_null(5)) e.confidence = s.real(5);
    e.window_index = s.integer(6);
    e.reason = s.text(7);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace torsion::daemon::history
