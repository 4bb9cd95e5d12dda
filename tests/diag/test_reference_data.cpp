// SPDX-License-Identifier: Apache-2.0
// The chain on data nobody on this team made: the simulated reference IAS records (an independent
// scipy implementation of the paper's model) and the labelled CWRU / MFPT records of
// ../shared/data/dev-records.json. Skipped with a reason when the shared data is absent.
// Never the holdout.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "diag/chain.hpp"
#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"

using namespace torsion;
using namespace torsion::diag;

namespace {

const std::string kShared = TORSION_SHARED_DATA_DIR;
constexpr std::size_t kMaxWindow = std::size_t{1} << 20;
// Accuracy floors over the 14 dev records, set from what the default chain reaches (see the report).
constexpr int kDevAccuracyFloor = 9;    // reached: 9 / 14 (ball 0 / 3)
constexpr int kDevRaceFaultFloor = 8;  // reached: 8 / 10 inner + outer race

bool shared_present(const char* sub) { return std::filesystem::exists(kShared + "/" + sub); }

// The whole record (up to 2^20 samples) as one window, as torsion-analyze does by default.
WindowResult analyze_whole(const std::vector<float>& x, const MachineConfig& m, double fs) {
  const std::size_t n = std::min(x.size(), kMaxWindow);
  Chain chain(ChainParams{}, m, n, fs);
  WindowContext ctx;
  ctx.sample_rate_hz = fs;
  ctx.speed_hz = m.nominal_reference_hz();
  return chain.analyze(std::span<const float>(x.data(), n), ctx);
}

DiagnosisState state_of(const std::string& s) {
  if (s == "healthy") return DiagnosisState::healthy;
  if (s == "inner_race") return DiagnosisState::inner_race;
  if (s == "outer_race") return DiagnosisState::outer_race;
  if (s == "ball") return DiagnosisState::ball;
  return DiagnosisState::unknown;
}

}  // namespace

// Copies in tests/data (see its README), so this runs without the shared folder.
TEST(ReferenceData, SimulatedHealthyAndInnerRace) {
  for (const auto& [name, want] : {std::pair{"ref-healthy", DiagnosisState::healthy},
                                   std::pair{"ref-inner_race", DiagnosisState::inner_race}}) {
    const std::string base = std::string(TORSION_TEST_DATA_DIR) + "/" + name;
    const signal::SignalMeta meta = signal::load_signal_meta(base + ".json");
    const signal::Signal sig = signal::read_signal(base + ".wav");
    const double fs = signal::reconcile_sample_rate(base + ".wav", sig.sample_rate_hz, meta.sample_rate_hz, 0);
    const WindowResult r = analyze_whole(sig.samples, meta.machine, fs);
    EXPECT_EQ(r.flags & quality::kFatalFlags, 0u) << name;
    EXPECT_EQ(r.diagnosis.state, want) << name << ": scores " << r.diagnosis.scores_db[0] << " "
                                       << r.diagnosis.scores_db[1] << " " << r.diagnosis.scores_db[2];
    if (want == DiagnosisState::inner_race) {
      // NOTES.md: BPFI^c ~ 51 Hz and harmonics in the squared envelope.
      EXPECT_NEAR(r.families[0].expected_hz, 51.0, 0.5);
      EXPECT_NEAR(r.families[0].found_hz, r.families[0].expected_hz, 0.01 * r.families[0].expected_hz);
      EXPECT_GE(r.families[0].harmonics_found, 5);
      EXPECT_GT(r.kurtosis_lp, r.kurtosis_raw);
    }
  }
}

// Confusion matrix over the labelled real records; rows = truth, columns = diagnosis.
TEST(ReferenceData, DevRecordsConfusionMatrix) {
  if (!shared_present("dev-records.json")) GTEST_SKIP() << "shared data absent: " << kShared << "/dev-records.json";
  std::ifstream in(kShared + "/dev-records.json");
  const auto recs = nlohmann::json::parse(in);
  std::array<std::array<int, 5>, 5> cm{};
  int total = 0, correct = 0, fault_total = 0, fault_correct = 0;
  for (const auto& rec : recs) {
    const std::string path = kShared + "/" + rec.at("file").get<std::string>();
    const signal::Signal sig = signal::read_signal(path);
    MachineConfig m;
    m.rotating_race = RotatingRace::inner;
    m.shaft_speed_hz = rec.at("shaft_rpm").get<double>() / 60.0;
    const auto& b = rec.at("bearing");
    m.bearing.rolling_elements = b.at("rolling_elements").get<int>();
    m.bearing.element_diameter_m = b.at("element_diameter_m").get<double>();
    m.bearing.pitch_diameter_m = b.at("pitch_diameter_m").get<double>();
    const double fs = signal::reconcile_sample_rate(path, sig.sample_rate_hz, rec.at("sample_rate_hz").get<double>(), 0);
    const WindowResult r = analyze_whole(sig.samples, m, fs);
    const DiagnosisState truth = state_of(rec.at("fault").get<std::string>());
    ++cm[static_cast<std::size_t>(truth)][static_cast<std::size_t>(r.diagnosis.state)];
    ++total;
    correct += r.diagnosis.state == truth;
    if (truth == DiagnosisState::inner_race || truth == DiagnosisState::outer_race) {
      ++fault_total;
      fault_correct += r.diagnosis.state == truth;
    }
    std::printf("  %-40s %-10s -> %-10s (%.2f)  kurtosis %.1f / %.1f / %.1f\n", rec.at("file").get<std::string>().c_str(),
                to_string(truth), to_string(r.diagnosis.state), r.diagnosis.confidence, r.kurtosis_raw, r.kurtosis_lp,
                r.kurtosis_med);
  }
  std::printf("confusion matrix (rows truth, columns diagnosis): healthy inner outer ball unknown\n");
  static const char* kNames[5] = {"healthy", "inner_race", "outer_race", "ball", "unknown"};
  for (std::size_t i = 0; i < 4; ++i)
    std::printf("  %-10s %3d %3d %3d %3d %3d\n", kNames[i], cm[i][0], cm[i][1], cm[i][2], cm[i][3], cm[i][4]);
  std::printf("accuracy %d / %d; race faults %d / %d\n", correct, total, fault_correct, fault_total);
  ASSERT_EQ(total, 14);
  // Floors reached honestly with the default chain (no per-record settings); ball faults on the
  // CWRU rig are known to be hard.
  EXPECT_GE(correct, kDevAccuracyFloor);
  EXPECT_GE(fault_correct, kDevRaceFaultFloor);
  EXPECT_EQ(cm[0][0], 1);  // the healthy baseline record is called healthy
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(cm[i][4], 0) << "no record may be unanalysable";
}
