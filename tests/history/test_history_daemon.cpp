// SPDX-License-Identifier: Apache-2.0
// torsiond end to end on the virtual gearbox: every window it analyses lands in
// <state_dir>/history.sqlite; torsion-trend --channel carrier --json lists them while the daemon
// runs (the reader does not block it), and after a SIGKILL every window it had listed is still
// there, the file intact; a clean stop and a restart append to the same history.
#include <signal.h>
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "process.hpp"

using nlohmann::json;
using torsion::test::Child;
using torsion::test::TempDir;
using namespace std::chrono_literals;

namespace {

json test_config(const std::string& state_dir, const std::string& tag) {
  std::ifstream in(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  json doc = json::parse(in);
  doc["state_dir"] = state_dir;
  doc["status_period_s"] = 0.2;
  doc["dds"]["network"] = "loopback";
  doc["dds"]["partition"] = "history-test-" + tag + "-" + std::to_string(::getpid());
  return doc;
}

std::vector<json> trend_rows(const std::string& config) {
  const auto r = torsion::test::run({TORSION_TREND_PATH, "--config", config, "--channel", "carrier", "--json"});
  std::vector<json> rows;
  if (r.status != 0) return rows;  // no database yet (before the first window)
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) rows.push_back(json::parse(l));
  return rows;
}

std::vector<json> wait_for_rows(const std::string& config, std::size_t n, std::chrono::seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<json> rows;
  while ((rows = trend_rows(config)).size() < n && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(300ms);
  return rows;
}

std::string integrity(const std::string& path) {
  sqlite3* db = nullptr;
  if (sqlite3_open(path.c_str(), &db) != SQLITE_OK) return "cannot open";
  sqlite3_stmt* s = nullptr;
  std::string out = "no answer";
  if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr) == SQLITE_OK && sqlite3_step(s) == SQLITE_ROW)
    out = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

void expect_consecutive_windows(const std::vector<json>& rows) {
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].at("resolution"), "window");
    EXPECT_EQ(rows[i].at("window_index").get<std::size_t>(), i + 1) << rows[i];
    EXPECT_TRUE(rows[i].contains("inner_race_score_db")) << rows[i];
    EXPECT_TRUE(rows[i].contains("kurtosis_med")) << rows[i];
    EXPECT_NEAR(rows[i].at("mean_speed_rad_s").get<double>(), 27.5, 2.0) << "the carrier at ~4.4 Hz";
    EXPECT_TRUE(rows[i].contains("health")) << rows[i];
  }
}

}  // namespace

TEST(HistoryDaemon, TorsionTrendListsTheWindowsOfARunAndTheyOutliveSigkill) {
  TempDir dir;
  const std::string config = dir.file("torsiond.json");
  torsion::test::write_file(config, test_config(dir.file("state"), "kill").dump(2));
  Child daemon({TORSIOND_PATH, "--config", config}, {"NOTIFY_SOCKET=", "JOURNAL_STREAM="}, dir);
  const auto listed = wait_for_rows(config, 4, 60s);
  ASSERT_GE(listed.size(), 4U) << daemon.err();
  expect_consecutive_windows(listed);
  daemon.signal(SIGKILL);
  ASSERT_TRUE(daemon.wait(5s).has_value());

  const auto after = trend_rows(config);
  EXPECT_GE(after.size(), listed.size()) << "a window torsion-trend had listed is gone";
  expect_consecutive_windows(after);
  EXPECT_EQ(integrity(dir.file("state/history.sqlite")), "ok");
  const auto events = torsion::test::run({TORSION_TREND_PATH, "--config", config, "--events"});
  EXPECT_NE(events.out.find("\"kind\":\"start\""), std::string::npos) << events.out << events.err;
}

TEST(HistoryDaemon, ACleanStopKeepsEveryWindowAndARestartAppends) {
  TempDir dir;
  const std::string config = dir.file("torsiond.json");
  torsion::test::write_file(config, test_config(dir.file("state"), "term").dump(2));
  std::size_t first_run = 0;
  for (int run = 0; run < 2; ++run) {
    Child daemon({TORSIOND_PATH, "--config", config}, {"NOTIFY_SOCKET=", "JOURNAL_STREAM="}, dir);
    ASSERT_GE(wait_for_rows(config, first_run + 2, 60s).size(), first_run + 2) << daemon.err();
    daemon.signal(SIGTERM);
    ASSERT_EQ(daemon.wait(10s).value_or(-1), 0) << daemon.err();
    const std::string log = daemon.err();
    EXPECT_NE(log.find("history: " + dir.file("state/history.sqlite")), std::string::npos) << log;
    if (run == 0) first_run = trend_rows(config).size();
  }
  const auto rows = trend_rows(config);
  EXPECT_GE(rows.size(), first_run + 2);
  EXPECT_EQ(rows[first_run].at("window_index"), 1) << "the second run numbers from 1 again";
  const auto events = torsion::test::run({TORSION_TREND_PATH, "--config", config, "--events", "--csv"});
  std::size_t starts = 0;
  for (std::size_t p = 0; (p = events.out.find(",start,", p)) != std::string::npos; ++p) ++starts;
  EXPECT_EQ(starts, 2U) << events.out;
}
