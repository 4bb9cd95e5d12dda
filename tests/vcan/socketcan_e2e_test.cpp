// SPDX-License-Identifier: Apache-2.0
// End to end over a (virtual) CAN bus: torsion-canplay plays a recording of the virtual gearbox
// with a seeded inner-race fault onto vcan0 → torsiond's pipeline with its socketcan source →
// eq. 40 → windows → the diagnostic chain → health monitor → result ring; the diagnosis must name
// the fault. The recording (TORSION_VCAN_E2E_RECORDING) is made on the host by the ctest fixture
// vcan.e2e.recording (`torsion-canplay --record`), so the guest, which runs under software
// emulation, spends its time on the CAN path and the chain rather than on the gearbox model.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "daemon/pipeline/pipeline.hpp"
#include "vcan_env.hpp"
#include "tests/support/paper_channel.hpp"

namespace {

namespace pl = torsion::daemon::pipeline;
using torsion::diag::DiagnosisState;
using namespace std::chrono_literals;

// The same machine as the shipped default config and the simulator end-to-end test: paper gearbox,
// 5000-line encoder on the carrier, planet bearing with a rotating outer race.
pl::PipelineConfig config(const std::string& ifname) {
  pl::PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  pl::SourceSpec s;
  s.name = "can0";
  s.plugin = "socketcan";
  s.options = {{"interface", ifname},
               {"fd", true},
               {"can", {{"channels", nlohmann::json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ticks"},
                                                             {"fd", true}}})}}},
               {"channels", nlohmann::json::array({{{"name", "carrier"}, {"lines_per_rev", 5000},
                                                    {"counter_clock_hz", 80e6}, {"nominal_rate_hz", 21900}}})}};
  s.options_pointer = "/sources/0/options";
  cfg.sources = {s};
  pl::ChannelSpec c = torsion::test::paper_carrier_channel("carrier", 0);
  c.diagnosis.hysteresis_windows = 2;
  cfg.channels = {c};
  return cfg;
}

TEST(SocketCanEndToEnd, InnerRaceFaultPlayedOverCanIsDiagnosed) {
  TORSION_REQUIRE_VCAN(ifname);
  const char* recording = std::getenv("TORSION_VCAN_E2E_RECORDING");
  if (recording == nullptr) recording = TORSION_VCAN_E2E_RECORDING;
  struct stat st {};
  ASSERT_EQ(::stat(recording, &st), 0) << recording << " is missing: the fixture test vcan.e2e.recording makes it";

  pl::Pipeline pipeline(config(ifname));
  pipeline.start();
  // FD frames of 50 edges, as fast as the bus allows; the plugin's socket queue absorbs bursts.
  const std::string cmd = std::string(TORSION_CANPLAY_EXE) + " -i " + ifname + " --fd --ticks-file " + recording +
                          " --rate max --json";
  const int rc = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(rc) && WEXITSTATUS(rc) == 0) << cmd;

  constexpr std::size_t kWindows = 4;  // 5 × 32768 edges ≈ 7.5 s of carrier motion in the recording
  std::vector<DiagnosisState> per_window;
  DiagnosisState health = DiagnosisState::unknown;
  std::size_t alarm_window = 0;
  pl::AnalysisRecord r;
  const auto end = std::chrono::steady_clock::now() + 150s;
  while (per_window.size() < kWindows && std::chrono::steady_clock::now() < end) {
    if (!pipeline.results().try_pop(r)) {
      std::this_thread::sleep_for(20ms);
      continue;
    }
    per_window.push_back(r.result.diagnosis.state);
    health = r.health;
    if (r.alarm.present && r.alarm.state != DiagnosisState::healthy && alarm_window == 0) alarm_window = r.window_index;
    std::printf("window %zu: diagnosis %d health %d speed %.3f rad/s\n", per_window.size(),
                static_cast<int>(r.result.diagnosis.state), static_cast<int>(r.health), r.mean_speed_rad_s);
  }
  const auto status = pipeline.status();
  pipeline.stop();
  ASSERT_EQ(per_window.size(), kWindows) << status.summary();
  std::size_t inner = 0;
  for (const auto s : per_window) inner += s == DiagnosisState::inner_race ? 1 : 0;
  EXPECT_GE(inner, kWindows / 2) << status.summary();
  EXPECT_EQ(health, DiagnosisState::inner_race) << status.summary();
  EXPECT_GE(alarm_window, 2U);
  EXPECT_EQ(status.total_drops(), 0U) << status.summary();
}

}  // namespace
