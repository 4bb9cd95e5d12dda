// SPDX-License-Identifier: Apache-2.0
// End to end on loopback: torsiond on the embedded virtual gearbox (configs/torsiond.json: an
// inner-race fault on a planet bearing) → DDS → torsion-sub sees inner_race within a bounded
// number of windows, Status reports the channel, and SIGINT stops the daemon cleanly.
#include <gtest/gtest.h>

#include "torsiond_process.hpp"

namespace {

using torsion::daemon::dds::test::Daemon;
using torsion::daemon::dds::test::run_sub;

// The shipped config starts healthy and the spall appears at 60 s (docs/model.md, "A fault that
// develops"); here the inner-race spall is there from the start, so the first windows show it.
TEST(EndToEnd, SubscriberSeesTheSeededInnerRaceFault) {
  Daemon daemon([](nlohmann::json& doc) {
    auto& options = doc["sources"][0]["options"];
    options.erase("faults");
    options["fault"] = "inner";
    options["planet"] = 1;
  });
  ASSERT_TRUE(daemon.started());
  const std::string where = daemon.where();
  // A window is 65536 samples at ~22 kHz with a hop of half of it: ~1.5 s per window.
  const auto indicators = run_sub("--topic indicators --count 8 --timeout 90" + where);
  const auto status = run_sub("--topic status --count 1 --timeout 10" + where);
  const int wstatus = daemon.stop();

  ASSERT_EQ(indicators.size(), 8U) << "torsiond published fewer than 8 windows in 90 s";
  int inner = 0;
  std::uint64_t last_index = 0;
  for (const auto& j : indicators) {
    EXPECT_EQ(j["channel"], "carrier");
    EXPECT_GT(j["window_index"].get<std::uint64_t>(), last_index);  // in order, none twice
    last_index = j["window_index"];
    EXPECT_GT(j["carrier_speed_hz"].get<double>(), 1.0);
    if (j["diagnosis"]["state"] == "inner_race") ++inner;
  }
  EXPECT_GE(inner, 6) << "inner_race in only " << inner << " of 8 windows";
  ASSERT_EQ(status.size(), 1U);
  ASSERT_EQ(status[0]["channels"].size(), 1U);
  EXPECT_EQ(status[0]["channels"][0]["name"], "carrier");
  // The newest Status may predate the 8th window by up to a status period (0.5 s).
  EXPECT_GE(status[0]["channels"][0]["windows"].get<std::uint64_t>(), 7U);
  EXPECT_GT(status[0]["published"].get<std::uint64_t>(), 8U);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << "torsiond exit status " << wstatus;
}

// A ring forced to overrun: the gearbox runs 10x faster (219 k edges/s) into a 1024-sample ring that
// the analysis thread cannot drain while it analyses a window (~5-10 ms: 1100-2200 edges). Every
// eviction is counted and reaches a subscriber of Status by its reason; the windows that lost data
// are skipped by the gap policy and counted too, and the daemon keeps publishing.
TEST(EndToEnd, StatusShowsTheDropsOfAnOverrunRing) {
  Daemon daemon([](nlohmann::json& doc) {
    doc["sources"][0]["options"]["speed_factor"] = 10.0;
    doc["channels"][0]["ring"] = {{"capacity", 1024}, {"overrun", "drop_oldest"}};
  });
  ASSERT_TRUE(daemon.started());
  // The first Status samples may come before any window: wait until a few have been analysed.
  std::vector<nlohmann::json> status;
  for (int attempt = 0; attempt < 40; ++attempt) {
    status = run_sub("--topic status --count 1 --timeout 10" + daemon.where());
    if (status.size() == 1 && status[0]["channels"].size() == 1 &&
        status[0]["channels"][0]["windows_skipped"].get<std::uint64_t>() +
                status[0]["channels"][0]["windows"].get<std::uint64_t>() >= 3)
      break;
    sleep(1);
  }
  const int wstatus = daemon.stop();
  ASSERT_EQ(status.size(), 1U) << "no Status sample";
  const auto& ch = status[0]["channels"][0];
  ASSERT_TRUE(ch["drops"].contains("ring_overrun_oldest")) << ch.dump();
  EXPECT_GT(ch["drops"]["ring_overrun_oldest"].get<std::uint64_t>(), 0U) << "Status shows no ring_overrun_oldest drops: " << ch.dump();
  EXPECT_EQ(ch["ring_capacity"], 1024U);
  EXPECT_GT(ch["windows_skipped"].get<std::uint64_t>(), 0U) << ch.dump();
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << "torsiond exit status " << wstatus;
}

}  // namespace
