// SPDX-License-Identifier: Apache-2.0
// End to end without DDS: the simulator plugin (virtual gearbox with a seeded fault) → acquisition
// ring → eq. 40 → windows → the real diagnostic chain → health monitor → result ring.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "pipeline_test_util.hpp"
#include "tests/support/paper_channel.hpp"

using namespace torsion::daemon::pipeline;
using namespace torsion::daemon::pipeline::testing;
using namespace std::chrono_literals;
using torsion::diag::DiagnosisState;

namespace {

// The shipped default (configs/torsiond.json): paper gearbox, 5000-line encoder, planet bearing.
PipelineConfig paper_config(const std::string& fault) {
  PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;
  cfg.sources = {source("sim0", "simulator", {{"mode", "free_running"}, {"fault", fault}, {"seed", 7}})};
  // drop_newest: free-running, the source must not outrun us silently
  ChannelSpec c = torsion::test::paper_carrier_channel("carrier", 0);
  c.diagnosis.hysteresis_windows = 3;
  cfg.channels = {c};
  return cfg;
}

struct Outcome {
  std::vector<DiagnosisState> per_window;
  DiagnosisState health = DiagnosisState::unknown;
  std::size_t alarm_window = 0;  // window index of the first alarm to a fault (0: none)
  StatusSnapshot status;
};

Outcome run(const std::string& fault, std::size_t windows) {
  Pipeline p(paper_config(fault));
  p.start();
  Outcome o;
  AnalysisRecord r;
  const auto end = std::chrono::steady_clock::now() + 240s;
  while (o.per_window.size() < windows && std::chrono::steady_clock::now() < end) {
    if (!p.results().try_pop(r)) {
      std::this_thread::sleep_for(10ms);
      continue;
    }
    o.per_window.push_back(r.result.diagnosis.state);
    o.health = r.health;
    if (r.alarm.present && r.alarm.state != DiagnosisState::healthy && o.alarm_window == 0) o.alarm_window = r.window_index;
  }
  o.status = p.status();
  p.stop();
  return o;
}

}  // namespace

TEST(PipelineEndToEnd, InnerRaceFaultIsDiagnosedWithinBoundedWindows) {
  constexpr std::size_t kWindows = 8;
  const Outcome o = run("inner", kWindows);
  ASSERT_EQ(o.per_window.size(), kWindows) << o.status.summary();
  std::size_t inner = 0;
  for (const auto s : o.per_window) inner += s == DiagnosisState::inner_race ? 1 : 0;
  EXPECT_GE(inner, kWindows / 2) << o.status.summary();
  EXPECT_EQ(o.health, DiagnosisState::inner_race) << o.status.summary();
  EXPECT_GE(o.alarm_window, 3U);  // hysteresis: not before 3 agreeing windows
  EXPECT_LE(o.alarm_window, kWindows);
  EXPECT_EQ(o.status.total_drops(), 0U);
  const ChannelStatus& c = find_channel(o.status, "carrier");
  EXPECT_EQ(c.windows_skipped, 0U);
  EXPECT_EQ(c.gaps, 0U);
}

TEST(PipelineEndToEnd, HealthyGearboxRaisesNoFaultAlarm) {
  constexpr std::size_t kWindows = 6;
  const Outcome o = run("none", kWindows);
  ASSERT_EQ(o.per_window.size(), kWindows) << o.status.summary();
  EXPECT_EQ(o.alarm_window, 0U) << o.status.summary();
  EXPECT_NE(o.health, DiagnosisState::inner_race);
}

namespace {

struct PersistRun {
  std::size_t healthy_at = 0;  // window index of the alarm unknown -> healthy (0: none)
  DiagnosisState health = DiagnosisState::unknown;
  ChannelStatus channel;
};

// The healthy gearbox with a taught baseline persisted in `dir`: 3 teach-in windows, hysteresis 2.
PersistRun run_persisted(const std::string& dir, std::size_t windows, const std::string& chain = "as written") {
  PipelineConfig cfg = paper_config("none");
  ChannelSpec& c = cfg.channels[0];
  c.diagnosis.use_baseline = true;
  c.diagnosis.baseline_windows = 3;
  c.diagnosis.hysteresis_windows = 2;
  c.chain_doc = {{"note", chain}};
  c.state_dir = dir;
  Pipeline p(cfg);
  p.start();
  PersistRun o;
  AnalysisRecord r;
  std::size_t seen = 0;
  const auto end = std::chrono::steady_clock::now() + 240s;
  while (seen < windows && std::chrono::steady_clock::now() < end) {
    if (!p.results().try_pop(r)) {
      std::this_thread::sleep_for(10ms);
      continue;
    }
    ++seen;
    o.health = r.health;
    if (r.alarm.present && r.alarm.state == DiagnosisState::healthy && o.healthy_at == 0) o.healthy_at = r.window_index;
  }
  o.channel = find_channel(p.status(), "carrier");
  p.stop();
  return o;
}

}  // namespace

TEST(PipelineEndToEnd, SavedBaselineSurvivesARestartWithoutTeachIn) {
  std::string tmpl = "/tmp/torsion-e2e-baseline-XXXXXX";
  const std::string dir = ::mkdtemp(tmpl.data());
  const PersistRun first = run_persisted(dir, 4);
  EXPECT_EQ(first.channel.baseline, "saved") << first.channel.baseline_note;
  EXPECT_EQ(first.healthy_at, 3U);  // the end of teach-in
  EXPECT_EQ(first.health, DiagnosisState::healthy);

  const PersistRun second = run_persisted(dir, 3);
  EXPECT_EQ(second.channel.baseline, "loaded") << second.channel.baseline_note;
  EXPECT_EQ(second.healthy_at, 2U);  // judged from the first window: the verdict after hysteresis
  EXPECT_EQ(second.health, first.health);

  // The chain changed: the file is refused, the channel teaches in again and saves anew.
  const PersistRun third = run_persisted(dir, 4, "another chain");
  EXPECT_EQ(third.channel.baseline, "saved");
  EXPECT_NE(third.channel.baseline_note.find("refused: taught under other config: chain differs (note)"),
            std::string::npos)
      << third.channel.baseline_note;
  EXPECT_EQ(third.healthy_at, 3U);
  std::filesystem::remove_all(dir);
}
