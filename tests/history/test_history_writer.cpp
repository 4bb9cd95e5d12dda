// SPDX-License-Identifier: Apache-2.0
// The history writer and reader (docs/history.md): what goes in comes out, in time order, with
// NULL for a non-finite value; events for a start and a health change; a full queue drops and
// counts; the thread commits what is pushed; files that are not a torsion history, or newer, are
// refused with the path; an older file's missing column reads as NULL.
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <limits>
#include <thread>
#include <vector>

#include "daemon/history/history_reader.hpp"
#include "daemon/history/history_writer.hpp"
#include "daemon/history/schema.hpp"
#include "history_test_util.hpp"
#include "process.hpp"

using namespace torsion::daemon::history;
using torsion::test::field_index;
using torsion::test::history_row;
using torsion::test::kSecondNs;
using torsion::test::TempDir;

namespace {

constexpr std::int64_t kT0 = 1'798'761'600 * kSecondNs;  // 2027-01-01T00:00:00Z

struct Collected {
  std::vector<std::string> resolution, channel, diagnosis;
  std::vector<std::int64_t> t_ns, window_index;
  std::vector<double> score, kurtosis_raw;
  std::vector<bool> kurtosis_lp_null, kurtosis_raw_null;
};

Collected read_all(const std::string& path, TrendQuery q = {}) {
  HistoryReader reader(path);
  Collected c;
  reader.rows(q, [&](std::span<const FieldValue> v) {
    c.resolution.emplace_back(v[field_index("resolution")].text);
    c.channel.emplace_back(v[field_index("channel")].text);
    c.diagnosis.emplace_back(v[field_index("diagnosis")].text);
    c.t_ns.push_back(v[field_index("t_ns")].integer);
    c.window_index.push_back(v[field_index("window_index")].integer);
    c.score.push_back(v[field_index("inner_race_score_db")].real);
    c.kurtosis_raw.push_back(v[field_index("kurtosis_raw")].real);
    c.kurtosis_lp_null.push_back(v[field_index("kurtosis_lp")].kind == FieldValue::Kind::null);
    c.kurtosis_raw_null.push_back(v[field_index("kurtosis_raw")].kind == FieldValue::Kind::null);
  });
  return c;
}

void raw_exec(const std::string& path, const char* sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, &err), SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const HistoryError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(HistoryWriter, RoundTripInTimeOrderWithNullForNonFinite) {
  TempDir dir;
  {
    HistoryWriter w(dir.path(), {}, {"carrier", "aux"});
    auto late = history_row(1, kT0 + 2 * kSecondNs, 1, 2.0);
    auto nan = history_row(0, kT0 + 3 * kSecondNs, 2, 20.0);
    nan.values[torsion::test::column_index("kurtosis_lp")] = std::numeric_limits<double>::quiet_NaN();
    ASSERT_TRUE(w.push(0, history_row(0, kT0 + 1 * kSecondNs, 1, 5.0)));
    ASSERT_TRUE(w.push(0, nan));
    ASSERT_TRUE(w.push(1, late));
    EXPECT_EQ(w.write_pending(), 3U);
    EXPECT_EQ(w.committed(), 3U);
  }
  const Collected c = read_all(history_path(dir.path()));
  ASSERT_EQ(c.t_ns.size(), 3U);
  EXPECT_EQ(c.t_ns, (std::vector<std::int64_t>{kT0 + kSecondNs, kT0 + 2 * kSecondNs, kT0 + 3 * kSecondNs}));
  EXPECT_EQ(c.channel, (std::vector<std::string>{"carrier", "aux", "carrier"}));
  EXPECT_EQ(c.resolution, (std::vector<std::string>{"window", "window", "window"}));
  EXPECT_EQ(c.window_index, (std::vector<std::int64_t>{1, 1, 2}));
  EXPECT_EQ(c.diagnosis, (std::vector<std::string>{"healthy", "healthy", "inner_race"}));
  EXPECT_DOUBLE_EQ(c.score[2], 20.0);
  EXPECT_DOUBLE_EQ(c.kurtosis_raw[0], 3.5);
  EXPECT_EQ(c.kurtosis_lp_null, (std::vector<bool>{false, false, true}));

  const Collected carrier = read_all(history_path(dir.path()), TrendQuery{"carrier", kT0, kT0 + 3 * kSecondNs});
  EXPECT_EQ(carrier.t_ns, (std::vector<std::int64_t>{kT0 + kSecondNs})) << "channel and [since, until) filter";
}

TEST(HistoryWriter, EventsForEachStartAndHealthChange) {
  TempDir dir;
  for (int run = 0; run < 2; ++run) {
    HistoryWriter w(dir.path(), {}, {"carrier"});
    auto alarm = history_row(0, kT0 + (10 * run + 2) * kSecondNs, 2, 25.0);
    alarm.event = {true, 0, 1, 0.96, 3};  // healthy -> inner_race
    ASSERT_TRUE(w.push(0, history_row(0, kT0 + (10 * run + 1) * kSecondNs, 1, 5.0)));
    ASSERT_TRUE(w.push(0, alarm));
    (void)w.write_pending();
  }
  HistoryReader r(history_path(dir.path()));
  const auto events = r.events({});
  ASSERT_EQ(events.size(), 4U);
  EXPECT_EQ(events[0].kind, "start");
  EXPECT_EQ(events[0].window_index, 1);
  EXPECT_EQ(events[1].kind, "health");
  EXPECT_EQ(events[1].previous, "healthy");
  EXPECT_EQ(events[1].state, "inner_race");
  EXPECT_DOUBLE_EQ(events[1].confidence.value_or(0), 0.96);
  EXPECT_EQ(events[1].reason, "healthy -> inner_race after 3 confirming windows (confidence 0.96)");
  EXPECT_EQ(events[2].kind, "start") << "the restart is an event too";
  EXPECT_EQ(events[2].t_ns, kT0 + 11 * kSecondNs);
  EXPECT_EQ(r.channels(), std::vector<std::string>{"carrier"}) << "a channel is registered once";
}

// The bands-and-levels events: the kind names what happened, the reason carries the level and
// the score against its threshold and baseline.
TEST(HistoryWriter, LevelAndTeachInEventsCarryTheirKindLevelAndScore) {
  TempDir dir;
  {
    HistoryWriter w(dir.path(), {}, {"carrier"});
    auto danger = history_row(0, kT0 + kSecondNs, 1, 34.4);
    danger.event = {true, 1, 1, 0.99, 3};  // inner_race stays inner_race: alert -> danger
    danger.event.kind = static_cast<std::uint8_t>(torsion::daemon::pipeline::AlarmKind::level_change);
    danger.event.level = static_cast<std::uint8_t>(torsion::diag::AlarmLevel::danger);
    danger.event.has_score = true;
    danger.event.score_db = 34.4;
    danger.event.threshold_db = 12.9;
    danger.event.baseline_db = 0.9;
    auto taught = history_row(0, kT0 + 2 * kSecondNs, 2, 1.0);
    taught.event = {true, 4, 0, 0.9, 0};  // unknown -> healthy: the teach-in ended
    taught.event.kind = static_cast<std::uint8_t>(torsion::daemon::pipeline::AlarmKind::taught);
    ASSERT_TRUE(w.push(0, danger));
    ASSERT_TRUE(w.push(0, taught));
    (void)w.write_pending();
  }
  const auto events = HistoryReader(history_path(dir.path())).events({});
  ASSERT_EQ(events.size(), 3U);
  EXPECT_EQ(events[1].kind, "level");
  EXPECT_EQ(events[1].reason,
            "inner_race -> inner_race (danger) after 3 confirming windows (confidence 0.99): score 34.4 dB, "
            "threshold 12.9, baseline 0.9");
  EXPECT_EQ(events[2].kind, "teach_in");
  EXPECT_EQ(events[2].reason, "unknown -> healthy after 0 confirming windows (confidence 0.90)");
}

TEST(HistoryWriter, AFullQueueDropsAndCounts) {
  TempDir dir;
  WriterOptions opt;
  opt.queue_capacity = 4;
  HistoryWriter w(dir.path(), {}, {"carrier"}, opt);
  int stored = 0;
  for (int i = 0; i < 6; ++i) stored += w.push(0, history_row(0, kT0 + i * kSecondNs, 1 + i, 1.0)) ? 1 : 0;
  EXPECT_EQ(stored, 4);
  EXPECT_EQ(w.dropped(0), 2U);
  EXPECT_EQ(w.write_pending(), 4U);
  EXPECT_EQ(w.failed(0), 0U);
  EXPECT_TRUE(w.push(0, history_row(0, kT0 + 9 * kSecondNs, 9, 1.0))) << "room again once written";
}

TEST(HistoryWriter, TheThreadCommitsWhatIsPushed) {
  TempDir dir;
  HistoryWriter w(dir.path(), {}, {"carrier"});
  w.start();
  for (int i = 0; i < 50; ++i) {
    while (!w.push(0, history_row(0, kT0 + i * kSecondNs, 1 + i, 1.0))) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (w.committed() < 50 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  EXPECT_EQ(w.committed(), 50U);
  EXPECT_EQ(read_all(history_path(dir.path())).t_ns.size(), 50U) << "a reader sees the rows while the writer runs";
  w.stop();
  EXPECT_FALSE(std::ifstream(history_path(dir.path()) + "-wal").good()) << "closing checkpoints and removes the WAL";
}

TEST(HistorySchema, RefusesForeignNewerAndMissingFiles) {
  TempDir dir;
  const std::string path = history_path(dir.path());
  EXPECT_NE(error_of([&] { HistoryReader r(path); }).find("no history database at " + path), std::string::npos);

  raw_exec(path, "CREATE TABLE notes (text TEXT)");
  const std::string foreign = error_of([&] { HistoryWriter w(dir.path(), {}, {"carrier"}); });
  EXPECT_NE(foreign.find(path + ": not a torsion history database"), std::string::npos) << foreign;
  EXPECT_NE(error_of([&] { HistoryReader r(path); }).find("not a torsion history"), std::string::npos);

  std::remove(path.c_str());
  { HistoryWriter w(dir.path(), {}, {"carrier"}); }
  raw_exec(path, ("PRAGMA user_version = " + std::to_string(kSchemaVersion + 1)).c_str());
  const std::string newer = error_of([&] { HistoryWriter w(dir.path(), {}, {"carrier"}); });
  EXPECT_NE(newer.find("is newer than this build's (" + std::to_string(kSchemaVersion) + ")"), std::string::npos)
      << newer;
  EXPECT_NE(error_of([&] { HistoryReader r(path); }).find("newer"), std::string::npos);

  torsion::test::write_file(path, "this is not SQLite at all, just text that is long enough to be a header.....");
  const std::string garbage = error_of([&] { HistoryReader r(path); });
  EXPECT_NE(garbage.find(path), std::string::npos) << garbage;
}

TEST(HistorySchema, AColumnAnOlderFileLacksReadsAsNull) {
  TempDir dir;
  {
    HistoryWriter w(dir.path(), {}, {"carrier"});
    ASSERT_TRUE(w.push(0, history_row(0, kT0, 1, 5.0)));
    (void)w.write_pending();
  }
  raw_exec(history_path(dir.path()), "ALTER TABLE windows DROP COLUMN kurtosis_raw");
  const Collected c = read_all(history_path(dir.path()));
  ASSERT_EQ(c.t_ns.size(), 1U);
  EXPECT_TRUE(c.kurtosis_raw_null[0]);
  EXPECT_DOUBLE_EQ(c.score[0], 5.0);
}
