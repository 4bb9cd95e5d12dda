// SPDX-License-Identifier: Apache-2.0
// End to end over a (virtual) CAN bus with the simulator as the sender: torsiond's pipeline runs
// two sources — the simulator plugin (virtual gearbox with a seeded inner-race spall) sending its
// edge stream as CAN FD frames onto vcan0 and also delivering it directly ("deliver": true), and the
// socketcan plugin reading vcan0 — and two channels with the same chain: "direct" (the simulator's
// own channel) and "can" (what came back over the bus). Both must be diagnosed inner_race with no
// drops, and the CAN-received windows must match the direct ones: same edges, same diagnosis.
// Also: the simulator's CAN output survives its interface going down and up (frames counted as
// can_interface_down meanwhile, the model and the direct channel keep running).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "daemon/pipeline/pipeline.hpp"
#include "daemon/pipeline/plugin_loader.hpp"
#include "vcan_env.hpp"
#include "tests/support/paper_channel.hpp"

namespace {

namespace pl = torsion::daemon::pipeline;
using torsion::diag::DiagnosisState;
using namespace std::chrono_literals;

// The shipped machine (as in socketcan_e2e_test.cpp): paper gearbox, 5000-line encoder on the
// carrier, planet bearing with a rotating outer race.
pl::ChannelSpec channel(const std::string& name, std::size_t source) {
  pl::ChannelSpec c = torsion::test::paper_carrier_channel(name, source);
  c.diagnosis.hysteresis_windows = 2;
  return c;
}

pl::PipelineConfig config(const std::string& ifname) {
  const nlohmann::json map = nlohmann::json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ticks"}, {"fd", true}}});
  pl::PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;  // configs/paper-gearbox.json (the harness copies it into the guest)
  pl::SourceSpec sim;
  sim.name = "sim0";
  sim.plugin = "simulator";
  // Free running: the model (slow under emulation) sets the pace; nothing is dropped.
  sim.options = {{"mode", "free_running"}, {"fault", "inner"}, {"seed", 7},
                 {"can", {{"interface", ifname}, {"channels", map}, {"deliver", true}}}};
  sim.options_pointer = "/sources/0/options";
  pl::SourceSpec can;
  can.name = "can0";
  can.plugin = "socketcan";
  can.options = {{"interface", ifname},
                 {"fd", true},
                 {"can", {{"channels", map}}},
                 {"channels", nlohmann::json::array({{{"name", "carrier"}, {"lines_per_rev", 5000},
                                                      {"counter_clock_hz", 80e6}, {"nominal_rate_hz", 21900}}})}};
  can.options_pointer = "/sources/1/options";
  cfg.sources = {sim, can};
  cfg.channels = {channel("direct", 0), channel("can", 1)};
  return cfg;
}

struct Window {
  DiagnosisState state = DiagnosisState::unknown;
  DiagnosisState health = DiagnosisState::unknown;
  std::uint64_t first = 0, last = 0;
  double speed_rad_s = 0.0;
  torsion::diag::Diagnosis diagnosis;
  double kurtosis_med = 0.0;
};

TEST(SimulatorCanEndToEnd, InnerRaceSentBySimulatorOverCanIsDiagnosedLikeTheDirectChannel) {
  TORSION_REQUIRE_VCAN(ifname);
  constexpr std::size_t kWindows = 2;  // 3 × 32768 edges ≈ 4.5 s of carrier motion (hysteresis: 2 windows)
  pl::Pipeline pipeline(config(ifname));
  const auto t0 = std::chrono::steady_clock::now();
  pipeline.start();
  std::map<std::string, std::vector<Window>> got;
  pl::AnalysisRecord r;
  const auto end = t0 + 200s;
  while ((got["direct"].size() < kWindows || got["can"].size() < kWindows) && std::chrono::steady_clock::now() < end) {
    if (!pipeline.results().try_pop(r)) {
      std::this_thread::sleep_for(20ms);
      continue;
    }
    const std::string name = r.channel_name.data();
    got[name].push_back({r.result.diagnosis.state, r.health, r.first_sample_index, r.last_sample_index,
                         r.mean_speed_rad_s, r.result.diagnosis, r.result.kurtosis_med});
    const auto& sc = r.result.diagnosis.scores_db;
    std::printf("%6.1f s  %-6s window %zu: edges %llu..%llu diagnosis %s (scores %.6f %.6f %.6f dB) health %s "
                "speed %.6f rad/s\n",
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), name.c_str(),
                got[name].size(), static_cast<unsigned long long>(r.first_sample_index),
                static_cast<unsigned long long>(r.last_sample_index),
                torsion::diag::to_string(r.result.diagnosis.state), sc[0], sc[1], sc[2],
                torsion::diag::to_string(r.health), r.mean_speed_rad_s);
  }
  const auto status = pipeline.status();
  pipeline.stop();
  std::printf("%s\n", status.summary().c_str());
  ASSERT_GE(got["direct"].size(), kWindows) << status.summary();
  ASSERT_GE(got["can"].size(), kWindows) << status.summary();
  for (const char* name : {"direct", "can"}) {
    std::size_t inner = 0;
    for (std::size_t i = 0; i < kWindows; ++i) inner += got[name][i].state == DiagnosisState::inner_race ? 1 : 0;
    EXPECT_EQ(inner, kWindows) << name << "\n" << status.summary();
    EXPECT_EQ(got[name][kWindows - 1].health, DiagnosisState::inner_race) << name << "\n" << status.summary();
  }
  // The CAN path carries exactly the tick counts the host forms from the direct latches (edge 0,
  // counted from the counter start, is in neither), so both channels analyse the same windows of
  // the same numbers: the chain's results agree bit for bit.
  for (std::size_t i = 0; i < kWindows; ++i) {
    const Window& d = got["direct"][i];
    const Window& c = got["can"][i];
    EXPECT_EQ(c.first, d.first) << "window " << i;
    EXPECT_EQ(c.last, d.last) << "window " << i;
    EXPECT_EQ(c.state, d.state) << "window " << i;
    EXPECT_EQ(c.speed_rad_s, d.speed_rad_s) << "window " << i;
    EXPECT_EQ(c.kurtosis_med, d.kurtosis_med) << "window " << i;
    EXPECT_EQ(c.diagnosis.confidence, d.diagnosis.confidence) << "window " << i;
    for (std::size_t k = 0; k < c.diagnosis.scores_db.size(); ++k)
      EXPECT_EQ(c.diagnosis.scores_db[k], d.diagnosis.scores_db[k]) << "window " << i << " score " << k;
  }
  // Nothing lost: no ring overrun on either channel, no frame unsent, no gap, no rejected frame,
  // no kernel drop (named one by one: total_drops() also sums counters a plugin gives no kind).
  for (const auto& c : status.channels) {
    for (const auto& d : c.drops) {
      if (d.reason == "ring_overrun_newest" || d.reason == "ring_overrun_oldest" || d.reason == "result_ring_full") {
        EXPECT_EQ(d.count, 0U) << c.name << " " << d.reason;
      }
    }
  }
  for (const auto& s : status.sources) {
    std::printf("%s:", s.name.c_str());
    for (const auto& d : s.drops) std::printf(" %s=%llu", d.reason.c_str(), static_cast<unsigned long long>(d.count));
    std::printf(" |");
    for (const auto& d : s.counters) std::printf(" %s=%llu", d.reason.c_str(), static_cast<unsigned long long>(d.count));
    std::printf("\n");
  }
  const auto count = [&](const std::string& source, const std::string& reason) {
    for (const auto& s : status.sources) {
      if (s.name != source) continue;
      for (const auto* list : {&s.drops, &s.counters})  // loss counters | error and info counters
        for (const auto& d : *list)
          if (d.reason == reason) return d.count;
    }
    ADD_FAILURE() << source << " has no counter " << reason;
    return std::uint64_t{0};
  };
  for (const char* reason : {"queue_overrun", "unrouted_channel", "can_queue_overrun", "can_bus_busy",
                             "can_interface_down", "can_send_error"})
    EXPECT_EQ(count("sim0", reason), 0U) << reason;
  for (const char* reason : {"unrouted_channel", "sequence_gap", "unknown_id", "bad_length", "bad_header",
                             "impossible_count", "sequence_stale", "kernel_queue_drop", "latch_mismatch"})
    EXPECT_EQ(count("can0", reason), 0U) << reason;
  EXPECT_GT(count("sim0", "can_frames_sent"), 0U);
  EXPECT_GT(count("can0", "frames"), 0U);
}

std::uint64_t counter(const pl::SourceInstance& s, const std::string& name) {
  torsion_source_stats st{};
  EXPECT_EQ(s.stats(st), TORSION_SOURCE_OK);
  for (std::uint32_t i = 0; i < st.counter_count; ++i)
    if (name == st.counters[i].name) return st.counters[i].value;
  ADD_FAILURE() << "no counter " << name;
  return 0;
}

// Samples read directly within `d`.
std::size_t read_for(pl::SourceInstance& s, std::chrono::milliseconds d) {
  std::vector<torsion_sample> buf(4096);
  std::size_t total = 0;
  const auto end = std::chrono::steady_clock::now() + d;
  while (std::chrono::steady_clock::now() < end) {
    std::size_t n = 0;
    (void)s.read(buf.data(), buf.size(), n, 20);
    total += n;
  }
  return total;
}

struct LinkUpAtExit {
  std::string ifname;
  ~LinkUpAtExit() {
    try {
      torsion::testing::set_link_up(ifname, true);
    } catch (...) {
    }
  }
};

TEST(SimulatorCanOnVcan, InterfaceDownIsCountedAndTheModelKeepsRunning) {
  TORSION_REQUIRE_VCAN(ifname);
  const LinkUpAtExit restore{ifname};
  const nlohmann::json map = nlohmann::json::array({{{"id", "0x130"}, {"channel", 0}, {"fd", true}}});
  pl::SourceInstance s(pl::PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "simulator"), "sim",
                       {{"mode", "free_running"}, {"fault", "none"}, {"can", {{"interface", ifname}, {"channels", map}}}},
                       "/sources/0/options", TORSION_SOURCE_DIR);
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  EXPECT_GT(read_for(s, 500ms), 0U);
  EXPECT_GT(counter(s, "can_frames_sent"), 0U);
  EXPECT_EQ(counter(s, "can_interface_down"), 0U);

  torsion::testing::set_link_up(ifname, false);
  const std::size_t while_down = read_for(s, 1000ms);
  const std::uint64_t down = counter(s, "can_interface_down");
  const std::uint64_t sent_at_up = counter(s, "can_frames_sent");
  torsion::testing::set_link_up(ifname, true);
  EXPECT_GT(while_down, 1000U) << "the model must not stall while the interface is down";
  EXPECT_GT(down, 0U);

  EXPECT_GT(read_for(s, 500ms), 0U);
  ASSERT_EQ(s.stop(), TORSION_SOURCE_OK);
  EXPECT_GT(counter(s, "can_frames_sent"), sent_at_up) << "sending resumes when the interface is up again";
  EXPECT_EQ(counter(s, "can_send_error") + counter(s, "can_queue_overrun"), 0U);
}

}  // namespace
