// SPDX-License-Identifier: Apache-2.0
// The simulator's fault schedule ("faults" option) through the real plugin and the real pipeline:
// bad entries are refused with their JSON pointers; a scheduled fault leaves the encoder stream
// bit for bit healthy up to its onset; and the shipped configs/torsiond.json — the demo — starts
// healthy, teaches in, and raises the Alarm healthy -> inner_race a few windows after the spall
// appears, after which the per-window diagnosis and the health state agree.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "daemon/app/daemon_config.hpp"
#include "daemon/pipeline/pipeline.hpp"
#include "daemon/pipeline/plugin_loader.hpp"

using namespace torsion::daemon::pipeline;
using namespace std::chrono_literals;
using torsion::diag::DiagnosisState;

namespace {

SourceInstance make(const nlohmann::json& options) {
  return SourceInstance(PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "simulator"), "sim0", options,
                        "/sources/0/options", TORSION_SOURCE_DIR);
}

// The pointers of the problems a bad option set is refused with ("" when it was accepted).
std::set<std::string> refused_at(const nlohmann::json& options, std::string* text = nullptr) {
  try {
    (void)make(options);
  } catch (const PluginError& e) {
    std::set<std::string> p;
    for (const auto& x : e.problems()) p.insert(x.pointer);
    if (text != nullptr) *text = e.what();
    return p;
  }
  return {""};
}

std::vector<torsion_sample> read_edges(SourceInstance& s, std::size_t want) {
  std::vector<torsion_sample> all, buf(4096);
  const auto end = std::chrono::steady_clock::now() + 120s;
  while (all.size() < want && std::chrono::steady_clock::now() < end) {
    std::size_t n = 0;
    (void)s.read(buf.data(), std::min(buf.size(), want - all.size()), n, 20);
    all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return all;
}

}  // namespace

TEST(SimulatorSchedule, BadEntriesAreRefusedWithTheirPointers) {
  std::string text;
  const auto p = refused_at({{"fault", "inner"},
                             {"faults",
                              {{{"kind", "crack"}},
                               {{"kind", "inner"}, {"depth_mm", -1}, {"model", "jitter"}},
                               {{"kind", "slip"}, {"depth_mm", 0.1}},
                               {{"kind", "slip"}},
                               {{"kind", "outer"}, {"onset_s", -5}, {"colour", "red"}},
                               {{"kind", "inner"}, {"ball", 2}, {"growth_mm_per_h", -0.5}},
                               "inner"}}},
                            &text);
  for (const char* at : {"/sources/0/options/fault", "/sources/0/options/faults/0/kind",
                         "/sources/0/options/faults/1/depth_mm", "/sources/0/options/faults/1/model",
                         "/sources/0/options/faults/2/depth_mm", "/sources/0/options/faults/3/kind",
                         "/sources/0/options/faults/4/onset_s", "/sources/0/options/faults/4/colour",
                         "/sources/0/options/faults/5/ball", "/sources/0/options/faults/5/growth_mm_per_h",
                         "/sources/0/options/faults/6"}) {
    EXPECT_TRUE(p.count(at)) << at << " in\n" << text;
  }
  EXPECT_NE(text.find("a second slip entry"), std::string::npos) << text;
  EXPECT_NE(text.find("only a ball spall"), std::string::npos) << text;
  EXPECT_EQ(refused_at({{"faults", {{"kind", "inner"}}}}).count("/sources/0/options/faults"), 1U)
      << "not an array";
}

TEST(SimulatorSchedule, EntriesAreCheckedAgainstTheGearbox) {
  std::string text;
  const auto p = refused_at({{"faults",
                              {{{"kind", "inner"}, {"planet", 4}},
                               {{"kind", "ball"}, {"ball", 9}},
                               {{"kind", "outer"}, {"length_mm", 300}},
                               {{"kind", "inner"}, {"depth_mm", 6}},
                               {{"kind", "slip"}, {"planets", {1, 5}}}}}},
                            &text);
  for (const char* at : {"/sources/0/options/faults/0/planet", "/sources/0/options/faults/1/ball",
                         "/sources/0/options/faults/2/length_mm", "/sources/0/options/faults/3/depth_mm",
                         "/sources/0/options/faults/4/planets/1"}) {
    EXPECT_TRUE(p.count(at)) << at << " in\n" << text;
  }
  EXPECT_NE(text.find("planet 4 does not exist (1..3)"), std::string::npos) << text;
  // A looped run would bring the healthy start back every loop.
  EXPECT_EQ(refused_at({{"loop_s", 2.0}, {"faults", {{{"kind", "inner"}, {"onset_s", 1}}}}}),
            std::set<std::string>{"/sources/0/options/loop_s"});
  // A schedule that fits is taken, several faults and a slip at once; [] is the healthy gearbox.
  EXPECT_EQ(refused_at({{"faults",
                         {{{"kind", "inner"}, {"onset_s", 5}, {"depth_mm", 0.05}, {"growth_mm_per_h", 0.5}},
                          {{"kind", "outer_race"}, {"planet", 2}, {"onset_s", 10}, {"length_mm", 1.0}},
                          {{"kind", "slip"}, {"planet", 3}, {"model", "memory"}}}}}),
            std::set<std::string>{""});
  EXPECT_EQ(refused_at({{"faults", nlohmann::json::array()}}), std::set<std::string>{""});
}

// Same seed: the edges of a gearbox whose spall appears at 0.5 s are the healthy gearbox's, latch
// for latch, until the onset, and differ after it.
TEST(SimulatorSchedule, StreamIsTheHealthyOneUntilTheOnset) {
  constexpr double kOnsetS = 0.5;
  constexpr std::size_t kEdges = 22000;  // ~1 s
  SourceInstance healthy = make({{"mode", "free_running"}, {"faults", nlohmann::json::array()}, {"seed", 3}});
  SourceInstance faulty = make({{"mode", "free_running"},
                                {"seed", 3},
                                {"faults", {{{"kind", "inner"}, {"onset_s", kOnsetS}, {"depth_mm", 0.05}}}}});
  ASSERT_EQ(healthy.start(), TORSION_SOURCE_OK);
  ASSERT_EQ(faulty.start(), TORSION_SOURCE_OK);
  const auto h = read_edges(healthy, kEdges);
  const auto f = read_edges(faulty, kEdges);
  ASSERT_EQ(h.size(), kEdges);
  ASSERT_EQ(f.size(), kEdges);
  std::size_t first_diff = kEdges;
  for (std::size_t i = 0; i < kEdges && first_diff == kEdges; ++i)
    if (h[i].value != f[i].value || h[i].timestamp_ns != f[i].timestamp_ns) first_diff = i;
  ASSERT_LT(first_diff, kEdges) << "the spall never showed";
  const double t_diff = static_cast<double>(f[first_diff].timestamp_ns) * 1e-9;  // free running: source time
  const double t0 = static_cast<double>(f[0].timestamp_ns) * 1e-9;
  std::printf("first differing edge %zu at %.4f s (onset %.1f s)\n", first_diff, t_diff - t0, kOnsetS);
  EXPECT_GE(t_diff - t0, kOnsetS - 1e-3);
  EXPECT_LT(t_diff - t0, kOnsetS + 0.1);
}

// ---- the shipped configuration, end to end without DDS ----

namespace {

struct Window {
  std::uint64_t index = 0;
  double t_start_s = 0, t_end_s = 0;  // simulated time of the window's first and last edge
  DiagnosisState diagnosis = DiagnosisState::unknown, health = DiagnosisState::unknown;
  AlarmEvent alarm;
  double inner_db = 0, kurtosis_lp = 0, kurtosis_med = 0;
};

const char* name(DiagnosisState s) {
  return torsion::diag::to_string(s);
}

struct ShippedRun {
  std::vector<Window> windows;
  std::size_t alarm_at = 0;  // index into windows of the first alarm to a fault (0: none)
  StatusSnapshot status;
  double onset_s = 0;
  int baseline = 0, hysteresis = 0;
};

Window window_of(const AnalysisRecord& r) {
  const double edges_per_s = 5000.0 * 4.393;  // lines x the solved carrier speed (Hz)
  Window x;
  x.index = r.window_index;
  x.t_start_s = static_cast<double>(r.first_sample_index) / edges_per_s;
  x.t_end_s = static_cast<double>(r.last_sample_index) / edges_per_s;
  x.diagnosis = r.result.diagnosis.state;
  x.health = r.health;
  x.alarm = r.alarm;
  x.inner_db = r.result.diagnosis.scores_db[0];
  x.kurtosis_lp = r.result.kurtosis_lp;
  x.kurtosis_med = r.result.kurtosis_med;
  return x;
}

// configs/torsiond.json as torsiond reads it, the simulator free running instead of following the
// wall clock (the ring holds what the chain has not taken yet); until 5 windows after the alarm.
ShippedRun run_shipped_config() {
  torsion::daemon::app::DaemonConfig doc =
      torsion::daemon::app::load_daemon_config(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  ShippedRun run;
  run.onset_s = doc.sources.at(0).options.at("faults").at(0).at("onset_s").get<double>();
  doc.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  doc.sources[0].options["mode"] = "free_running";
  PipelineConfig cfg = from_daemon_config(doc);
  cfg.data_dir = TORSION_SOURCE_DIR;
  cfg.channels.at(0).ring.capacity = 1 << 21;
  cfg.channels[0].ring.overrun = torsion::io::OverrunPolicy::drop_newest;
  run.baseline = cfg.channels[0].diagnosis.baseline_windows;
  run.hysteresis = cfg.channels[0].diagnosis.hysteresis_windows;
  Pipeline p(cfg);
  p.start();
  AnalysisRecord r;
  auto& w = run.windows;
  const auto deadline = std::chrono::steady_clock::now() + 400s;
  while (std::chrono::steady_clock::now() < deadline && w.size() < 90 &&
         (run.alarm_at == 0 || w.size() < run.alarm_at + 5)) {
    if (!p.results().try_pop(r)) {
      std::this_thread::sleep_for(5ms);
      continue;
    }
    w.push_back(window_of(r));
    if (r.alarm.present && r.alarm.state != DiagnosisState::healthy && run.alarm_at == 0)
      run.alarm_at = w.size() - 1;
  }
  run.status = p.status();
  p.stop();
  return run;
}

void print_timeline(const std::vector<Window>& windows) {
  for (const auto& x : windows) {
    const std::string alarm =
        x.alarm.present ? std::string("  ALARM ") + name(x.alarm.previous) + " -> " + name(x.alarm.state)
                        : "";
    std::printf(
        "window %3llu  t %6.1f-%6.1f s  diagnosis %-10s health %-10s inner %5.1f dB  kurtosis LP %5.2f MED "
        "%6.2f%s\n",
        static_cast<unsigned long long>(x.index), x.t_start_s, x.t_end_s, name(x.diagnosis), name(x.health),
        x.inner_db, x.kurtosis_lp, x.kurtosis_med, alarm.c_str());
  }
}

}  // namespace

TEST(SimulatorScheduleEndToEnd, ShippedConfigTeachesInHealthyThenAlarmsInnerRace) {
  const ShippedRun run = run_shipped_config();
  const auto& w = run.windows;
  print_timeline(w);
  EXPECT_EQ(run.status.total_drops(), 0U) << run.status.summary();
  ASSERT_GT(w.size(), static_cast<std::size_t>(run.baseline));

  // Teach-in: the baseline-th window ends it (unknown -> healthy), well before the onset.
  const Window& taught = w[static_cast<std::size_t>(run.baseline) - 1];
  EXPECT_TRUE(taught.alarm.present && taught.alarm.state == DiagnosisState::healthy)
      << "teach-in did not end at window " << run.baseline;
  EXPECT_LT(taught.t_end_s, run.onset_s - 10.0) << "teach-in must finish on the healthy gearbox, with margin";
  // Healthy until the spall is there.
  for (const auto& x : w) {
    if (x.t_end_s >= run.onset_s || x.index <= static_cast<std::uint64_t>(run.baseline)) continue;
    EXPECT_EQ(x.health, DiagnosisState::healthy) << "window " << x.index;
  }
  // The Alarm healthy -> inner_race after the onset, within the hysteresis and a few windows.
  ASSERT_NE(run.alarm_at, 0U) << "no fault alarm; " << run.status.summary();
  const Window& a = w[run.alarm_at];
  EXPECT_EQ(a.alarm.previous, DiagnosisState::healthy);
  EXPECT_EQ(a.alarm.state, DiagnosisState::inner_race);
  EXPECT_GT(a.t_end_s, run.onset_s);
  EXPECT_LT(a.t_end_s, run.onset_s + (run.hysteresis + 3) * 1.5) << "alarm at " << a.t_end_s << " s";
  std::printf(
      "teach-in ended at %.1f s (window %d), onset %.1f s, alarm healthy -> inner_race at %.1f s (window "
      "%llu)\n",
      taught.t_end_s, run.baseline, run.onset_s, a.t_end_s, static_cast<unsigned long long>(a.index));
  // From the alarm on, the per-window diagnosis and the health state agree.
  for (std::size_t i = run.alarm_at; i < w.size(); ++i) {
    EXPECT_EQ(w[i].health, DiagnosisState::inner_race) << "window " << w[i].index;
    EXPECT_EQ(w[i].diagnosis, DiagnosisState::inner_race) << "window " << w[i].index;
  }
}
