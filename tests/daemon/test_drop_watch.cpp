// SPDX-License-Identifier: Apache-2.0
// Issue 13, item 3c: sustained drops reach the log at warning level, with counts, at most once per
// period for each source or channel.
#include <gtest/gtest.h>

#include "daemon/app/drop_watch.hpp"

using torsion::daemon::app::DropWatch;
using torsion::daemon::pipeline::StatusSnapshot;
using namespace std::chrono_literals;

namespace {

StatusSnapshot snapshot(std::uint64_t queue_overrun, std::uint64_t ring_overrun) {
  StatusSnapshot s;
  s.sources.resize(1);
  s.sources[0].name = "sim";
  s.sources[0].input_rate_hz = 8.2e6;
  s.sources[0].drops = {{"unrouted_channel", 0}, {"queue_overrun", queue_overrun}};
  s.channels.resize(1);
  s.channels[0].name = "carrier";
  s.channels[0].input_rate_hz = 4.1e6;
  s.channels[0].drops = {{"ring_overrun_newest", ring_overrun}};
  return s;
}

}  // namespace

TEST(DropWatch, Issue13SustainedDropsAreWarnedWithCountsOncePerPeriod) {
  DropWatch w(10s);
  const auto t0 = std::chrono::steady_clock::time_point{} + 1h;
  EXPECT_TRUE(w.update(snapshot(0, 0), t0).empty());  // nothing lost: silent
  auto lines = w.update(snapshot(1'500'000, 20), t0 + 1s);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("source 'sim': 1500000 samples dropped (queue_overrun 1500000), 1500000 since start, "
                          "input 8.2e+06 samples/s"),
            std::string::npos)
      << lines[0];
  EXPECT_NE(lines[1].find("channel 'carrier': 20 samples dropped (ring_overrun_newest 20)"), std::string::npos)
      << lines[1];
  EXPECT_NE(lines[1].find("0 window(s) analysed"), std::string::npos) << lines[1];
  EXPECT_TRUE(w.update(snapshot(2'000'000, 20), t0 + 5s).empty());  // within the period: held back
  lines = w.update(snapshot(3'000'000, 20), t0 + 12s);                // counted since the last warning
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("1500000 samples dropped in the last 11 s (queue_overrun 1500000), 3000000 since start"),
            std::string::npos)
      << lines[0];
  EXPECT_TRUE(w.update(snapshot(3'000'000, 20), t0 + 30s).empty());  // stopped dropping: silent again
}
