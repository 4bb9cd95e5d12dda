// SPDX-License-Identifier: Apache-2.0
// What the systemd watchdog covers (issue 14; docs/operations.md, "Watchdog"): torsiond's threads,
// not its inputs. torsiond runs against a fake service manager (NOTIFY_SOCKET, WATCHDOG_USEC) with
// the test_stall source behind the shipped config's channel:
//  - silent (read() returns every timeout with no data): the source is logged as stalled and the
//    WATCHDOG=1 pings go on well past watchdog_stall_s;
//  - hung (read() stops returning): the pings stop within watchdog_stall_s and the log says why.
#include <signal.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "process.hpp"

using nlohmann::json;
using torsion::test::Child;
using torsion::test::NotifySocket;
using torsion::test::TempDir;
using torsion::test::write_file;
using namespace std::chrono_literals;

namespace {

constexpr double kStallLimitS = 1.0;  // watchdog_stall_s (its minimum)

// The shipped config with its source replaced by test_stall (DDS in a partition of its own, on
// loopback; scripts/test runs ctest in a private network namespace).
json stall_config(const std::string& tag, const json& options) {
  std::ifstream in(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  json doc = json::parse(in);
  doc["plugin_dir"] = TORSION_TEST_PLUGIN_DIR;
  doc["watchdog_stall_s"] = kStallLimitS;
  doc["sources"][0]["plugin"] = "test_stall";
  doc["sources"][0]["options"] = options;
  doc["channels"][0]["input"] = "ias";
  doc["channels"][0].erase("encoder");
  doc["dds"]["network"] = "loopback";
  doc["dds"]["partition"] = "torsiond-wd-" + tag + "-" + std::to_string(::getpid());
  return doc;
}

struct Daemon {
  TempDir dir;
  NotifySocket notify{dir.file("notify.sock")};
  std::unique_ptr<Child> child;

  explicit Daemon(const json& config) {
    write_file(dir.file("torsiond.json"), config.dump(2));
    // WatchdogSec = 0.4 s: a ping is due every 0.2 s.
    child = std::make_unique<Child>(
        std::vector<std::string>{TORSIOND_PATH, "--config", dir.file("torsiond.json")},
        std::vector<std::string>{"NOTIFY_SOCKET=" + notify.path(), "JOURNAL_STREAM=", "WATCHDOG_USEC=400000",
                                 "WATCHDOG_PID="},
        dir);
  }
  // Pings received in `span`.
  int pings_within(std::chrono::milliseconds span) {
    int n = 0;
    const auto end = std::chrono::steady_clock::now() + span;
    while (std::chrono::steady_clock::now() < end)
      if (notify.wait_for("WATCHDOG=1", 50ms)) ++n;
    return n;
  }
  void stop() {
    child->signal(SIGTERM);
    // A hung plugin thread is abandoned after stop_grace (3 s); the daemon still exits 0.
    EXPECT_EQ(child->wait(10s).value_or(-1), 0) << child->err();
  }
};

}  // namespace

TEST(TorsiondWatchdog, ASilentSourceKeepsThePingsGoing) {
  Daemon d(stall_config("silent", json::object()));
  ASSERT_TRUE(d.notify.wait_for("READY=1", 30s)) << d.child->err();
  // Past the source's stall time (2 s) and three stall limits.
  const int pings = d.pings_within(4s);
  EXPECT_GE(pings, 8) << "a silent source must not stop the watchdog\n" << d.child->err();
  const std::string log = d.child->err();
  EXPECT_NE(log.find("source 'sim0': no data for"), std::string::npos) << log;
  EXPECT_EQ(log.find("no more watchdog pings"), std::string::npos) << log;
  d.stop();
}

TEST(TorsiondWatchdog, AHungPluginCallStopsThePings) {
  // 20 reads of 50 ms: hangs about 1 s after start.
  Daemon d(stall_config("hung", {{"hang_after_reads", 20}}));
  ASSERT_TRUE(d.notify.wait_for("READY=1", 30s)) << d.child->err();
  // Hung by ~1 s, judged hung after 1 s more: no ping in the second half of a 6 s span.
  d.pings_within(3s);
  EXPECT_EQ(d.pings_within(3s), 0) << d.child->err();
  const std::string log = d.child->err();
  EXPECT_NE(log.find("source plugin call has not returned for"), std::string::npos) << log;
  EXPECT_TRUE(d.child->running()) << "the daemon itself does not exit: systemd kills it after WatchdogSec";
  d.stop();
}
