// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/aging.hpp"

#include <sqlite3.h>

#include <algorithm>
#include <string>

#include "daemon/history/columns.hpp"
#include "diag/window_result.hpp"

namespace torsion::daemon::history {
namespace {

std::string fault_state_list() {
  using diag::DiagnosisState;
  std::string s;
  for (const DiagnosisState d : {DiagnosisState::inner_race, DiagnosisState::outer_race, DiagnosisState::ball})
    s += std::string(s.empty() ? "'" : ", '") + diag::to_string(d) + "'";
  return s;
}

struct AggregateSql {
  std::string names;   // the target columns
  std::string select;  // their expressions over the windows of one hour
  std::string merge;   // the upsert's merge with an hour already aggregated
};

void add_min_mean_max(AggregateSql& q, const std::string& c) {
  q.names += ", " + c + "_min, " + c + ", " + c + "_max";
  q.select += ", min(" + c + "), avg(" + c + "), max(" + c + ")";
  q.merge += ", " + c + "_min = min(coalesce(" + c + "_min, excluded." + c + "_min), coalesce(excluded." + c +
             "_min, " + c + "_min))";
  q.merge += ", " + c + " = (coalesce(" + c + ", excluded." + c + ") * windows + coalesce(excluded." + c + ", " + c +
             ") * excluded.windows) / (windows + excluded.windows)";
  q.merge += ", " + c + "_max = max(coalesce(" + c + "_max, excluded." + c + "_max), coalesce(excluded." + c +
             "_max, " + c + "_max))";
}

void add_count(AggregateSql& q, const std::string& target, const std::string& condition) {
  q.names += ", " + target;
  q.select += ", sum(" + condition + ")";
  q.merge += ", " + target + " = coalesce(" + target + ", 0) + coalesce(excluded." + target + ", 0)";
}

std::string aggregate_sql() {
  AggregateSql q;
  for (const Column& col : columns()) {
    const std::string c = col.name;
    switch (col.aggregate) {
      case Aggregate::none: break;
      case Aggregate::min_mean_max: add_min_mean_max(q, c); break;
      case Aggregate::fault_windows: add_count(q, c + "_fault_windows", c + " IN (" + fault_state_list() + ")"); break;
      case Aggregate::nonzero: add_count(q, c + "_nonzero_windows", c + " != 0"); break;
    }
  }
  const std::string hour = "(t_ns / " + std::to_string(kHourNs) + ") * " + std::to_string(kHourNs);
  return "INSERT INTO hourly (channel_id, hour_ns, windows" + q.names + ") SELECT channel_id, " + hour +
         " AS h, count(*)" + q.select + " FROM windows WHERE t_ns < ?1 GROUP BY channel_id, h" +
         " ON CONFLICT (channel_id, hour_ns) DO UPDATE SET windows = windows + excluded.windows" + q.merge;
}

std::int64_t run_delete(Database& db, const char* sql, std::int64_t before_ns) {
  Statement s(db, sql);
  s.bind(1, before_ns);
  (void)s.step();
  return sqlite3_changes64(db.handle());
}

// Returns the pages of what was deleted to the file system once a quarter of the file is free
// (after the periods were shortened, say); in steady state the free pages are reused in place.
void release_free_pages(Database& db) {
  const std::int64_t free_pages = db.scalar("PRAGMA freelist_count");
  if (free_pages * 4 > db.scalar("PRAGMA page_count")) db.exec("PRAGMA incremental_vacuum");
}

}  // namespace

AgingCutoffs aging_cutoffs(const HistoryConfig& cfg, std::int64_t now_ns) noexcept {
  AgingCutoffs c;
  const std::int64_t full = now_ns - static_cast<std::int64_t>(cfg.full_resolution_days) * kDayNs;
  c.windows_before_ns = full - ((full % kHourNs) + kHourNs) % kHourNs;  // down to the hour
  c.hourly_before_ns = now_ns - static_cast<std::int64_t>(cfg.aggregate_months) * kMonthNs;
  c.events_before_ns = std::min(c.windows_before_ns, c.hourly_before_ns);
  return c;
}

AgingResult Aging::run(const HistoryConfig& cfg, std::int64_t now_ns) {
  const AgingCutoffs cut = aging_cutoffs(cfg, now_ns);
  AgingResult r;
  db_.exec("BEGIN IMMEDIATE");
  try {
    if (cfg.aggregate_months > 0) {
      static const std::string sql = aggregate_sql();
      Statement s(db_, sql);
      s.bind(1, cut.windows_before_ns);
      (void)s.step();
    }
    r.windows_aged = run_delete(db_, "DELETE FROM windows WHERE t_ns < ?1", cut.windows_before_ns);
    r.hours_deleted = run_delete(db_, "DELETE FROM hourly WHERE hour_ns < ?1", cut.hourly_before_ns);
    r.events_deleted = run_delete(db_, "DELETE FROM events WHERE t_ns < ?1", cut.events_before_ns);
    db_.exec("COMMIT");
  } catch (...) {
    db_.rollback();
    throw;
  }
  release_free_pages(db_);
  return r;
}

}  // namespace torsion::daemon::history
