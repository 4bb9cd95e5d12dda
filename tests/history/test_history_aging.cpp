// SPDX-License-Identifier: Apache-2.0
// Data aging (docs/history.md, daemon/history/aging.hpp): windows older than full_resolution_days
// become hourly rows whose min/mean/max match a naive computation over the same windows; hours
// older than aggregate_months go; a late window merges into its hour; the file stops growing.
#include <sys/stat.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <vector>

#include "daemon/history/aging.hpp"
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

constexpr std::int64_t kT0 = 1'798'761'600 * kSecondNs;  // 2027-01-01T00:00:00Z, an hour boundary
constexpr std::int64_t kMinuteNs = 60 * kSecondNs;

double score_of(std::int64_t i) { return static_cast<double>((i * 7919) % 97) / 4.0; }

// Rows every `step_ns` from kT0 for `count` rows, an hour's worth per transaction (the writer ages
// as window time passes, as in the daemon). Returns the time of the last row.
std::int64_t write_rows(HistoryWriter& w, std::int64_t first, std::int64_t count, std::int64_t step_ns) {
  std::int64_t t = 0;
  for (std::int64_t i = first; i < first + count; ++i) {
    t = kT0 + i * step_ns;
    EXPECT_TRUE(w.push(0, history_row(0, t, static_cast<std::uint64_t>(i + 1), score_of(i))));
    if ((i + 1) % 32 == 0) (void)w.write_pending();
  }
  (void)w.write_pending();
  return t;
}

struct HourRow {
  std::int64_t windows = 0;
  double min = 0, mean = 0, max = 0;
};

struct Read {
  std::vector<std::int64_t> window_t;
  std::map<std::int64_t, HourRow> hours;
};

Read read(const std::string& dir) {
  HistoryReader reader(history_path(dir));
  Read r;
  reader.rows({}, [&](std::span<const FieldValue> v) {
    const std::int64_t t = v[field_index("t_ns")].integer;
    if (v[field_index("resolution")].text == "window") {
      r.window_t.push_back(t);
      return;
    }
    r.hours[t] = {v[field_index("windows")].integer, v[field_index("inner_race_score_db_min")].real,
                  v[field_index("inner_race_score_db")].real, v[field_index("inner_race_score_db_max")].real};
  });
  return r;
}

std::int64_t file_size(const std::string& path) {
  struct stat st{};
  return ::stat(path.c_str(), &st) == 0 ? static_cast<std::int64_t>(st.st_size) : 0;
}

}  // namespace

TEST(HistoryAging, OldWindowsBecomeHourlyMinMeanMaxAndOldHoursGo) {
  TempDir dir;
  HistoryConfig cfg;
  cfg.full_resolution_days = 7;
  cfg.aggregate_months = 1;
  constexpr std::int64_t kStep = 10 * kMinuteNs;  // 6 windows an hour
  constexpr std::int64_t kRows = 40 * 24 * 6;     // 40 days
  std::int64_t now = 0;
  {
    HistoryWriter w(dir.path(), cfg, {"carrier"});
    now = write_rows(w, 0, kRows, kStep);
    (void)w.age(now);
  }
  const AgingCutoffs cut = aging_cutoffs(cfg, now);
  EXPECT_EQ(cut.windows_before_ns % kHourNs, 0);
  const Read r = read(dir.path());

  // Naive oracle: every generated window, by hour.
  std::map<std::int64_t, std::vector<double>> by_hour;
  std::int64_t kept = 0;
  for (std::int64_t i = 0; i < kRows; ++i) {
    const std::int64_t t = kT0 + i * kStep;
    if (t >= cut.windows_before_ns) ++kept;
    else if (t / kHourNs * kHourNs >= cut.hourly_before_ns) by_hour[t / kHourNs * kHourNs].push_back(score_of(i));
  }
  EXPECT_EQ(static_cast<std::int64_t>(r.window_t.size()), kept);
  EXPECT_GE(*std::min_element(r.window_t.begin(), r.window_t.end()), cut.windows_before_ns);
  ASSERT_EQ(r.hours.size(), by_hour.size());
  for (const auto& [hour, scores] : by_hour) {
    const auto it = r.hours.find(hour);
    ASSERT_NE(it, r.hours.end()) << "hour " << hour;
    EXPECT_EQ(it->second.windows, 6);
    EXPECT_DOUBLE_EQ(it->second.min, *std::min_element(scores.begin(), scores.end()));
    EXPECT_DOUBLE_EQ(it->second.max, *std::max_element(scores.begin(), scores.end()));
    EXPECT_NEAR(it->second.mean, std::accumulate(scores.begin(), scores.end(), 0.0) / 6.0, 1e-12);
  }
  EXPECT_GE(r.hours.begin()->first, now - kMonthNs) << "nothing older than aggregate_months";
}

TEST(HistoryAging, ALateWindowMergesIntoItsHour) {
  TempDir dir;
  HistoryConfig cfg;
  cfg.full_resolution_days = 1;
  cfg.aggregate_months = 1;
  HistoryWriter w(dir.path(), cfg, {"carrier"});
  const std::int64_t now = write_rows(w, 0, 3 * 24 * 6, 10 * kMinuteNs);  // 3 days
  (void)w.age(now);
  const HourRow before = read(dir.path()).hours.at(kT0 + 5 * kHourNs);
  ASSERT_TRUE(w.push(0, history_row(0, kT0 + 5 * kHourNs + 7 * kMinuteNs, 999, 100.0)));
  (void)w.write_pending();
  (void)w.age(now);
  const HourRow after = read(dir.path()).hours.at(kT0 + 5 * kHourNs);
  EXPECT_EQ(after.windows, before.windows + 1);
  EXPECT_DOUBLE_EQ(after.max, 100.0);
  EXPECT_DOUBLE_EQ(after.min, before.min);
  EXPECT_NEAR(after.mean, (before.mean * static_cast<double>(before.windows) + 100.0) / static_cast<double>(after.windows),
              1e-12);
}

TEST(HistoryAging, WithoutAggregatesOldWindowsAndEventsAreDeleted) {
  TempDir dir;
  HistoryConfig cfg;
  cfg.full_resolution_days = 2;
  cfg.aggregate_months = 0;
  HistoryWriter w(dir.path(), cfg, {"carrier"});
  const std::int64_t now = write_rows(w, 0, 5 * 24 * 6, 10 * kMinuteNs);  // 5 days; the start event at kT0
  (void)w.age(now);
  const Read r = read(dir.path());
  EXPECT_TRUE(r.hours.empty());
  EXPECT_GE(r.window_t.front(), aging_cutoffs(cfg, now).windows_before_ns);
  EXPECT_TRUE(HistoryReader(history_path(dir.path())).events({}).empty()) << "the start event aged out with its window";
}

// 90 days at a window a minute, 3 days kept whole and a month of hours: once the periods are
// full, the file stays the same size (deleted pages are reused), far below keeping everything.
TEST(HistoryAging, TheFileSizeStaysBounded) {
  TempDir dir;
  HistoryConfig cfg;
  cfg.full_resolution_days = 3;
  cfg.aggregate_months = 1;
  const std::string path = history_path(dir.path());
  constexpr std::int64_t kDay = 24 * 60;
  std::int64_t next = 0;
  const auto write_days = [&](std::int64_t days) {  // then the writer closes: the WAL is checkpointed
    HistoryWriter w(dir.path(), cfg, {"carrier"});
    (void)write_rows(w, next, days * kDay, kMinuteNs);
    next += days * kDay;
  };
  write_days(3);
  const double bytes_per_window = static_cast<double>(file_size(path)) / static_cast<double>(3 * kDay);
  std::vector<std::int64_t> sizes;  // at days 18, 33, 48, 63, 78, 93
  for (int k = 0; k < 6; ++k) {
    write_days(15);
    sizes.push_back(file_size(path));
  }
  const auto [lo, hi] = std::minmax_element(sizes.begin() + 2, sizes.end());
  EXPECT_LT(static_cast<double>(*hi), 1.10 * static_cast<double>(*lo)) << "from day 48 on the size is flat";
  const double everything = bytes_per_window * static_cast<double>(next);
  EXPECT_LT(static_cast<double>(sizes.back()), 0.15 * everything)
      << "3 days of windows and a month of hours, not every window: " << sizes.back() << " bytes";
}
