// SPDX-License-Identifier: Apache-2.0
// Operating states end to end without DDS (issue 11, item 3): the simulator plugin's virtual gearbox
// at two operating points — the drive's input torque stepped from 100 to 70 N m, so the carrier
// slows from 4.38 to 3.66 Hz (w ~ sqrt(T_in) with the quadratic load) — and then to 40 N m
// (2.77 Hz, in no band). Each band teaches in its own baseline and saves it to its own file; the
// windows at the third speed are counted and not judged.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <thread>

#include "daemon/pipeline/baseline_store.hpp"
#include "daemon/pipeline/plugin_loader.hpp"
#include "pipeline_test_util.hpp"
#include "tests/support/paper_channel.hpp"

using namespace torsion::daemon::pipeline;
using namespace torsion::daemon::pipeline::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    std::string tmpl = (fs::temp_directory_path() / "torsion-bands-XXXXXX").string();
    path = ::mkdtemp(tmpl.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

constexpr std::size_t kLow = 0, kHigh = 1;

PipelineConfig two_operating_points(const std::string& state_dir) {
  PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;
  cfg.state_dir = state_dir;
  const nlohmann::json torque = {{{"at_s", 14.0}, {"input_torque_n_m", 70.0}}, {{"at_s", 32.0}, {"input_torque_n_m", 40.0}}};
  cfg.sources = {source("sim0", "simulator",
                        {{"mode", "free_running"}, {"fault", "none"}, {"seed", 7}, {"torque_schedule", torque}})};
  ChannelSpec c = torsion::test::paper_carrier_channel("carrier", 0);
  c.diagnosis.use_baseline = true;
  c.diagnosis.baseline_windows = 4;
  c.diagnosis.hysteresis_windows = 2;
  c.diagnosis.speed_bands = {{"low", 3.4, 4.0}, {"high", 4.0, 4.8}};
  c.state_dir = state_dir;
  cfg.channels = {c};
  return cfg;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}

// The pointers of the problems a simulator option set is refused with ("" when it was accepted).
std::set<std::string> refused_at(const nlohmann::json& options) {
  try {
    (void)SourceInstance(PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "simulator"), "sim0", options,
                         "/sources/0/options", TORSION_SOURCE_DIR);
  } catch (const PluginError& e) {
    std::set<std::string> p;
    for (const auto& x : e.problems()) p.insert(x.pointer);
    return p;
  }
  return {""};
}

}  // namespace

TEST(OperatingStatesEndToEnd, TorqueScheduleIsCheckedWithItsPointers) {
  EXPECT_EQ(refused_at({{"torque_schedule", {{{"at_s", 0}, {"input_torque_n_m", 70}}, {{"at_s", 5}, {"input_torque_n_m", 50}}}}}),
            std::set<std::string>{""});
  const auto p = refused_at({{"torque_schedule",
                              {{{"at_s", 5}, {"input_torque_n_m", 70}},
                               {{"at_s", 5}, {"input_torque_n_m", 0}},
                               {{"input_torque_n_m", 60}, {"rpm", 3}}}}});
  for (const char* at : {"/sources/0/options/torque_schedule/1/at_s", "/sources/0/options/torque_schedule/1/input_torque_n_m",
                         "/sources/0/options/torque_schedule/2/at_s", "/sources/0/options/torque_schedule/2/rpm"})
    EXPECT_TRUE(p.count(at)) << at;
  EXPECT_TRUE(refused_at({{"loop_s", 2}, {"torque_schedule", {{{"at_s", 5}, {"input_torque_n_m", 70}}}}})
                  .count("/sources/0/options/loop_s"));
}

TEST(OperatingStatesEndToEnd, TwoTorquesTeachTwoBandsAndAThirdSpeedIsNotJudged) {
  TempDir state;
  Pipeline p(two_operating_points(state.path.string()));
  p.start();
  std::vector<AnalysisRecord> records;
  AnalysisRecord r;
  const auto end = std::chrono::steady_clock::now() + 400s;
  while (std::chrono::steady_clock::now() < end && records.size() < 60) {
    if (!p.results().try_pop(r)) {
      std::this_thread::sleep_for(10ms);
      continue;
    }
    records.push_back(r);
    if (r.out_of_band_windows >= 3) break;
  }
  const StatusSnapshot status = p.status();
  p.stop();
  ASSERT_FALSE(records.empty());
  ASSERT_GE(records.back().out_of_band_windows, 3U) << "the third speed was never reached in " << records.size()
                                                    << " windows";

  std::vector<std::size_t> taught;  // bands, in the order their teach-ins ended
  for (std::size_t i = 0; i < records.size(); ++i) {
    const AnalysisRecord& w = records[i];
    const double speed = w.result.reference_speed_hz;
    std::printf("  window %2llu  %.3f Hz  band %2d %-5s  inner %5.1f dB  health %s%s\n",
                static_cast<unsigned long long>(w.window_index), speed, w.band_index, w.band.data(),
                w.result.diagnosis.scores_db[0], torsion::diag::to_string(w.health),
                w.alarm.present ? (w.alarm.kind == AlarmKind::taught ? "  <- teach-in" : "  <- alarm") : "");
    if (w.alarm.present && w.alarm.kind == AlarmKind::taught) taught.push_back(static_cast<std::size_t>(w.band_index));
    // The band follows the measured speed, with [min, max) edges.
    if (speed >= 4.0 && speed < 4.8) {
      EXPECT_EQ(w.band_index, static_cast<int>(kHigh)) << speed;
    } else if (speed >= 3.4 && speed < 4.0) {
      EXPECT_EQ(w.band_index, static_cast<int>(kLow)) << speed;
    }
    if (w.band_index >= 0) continue;
    // Out of every band: counted, no event, the health state left as it was.
    EXPECT_LT(speed, 3.4);
    EXPECT_FALSE(w.alarm.present);
    EXPECT_STREQ(w.band.data(), "");
    ASSERT_GT(i, 0U);
    EXPECT_EQ(w.out_of_band_windows, records[i - 1].out_of_band_windows + 1);
    EXPECT_EQ(w.health, records[i - 1].health);
  }
  // High speed first: its teach-in is the channel's (unknown -> healthy); the low band's follows.
  ASSERT_EQ(taught.size(), 2U);
  EXPECT_EQ(taught[0], kHigh);
  EXPECT_EQ(taught[1], kLow);

  // Two baselines, each in its own file, each recording its band.
  for (const char* band : {"low", "high"}) {
    const fs::path file = state.path / ("baseline-carrier." + std::string(band) + ".json");
    ASSERT_TRUE(fs::exists(file)) << file;
    const auto doc = read_json(file);
    EXPECT_EQ(doc["taught_under"]["band"]["name"], band);
    EXPECT_EQ(doc["baseline"]["windows"], 4);
    std::printf("  baseline %-4s inner %.2f dB (std %.2f), outer %.2f, ball %.2f\n", band,
                doc["baseline"]["faults"]["inner_race"]["mean_db"].get<double>(),
                doc["baseline"]["faults"]["inner_race"]["std_db"].get<double>(),
                doc["baseline"]["faults"]["outer_race"]["mean_db"].get<double>(),
                doc["baseline"]["faults"]["ball"]["mean_db"].get<double>());
  }
  EXPECT_FALSE(fs::exists(state.path / "baseline-carrier.json"));
  const ChannelStatus& ch = find_channel(status, "carrier");
  EXPECT_GE(ch.out_of_band_windows, 3U);
  EXPECT_FALSE(ch.in_band);
  EXPECT_EQ(ch.band, "");
  EXPECT_EQ(ch.baseline, "saved");
  EXPECT_EQ(ch.baseline_note, "low saved, high saved");
}
