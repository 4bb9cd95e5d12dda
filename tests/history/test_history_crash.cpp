// SPDX-License-Identifier: Apache-2.0
// kill -9 recovery (docs/history.md, "Crash safety"): a process writing windows through the real
// writer is killed with SIGKILL at a few moments; on reopening, every window it reported
// committed is there (at most the one in flight beyond), the database passes integrity_check,
// and a new writer appends to it.
#include <signal.h>
#include <sqlite3.h>

#include <gtest/gtest.h>

#include <chrono>
#include <sstream>
#include <string>
#include <thread>

#include "daemon/history/schema.hpp"
#include "process.hpp"

using torsion::test::Child;
using torsion::test::TempDir;
using namespace std::chrono_literals;

namespace {

// The last complete line of the child's stdout as a number (0 when none).
std::uint64_t last_reported(const std::string& out) {
  std::istringstream in(out);
  std::string line, last;
  while (std::getline(in, line))
    if (in.good() || out.ends_with("\n")) last = line;
  return last.empty() ? 0 : std::stoull(last);
}

struct DbFacts {
  std::int64_t windows = 0, max_index = 0, min_index = 0;
  std::string integrity;
};

DbFacts inspect(const std::string& path) {
  sqlite3* db = nullptr;
  DbFacts f;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*), max(window_index), min(window_index) FROM windows", -1, &s, nullptr);
  if (sqlite3_step(s) == SQLITE_ROW) {
    f.windows = sqlite3_column_int64(s, 0);
    f.max_index = sqlite3_column_int64(s, 1);
    f.min_index = sqlite3_column_int64(s, 2);
  }
  sqlite3_finalize(s);
  sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr);
  if (sqlite3_step(s) == SQLITE_ROW) f.integrity = reinterpret_cast<const char*>(sqlite3_column_text(s, 0));
  sqlite3_finalize(s);
  sqlite3_close(db);
  return f;
}

}  // namespace

TEST(HistoryCrash, SigkillLosesAtMostTheWindowInFlight) {
  TempDir state;
  const std::string path = torsion::daemon::history::history_path(state.path());
  std::uint64_t next = 1;
  for (const int wanted : {50, 400, 1500}) {  // kills at different points in the file's life
    TempDir logs;
    Child child({HISTORY_CRASH_WRITER, state.path(), std::to_string(next)}, {}, logs);
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (last_reported(child.out()) < next + static_cast<std::uint64_t>(wanted) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(2ms);
    child.signal(SIGKILL);
    ASSERT_TRUE(child.wait(5s).has_value());
    const std::uint64_t reported = last_reported(child.out());
    ASSERT_GE(reported, next + static_cast<std::uint64_t>(wanted)) << child.err();

    const DbFacts f = inspect(path);
    EXPECT_EQ(f.integrity, "ok");
    EXPECT_EQ(f.min_index, 1);
    EXPECT_GE(f.max_index, static_cast<std::int64_t>(reported)) << "a window reported committed is lost";
    EXPECT_LE(f.max_index, static_cast<std::int64_t>(reported) + 1) << "more than the window in flight";
    EXPECT_EQ(f.windows, f.max_index) << "every window from 1 on, none twice";
    next = static_cast<std::uint64_t>(f.max_index) + 1;  // the next run continues the numbering
  }
}
