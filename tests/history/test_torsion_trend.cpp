// SPDX-License-Identifier: Apache-2.0
// torsion-trend against a history written by the real writer: NDJSON and CSV rows (windows and
// aged hours, oldest first), channel and time filters (ISO-8601 and relative), events, SVG plots,
// the state directory from a torsiond config, and each error with its exit status.
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/history/history_writer.hpp"
#include "daemon/history/schema.hpp"
#include "history_test_util.hpp"
#include "process.hpp"

using namespace torsion::daemon::history;
using nlohmann::json;
using torsion::test::history_row;
using torsion::test::kSecondNs;
using torsion::test::TempDir;

namespace {

const std::string kTrend = TORSION_TREND_PATH;

std::int64_t now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kSecondNs + ts.tv_nsec;
}

std::string iso(std::int64_t t_ns) {
  const std::time_t t = static_cast<std::time_t>(t_ns / kSecondNs);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char s[32];
  std::strftime(s, sizeof s, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return s;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// carrier: a window a minute for the last 3 h, an alarm 1 h ago; aux: 10 windows; and two days
// back a day of carrier windows every 10 min, aged into hours (full resolution 1 day).
class TorsionTrend : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    now_ = now_ns();
    HistoryConfig cfg;
    cfg.full_resolution_days = 1;
    HistoryWriter w(dir_->path(), cfg, {"carrier", "aux"});
    std::uint64_t index = 1;
    for (std::int64_t t = now_ - 50 * 3600 * kSecondNs; t < now_ - 26 * 3600 * kSecondNs; t += 600 * kSecondNs) {
      ASSERT_TRUE(w.push(0, history_row(0, t, index++, 3.0)));
      (void)w.write_pending();
    }
    for (int m = 180; m > 0; --m) {
      auto row = history_row(0, now_ - m * 60 * kSecondNs, index++, m <= 60 ? 25.0 : 4.0);
      if (m == 60) row.event = {true, 0, 1, 0.96, 3};
      ASSERT_TRUE(w.push(0, row));
      (void)w.write_pending();
    }
    for (int i = 0; i < 10; ++i) ASSERT_TRUE(w.push(1, history_row(1, now_ - (100 - i) * kSecondNs, 1 + i, 1.0)));
    (void)w.write_pending();
    (void)w.age(now_);
  }
  static void TearDownTestSuite() { delete dir_; }

  static torsion::test::RunResult trend(std::vector<std::string> args) {
    args.insert(args.begin(), kTrend);
    return torsion::test::run(args);
  }
  static std::vector<json> json_rows(const std::vector<std::string>& args) {
    const auto r = trend(args);
    EXPECT_EQ(r.status, 0) << r.err;
    std::vector<json> out;
    for (const auto& l : lines(r.out)) out.push_back(json::parse(l));
    return out;
  }

  static inline TempDir* dir_ = nullptr;
  static inline std::int64_t now_ = 0;
};

}  // namespace

TEST_F(TorsionTrend, JsonListsWindowsAndAgedHoursOldestFirst) {
  const auto rows = json_rows({"--state-dir", dir_->path(), "--json"});
  std::size_t windows = 0, hours = 0;
  std::int64_t last = 0;
  for (const auto& r : rows) {
    EXPECT_GE(r.at("t_ns").get<std::int64_t>(), last);
    last = r.at("t_ns").get<std::int64_t>();
    ASSERT_EQ(r.at("time").get<std::string>().size(), 24U) << r;  // 2026-12-18T16:10:05.250Z
    if (r.at("resolution") == "window") {
      ++windows;
      EXPECT_FALSE(r.contains("inner_race_score_db_min")) << "a window has no min/max";
      EXPECT_TRUE(r.contains("diagnosis"));
    } else {
      ++hours;
      EXPECT_EQ(r.at("resolution"), "hour");
      EXPECT_EQ(r.at("channel"), "carrier");
      EXPECT_DOUBLE_EQ(r.at("inner_race_score_db_min").get<double>(), 3.0);
      EXPECT_DOUBLE_EQ(r.at("inner_race_score_db").get<double>(), 3.0);
      EXPECT_GE(r.at("windows").get<int>(), 1);
    }
  }
  EXPECT_EQ(windows, 190U);
  EXPECT_GE(hours, 24U);
  EXPECT_LE(hours, 25U);
}

TEST_F(TorsionTrend, ChannelAndTimeFilters) {
  const auto aux = json_rows({"--state-dir", dir_->path(), "--channel", "aux"});
  ASSERT_EQ(aux.size(), 10U);
  for (const auto& r : aux) EXPECT_EQ(r.at("channel"), "aux");

  const auto recent = json_rows({"--state-dir", dir_->path(), "--channel", "carrier", "--since", "-2h"});
  EXPECT_GE(recent.size(), 119U);
  EXPECT_LE(recent.size(), 121U);

  const std::int64_t from = now_ - 90 * 60 * kSecondNs, to = now_ - 30 * 60 * kSecondNs;
  const auto between = json_rows({"--state-dir", dir_->path(), "--channel", "carrier", "--since", iso(from),
                                  "--until", iso(to)});
  EXPECT_GE(between.size(), 59U);
  EXPECT_LE(between.size(), 61U);
  for (const auto& r : between) {
    EXPECT_GE(r.at("t_ns").get<std::int64_t>(), from / kSecondNs * kSecondNs);
    EXPECT_LT(r.at("t_ns").get<std::int64_t>(), to);
  }
}

TEST_F(TorsionTrend, CsvHasAHeaderAndOneLinePerRow) {
  const auto r = trend({"--state-dir", dir_->path(), "--csv", "--channel", "aux"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto l = lines(r.out);
  ASSERT_EQ(l.size(), 11U);
  EXPECT_TRUE(l[0].starts_with("resolution,t_ns,time,channel,windows,window_index,")) << l[0];
  EXPECT_NE(l[0].find(",inner_race_score_db,inner_race_score_db_min,inner_race_score_db_max,"), std::string::npos);
  const auto commas = std::count(l[0].begin(), l[0].end(), ',');
  for (std::size_t i = 1; i < l.size(); ++i) {
    EXPECT_EQ(std::count(l[i].begin(), l[i].end(), ','), commas) << l[i];
    EXPECT_TRUE(l[i].starts_with("window,")) << l[i];
  }
}

TEST_F(TorsionTrend, EventsWithTheirReason) {
  const auto events = json_rows({"--state-dir", dir_->path(), "--events", "--channel", "carrier"});
  ASSERT_EQ(events.size(), 2U);
  EXPECT_EQ(events[0].at("kind"), "start");
  EXPECT_EQ(events[1].at("kind"), "health");
  EXPECT_EQ(events[1].at("state"), "inner_race");
  EXPECT_EQ(events[1].at("reason"), "healthy -> inner_race after 3 confirming windows (confidence 0.96)");
  const auto csv = trend({"--state-dir", dir_->path(), "--events", "--csv"});
  EXPECT_EQ(lines(csv.out).size(), 4U) << csv.out;  // header, 2 starts, 1 health change
}

TEST_F(TorsionTrend, PlotDrawsScoresKurtosisAndSpeedWithTheAlarmMarked) {
  TempDir plots;
  const auto r = trend({"--state-dir", dir_->path(), "--channel", "carrier", "--plot", plots.path()});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << "--plot alone prints no rows";
  for (const char* name : {"carrier-scores.svg", "carrier-kurtosis.svg", "carrier-speed.svg"}) {
    const std::string svg = torsion::test::read_file(plots.file(name));
    EXPECT_NE(svg.find("<svg"), std::string::npos) << name;
    EXPECT_NE(svg.find("inner_race"), std::string::npos) << name << ": the alarm is marked";
  }
  EXPECT_FALSE(std::filesystem::exists(plots.file("aux-scores.svg")));
}

TEST_F(TorsionTrend, FindsTheDatabaseFromTheDaemonConfig) {
  TempDir cfgdir;
  std::ifstream in(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  json doc = json::parse(in);
  doc["state_dir"] = dir_->path();
  torsion::test::write_file(cfgdir.file("torsiond.json"), doc.dump());
  EXPECT_EQ(json_rows({"--config", cfgdir.file("torsiond.json"), "--channel", "aux"}).size(), 10U);

  doc["history"] = {{"full_resolution_days", 0}};
  torsion::test::write_file(cfgdir.file("bad.json"), doc.dump());
  const auto bad = trend({"--config", cfgdir.file("bad.json")});
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("/history/full_resolution_days"), std::string::npos) << bad.err;
}

TEST_F(TorsionTrend, ErrorsSayWhatAndExitTwo) {
  TempDir empty;
  const auto missing = trend({"--state-dir", empty.path()});
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no history database at " + empty.file("history.sqlite")), std::string::npos)
      << missing.err;

  const auto channel = trend({"--state-dir", dir_->path(), "--channel", "nosuch"});
  EXPECT_EQ(channel.status, 2);
  EXPECT_NE(channel.err.find("no channel \"nosuch\""), std::string::npos) << channel.err;
  EXPECT_NE(channel.err.find("(channels: carrier, aux)"), std::string::npos) << channel.err;

  const auto time = trend({"--state-dir", dir_->path(), "--since", "yesterday"});
  EXPECT_EQ(time.status, 2);
  EXPECT_NE(time.err.find("--since: \"yesterday\" is not a time"), std::string::npos) << time.err;
  for (const char* bad : {"2026-02-30", "2026-12-18T25:00", "-5y", "2026-12-18T10:00+1", "-h"})
    EXPECT_EQ(trend({"--state-dir", dir_->path(), "--until", bad}).status, 2) << bad;
  EXPECT_EQ(trend({"--state-dir", dir_->path(), "--since", "-1h", "--until", "-2h"}).status, 2);
  EXPECT_EQ(trend({"--state-dir", dir_->path(), "--since", "2026-12-18 10:00:00.5+01:00"}).status, 0);

  torsion::test::write_file(empty.file("history.sqlite"), "");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(empty.file("history.sqlite").c_str(), &db), SQLITE_OK);
  sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  const auto foreign = trend({"--state-dir", empty.path()});
  EXPECT_EQ(foreign.status, 2);
  EXPECT_NE(foreign.err.find("not a torsion history database"), std::string::npos) << foreign.err;

  EXPECT_EQ(trend({"--state-dir", dir_->path(), "--json", "--csv"}).status, 2);
  EXPECT_EQ(trend({"--state-dir", dir_->path(), "--config", "x.json"}).status, 2);
}
