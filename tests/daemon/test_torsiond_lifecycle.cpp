// SPDX-License-Identifier: Apache-2.0
// torsiond's service lifecycle against a fake service manager: a unix datagram socket bound by
// the test and passed as NOTIFY_SOCKET. READY=1 after start; WATCHDOG=1 pings with WATCHDOG_USEC;
// SIGTERM/SIGINT → STOPPING=1 and exit 0 within 2 s; SIGHUP with an invalid file keeps running
// with the old config; SIGHUP with a valid file restarts the parts.
#include <signal.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"

using nlohmann::json;
using torsion::test::Child;
using torsion::test::NotifySocket;
using torsion::test::TempDir;
using torsion::test::write_file;
using namespace std::chrono_literals;

namespace {

const std::string kTorsiond = TORSIOND_PATH;

// The shipped config, with DDS in a partition of its own (tests run in parallel; DDS stays on
// loopback, and scripts/test runs ctest inside a private network namespace).
json test_config(const std::string& tag) {
  std::ifstream in(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  json doc = json::parse(in);
  doc["status_period_s"] = 0.2;
  doc["dds"]["network"] = "loopback";
  doc["dds"]["partition"] = "torsiond-test-" + tag + "-" + std::to_string(::getpid());
  return doc;
}

// Startup includes loading the simulator plugin and planning the chain; allow for a busy machine.
constexpr auto kStartTimeout = 30s;

struct Daemon {
  TempDir dir;
  std::string config;
  NotifySocket notify;
  std::unique_ptr<Child> child;

  explicit Daemon(const std::string& tag, std::vector<std::string> extra_env = {},
                  std::vector<std::string> extra_args = {})
      : config(dir.file("torsiond.json")), notify(dir.file("notify.sock")) {
    write_file(config, test_config(tag).dump(2));
    std::vector<std::string> env = {"NOTIFY_SOCKET=" + notify.path(), "JOURNAL_STREAM=", "WATCHDOG_USEC=",
                                    "WATCHDOG_PID="};
    env.insert(env.end(), extra_env.begin(), extra_env.end());
    std::vector<std::string> argv = {kTorsiond, "--config", config};
    argv.insert(argv.end(), extra_args.begin(), extra_args.end());
    child = std::make_unique<Child>(argv, env, dir);
  }
  std::string log() const { return child->err(); }
};

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += "[" + x + "] ";
  return s;
}

}  // namespace

TEST(TorsiondLifecycle, ReadyThenSigtermStopsWithinTwoSeconds) {
  Daemon d("term");
  std::vector<std::string> seen;
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout, &seen)) << joined(seen) << "\n" << d.log();
  EXPECT_TRUE(d.child->running());
  const auto t0 = std::chrono::steady_clock::now();
  d.child->signal(SIGTERM);
  EXPECT_TRUE(d.notify.wait_for("STOPPING=1", 2s, &seen)) << joined(seen);
  const auto status = d.child->wait(2s);
  const auto elapsed = std::chrono::steady_clock::now() - t0;
  ASSERT_TRUE(status.has_value()) << "still running 2 s after SIGTERM\n" << d.log();
  EXPECT_EQ(*status, 0) << d.log();
  EXPECT_LT(elapsed, 2s);
  EXPECT_NE(d.log().find("SIGTERM received"), std::string::npos) << d.log();
}

TEST(TorsiondLifecycle, SigintStopsToo) {
  Daemon d("int");
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  d.child->signal(SIGINT);
  EXPECT_TRUE(d.notify.wait_for("STOPPING=1", 2s));
  const auto status = d.child->wait(2s);
  ASSERT_TRUE(status.has_value()) << d.log();
  EXPECT_EQ(*status, 0) << d.log();
}

TEST(TorsiondLifecycle, PetsTheWatchdogWhileRunning) {
  Daemon d("wd", {"WATCHDOG_USEC=400000"});
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  // WatchdogSec = 0.4 s: a ping every 0.2 s; five within 2 s leaves room for a loaded machine.
  int pings = 0;
  const auto deadline = std::chrono::steady_clock::now() + 2s;
  while (pings < 5 && std::chrono::steady_clock::now() < deadline)
    if (d.notify.wait_for("WATCHDOG=1", 1s)) ++pings;
  EXPECT_GE(pings, 5) << d.log();
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
}

TEST(TorsiondLifecycle, WatchdogForAnotherPidIsIgnored) {
  Daemon d("wdpid", {"WATCHDOG_USEC=200000", "WATCHDOG_PID=1"});
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  EXPECT_FALSE(d.notify.wait_for("WATCHDOG=1", 1s)) << "WATCHDOG_PID names another process";
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
}

TEST(TorsiondLifecycle, SighupWithAnInvalidFileKeepsTheOldConfig) {
  Daemon d("hup");
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  json bad = test_config("hup");
  bad["status_period_s"] = "soon";
  bad["channels"][0]["nonsense"] = 1;
  write_file(d.config, bad.dump());
  d.child->signal(SIGHUP);
  std::vector<std::string> seen;
  ASSERT_TRUE(d.notify.wait_for("RELOADING=1", 5s, &seen)) << joined(seen);
  ASSERT_TRUE(d.notify.wait_for("READY=1", 5s, &seen)) << joined(seen);
  std::this_thread::sleep_for(200ms);
  EXPECT_TRUE(d.child->running()) << d.log();
  const std::string log = d.log();
  EXPECT_NE(log.find("reload refused"), std::string::npos) << log;
  EXPECT_NE(log.find("/status_period_s"), std::string::npos) << "every problem is logged:\n" << log;
  EXPECT_NE(log.find("/channels/0/nonsense"), std::string::npos) << log;

  // A valid file again: the parts restart with it.
  write_file(d.config, test_config("hup").dump());
  d.child->signal(SIGHUP);
  ASSERT_TRUE(d.notify.wait_for("RELOADING=1", 5s));
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  EXPECT_NE(d.log().find("reloaded"), std::string::npos) << d.log();
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
}

TEST(TorsiondLifecycle, CliLogLevelWinsOverTheConfig) {
  Daemon d("lvl", {}, {"--log-level", "debug"});
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  std::this_thread::sleep_for(500ms);  // a few status periods (0.2 s) at debug level
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
  const std::string log = d.log();
  EXPECT_NE(log.find("[debug] thread "), std::string::npos) << "the thread table is logged at debug:\n" << log;
  EXPECT_NE(log.find("[debug] status: "), std::string::npos) << log;
}

TEST(TorsiondLifecycle, QuietAtWarnLevel) {
  Daemon d("quiet", {}, {"--log-level", "warn"});
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
  EXPECT_EQ(d.log().find("[info]"), std::string::npos) << d.log();
}

TEST(TorsiondLifecycle, InvalidConfigNeverSignalsReady) {
  TempDir dir;
  NotifySocket notify(dir.file("notify.sock"));
  json doc = test_config("bad");
  doc["sources"][0]["plugin"] = "no/such";
  write_file(dir.file("bad.json"), doc.dump());
  Child child({kTorsiond, "--config", dir.file("bad.json")}, {"NOTIFY_SOCKET=" + notify.path(), "JOURNAL_STREAM="}, dir);
  const auto status = child.wait(10s);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(*status, 2) << child.err();
  EXPECT_FALSE(notify.receive(100ms).has_value()) << "no READY=1 for a config that cannot run";
}

// The state directory from systemd's $STATE_DIRECTORY: torsiond.pid while running, and
// `torsiond --reteach` makes the running daemon reload and teach the channel in afresh.
TEST(TorsiondLifecycle, ReteachSignalsTheRunningDaemonThroughThePidFile) {
  TempDir state;
  const std::string env = "STATE_DIRECTORY=" + state.path();
  Daemon d("reteach", {env});
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  EXPECT_EQ(torsion::test::read_file(state.file("torsiond.pid")), std::to_string(d.child->pid()) + "\n");
  EXPECT_NE(d.log().find("channel carrier: no baseline " + state.file("baseline-carrier.json")), std::string::npos)
      << d.log();

  const auto r = torsion::test::run({kTorsiond, "--reteach", "carrier", "--config", d.config}, {env});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("torsiond (pid " + std::to_string(d.child->pid()) + ") reloads"), std::string::npos) << r.out;
  ASSERT_TRUE(d.notify.wait_for("RELOADING=1", 5s)) << d.log();
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  EXPECT_NE(d.log().find("channel carrier: re-teach requested; teaching in afresh"), std::string::npos) << d.log();

  const auto unknown = torsion::test::run({kTorsiond, "--reteach", "nosuch", "--config", d.config}, {env});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("no channel named \"nosuch\""), std::string::npos) << unknown.err;

  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
  EXPECT_FALSE(std::ifstream(state.file("torsiond.pid")).good());
}

// Issue 13, item 3b: a second daemon on the same config (same domain, partition and node) would
// publish the same keys as the first, interleaved. It refuses to start and names the first.
TEST(TorsiondLifecycle, Issue13SecondDaemonOnTheSameIdentityRefusesToStart) {
  Daemon d("twice");
  ASSERT_TRUE(d.notify.wait_for("READY=1", kStartTimeout)) << d.log();
  const auto second = torsion::test::run({kTorsiond, "--config", d.config}, {"NOTIFY_SOCKET="}, 20s);
  EXPECT_EQ(second.status, 1) << second.err;
  EXPECT_NE(second.err.find("another torsiond (pid " + std::to_string(d.child->pid()) + ") already publishes node"),
            std::string::npos)
      << second.err;
  EXPECT_TRUE(d.child->running());
  d.child->signal(SIGTERM);
  ASSERT_EQ(d.child->wait(2s).value_or(-1), 0) << d.log();
}
