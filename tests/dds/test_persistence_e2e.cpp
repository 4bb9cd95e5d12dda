// SPDX-License-Identifier: Apache-2.0
// Issue 11's done-when, end to end on loopback with the real torsiond on the virtual gearbox and
// torsion-sub as the dashboard: "Restarting the daemon with the fault present keeps inner_race,
// with no new teach-in. Deleting the baseline, or re-teaching through the command, starts a new
// teach-in." Re-teaching is logged and published as an Alarm event.
#include <cstdlib>
#include <filesystem>

#include <gtest/gtest.h>

#include "torsiond_process.hpp"

namespace {

namespace fs = std::filesystem;
using torsion::daemon::dds::test::Daemon;
using torsion::daemon::dds::test::run_sub;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "torsion-e2e-state-XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// The first Status sample whose channel satisfies `pred` (nullopt-like empty json after ~60 s).
template <class Pred>
nlohmann::json channel_status_when(const Daemon& d, Pred pred) {
  for (int attempt = 0; attempt < 60; ++attempt) {
    const auto s = run_sub("--topic status --count 1 --timeout 5" + d.where());
    if (s.size() == 1 && s[0]["channels"].size() == 1 && pred(s[0]["channels"][0])) return s[0]["channels"][0];
    sleep(1);
  }
  return {};
}

std::string describe(const std::vector<nlohmann::json>& alarms) {
  std::string out;
  for (const auto& a : alarms) out += a.dump() + "\n";
  return out;
}

int run_reteach(const Daemon& d, const std::string& channel) {
  const std::string cmd = std::string(TORSIOND_EXE) + " --reteach " + channel + " --config " + d.config_path() +
                          " >/dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(PersistenceEndToEnd, RestartKeepsTheFaultAndReteachOrDeletionTeachesIn) {
  TempDir state;
  // A short teach-in (5 windows, ~9 s) and the spall at 12 s, 2 confirming windows.
  Daemon daemon([&](nlohmann::json& doc) {
    doc["state_dir"] = state.path.string();
    doc["sources"][0]["options"]["faults"][0]["onset_s"] = 12;
    doc["channels"][0]["diagnosis"] = {{"baseline_windows", 5}, {"hysteresis_windows", 2}};
  }, "info");
  ASSERT_TRUE(daemon.started());
  const fs::path baseline = state.path / "baseline-carrier.json";

  // 1. Teach-in on the healthy gearbox, saved; then the fault.
  auto alarms = run_sub("--topic alarms --count 2 --timeout 90" + daemon.where());
  ASSERT_EQ(alarms.size(), 2U) << describe(alarms);
  EXPECT_EQ(alarms[0]["event"], "teach_in");
  EXPECT_EQ(alarms[0]["state"], "healthy");
  EXPECT_EQ(alarms[0]["window_index"], 5);  // baseline_windows
  EXPECT_EQ(alarms[1]["event"], "state_change");
  EXPECT_EQ(alarms[1]["previous"], "healthy");
  EXPECT_EQ(alarms[1]["state"], "inner_race");
  EXPECT_NE(alarms[1]["level"], "cleared");
  EXPECT_GT(alarms[1]["score_db"].get<double>(), alarms[1]["threshold_db"].get<double>() - 1e-9) << describe(alarms);
  EXPECT_GT(alarms[1]["threshold_db"].get<double>(), alarms[1]["baseline_db"].get<double>());
  EXPECT_EQ(daemon.stop(), 0);
  ASSERT_TRUE(fs::exists(baseline));

  // 2. Restart with the fault present from the first window: the baseline is loaded, no teach-in,
  //    and the first Alarm is unknown -> inner_race.
  daemon.rewrite([](nlohmann::json& doc) { doc["sources"][0]["options"]["faults"][0]["onset_s"] = 0; });
  daemon.start();
  alarms = run_sub("--topic alarms --count 1 --timeout 60" + daemon.where());
  ASSERT_EQ(alarms.size(), 1U);
  EXPECT_EQ(alarms[0]["event"], "state_change") << describe(alarms);
  EXPECT_EQ(alarms[0]["previous"], "unknown");
  EXPECT_EQ(alarms[0]["state"], "inner_race");
  auto ch = channel_status_when(daemon, [](const nlohmann::json& c) { return c["diagnosis"] == "inner_race"; });
  ASSERT_FALSE(ch.is_null());
  EXPECT_EQ(ch["baseline"]["state"], "loaded") << ch.dump();
  alarms = run_sub("--topic alarms --count 16 --timeout 3" + daemon.where());  // the history since the start
  ASSERT_FALSE(alarms.empty());
  for (const auto& a : alarms) EXPECT_NE(a["event"], "teach_in") << describe(alarms);

  // 3. Re-teach through the command: the running daemon reloads; the Alarm topic says so first,
  //    then the teach-in ends (on the faulted gearbox, as asked), and the log has the request.
  ASSERT_EQ(run_reteach(daemon, "carrier"), 0);
  ch = channel_status_when(daemon, [](const nlohmann::json& c) {
    return c["baseline"]["note"].get<std::string>().find("re-teach requested") != std::string::npos;
  });
  ASSERT_FALSE(ch.is_null()) << "Status never showed the re-teach";
  EXPECT_TRUE(ch["baseline"]["state"] == "teaching" || ch["baseline"]["state"] == "saved") << ch.dump();
  alarms = run_sub("--topic alarms --count 2 --timeout 60" + daemon.where());
  ASSERT_EQ(alarms.size(), 2U) << describe(alarms);
  EXPECT_EQ(alarms[0]["event"], "reteach");
  EXPECT_EQ(alarms[0]["severity"], "info");
  EXPECT_EQ(alarms[1]["event"], "teach_in");
  EXPECT_EQ(alarms[1]["state"], "healthy");
  EXPECT_NE(daemon.log_text().find("channel carrier: re-teach requested; teaching in afresh"), std::string::npos);
  EXPECT_EQ(alarms[1]["window_index"], 5);
  EXPECT_TRUE(fs::exists(baseline));  // saved before the window's record was published
  EXPECT_EQ(daemon.stop(), 0);

  // 4. Delete the baseline and restart: a new teach-in.
  ASSERT_TRUE(fs::remove(baseline));
  daemon.start();
  alarms = run_sub("--topic alarms --count 1 --timeout 60" + daemon.where());
  ASSERT_EQ(alarms.size(), 1U);
  EXPECT_EQ(alarms[0]["event"], "teach_in") << describe(alarms);
  EXPECT_EQ(alarms[0]["previous"], "unknown");
  EXPECT_EQ(alarms[0]["window_index"], 5);
  ch = channel_status_when(daemon, [](const nlohmann::json& c) { return c["baseline"]["state"] != "teaching"; });
  EXPECT_EQ(ch["baseline"]["state"], "saved") << ch.dump();
  EXPECT_EQ(daemon.stop(), 0);
  EXPECT_TRUE(fs::exists(baseline));
}
