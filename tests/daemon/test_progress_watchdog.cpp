// SPDX-License-Identifier: Apache-2.0
// The watchdog gate: pings are allowed only while the progress counter moved within the limit.
#include "daemon/app/progress_watchdog.hpp"

#include <gtest/gtest.h>

using torsion::daemon::app::ProgressWatchdog;
using namespace std::chrono_literals;

TEST(ProgressWatchdog, HealthyWhileProgressAdvances) {
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(10s, 0, t0);
  for (int i = 1; i <= 100; ++i) EXPECT_TRUE(w.update(static_cast<std::uint64_t>(i), t0 + i * 5s));
}

TEST(ProgressWatchdog, StallsAfterTheLimitAndRecovers) {
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(10s, 42, t0);
  EXPECT_TRUE(w.update(42, t0 + 9s));
  EXPECT_TRUE(w.update(42, t0 + 10s)) << "the limit itself is still healthy";
  EXPECT_FALSE(w.update(42, t0 + 10s + 1ms));
  EXPECT_EQ(w.since_advance(t0 + 12s), 12s);
  EXPECT_FALSE(w.update(42, t0 + 60s));
  EXPECT_TRUE(w.update(43, t0 + 61s)) << "any change counts as progress";
  EXPECT_TRUE(w.update(43, t0 + 71s));
  EXPECT_FALSE(w.update(43, t0 + 72s));
}

TEST(ProgressWatchdog, CounterWrapOrResetCountsAsProgress) {
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(1s, 1000, t0);
  EXPECT_TRUE(w.update(3, t0 + 900ms));
  EXPECT_TRUE(w.update(3, t0 + 1900ms));
  EXPECT_FALSE(w.update(3, t0 + 2s));
}

// Issue 14: the watchdog covers torsiond's threads, not its inputs. A plugin read() that does not
// return is a hung thread even while the analysis threads keep the progress counter moving.
TEST(ProgressWatchdog, AHungPluginCallStopsThePingsWhileAnalysisProgresses) {
  using Verdict = ProgressWatchdog::Verdict;
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(10s, 0, t0);
  EXPECT_EQ(w.judge(1, 50ms, t0 + 1s), Verdict::progressing) << "a read() waiting for its timeout";
  EXPECT_EQ(w.judge(2, 10s, t0 + 2s), Verdict::progressing) << "the limit itself is still healthy";
  EXPECT_EQ(w.judge(3, 10s + 1ms, t0 + 3s), Verdict::plugin_call_hung);
  EXPECT_EQ(w.judge(4, 0s, t0 + 4s), Verdict::progressing) << "the call returned: pings resume";
}

TEST(ProgressWatchdog, ASilentSourceKeepsThePingsGoing) {
  // Silent: read() returns every timeout with no data, so no call lasts long and analysis cycles.
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(10s, 0, t0);
  for (int i = 1; i <= 600; ++i)
    EXPECT_EQ(w.judge(static_cast<std::uint64_t>(i), 50ms, t0 + i * 100ms), ProgressWatchdog::Verdict::progressing);
}

TEST(ProgressWatchdog, AStalledAnalysisIsReportedFirst) {
  const auto t0 = ProgressWatchdog::Clock::time_point{} + 1h;
  ProgressWatchdog w(1s, 7, t0);
  EXPECT_EQ(w.judge(7, 5s, t0 + 2s), ProgressWatchdog::Verdict::analysis_stalled);
}
