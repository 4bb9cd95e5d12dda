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
