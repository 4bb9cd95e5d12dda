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
#include <random>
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
// Accuracy floors over the 14 dev records, at what the default chain reaches (docs/evaluation.md:
// 12 / 14, leave-one-record-out 12 / 14; missed: ball 118, graded not diagnosable by Smith &
// Randall, and outer race 197, whose envelope shows little but shaft harmonics).
constexpr int kDevAccuracyFloor = 12;
constexpr int kDevRaceFaultFloor = 9;  // of 10 inner + outer race
constexpr int kDevBallFloor = 2;       // of 3: 185 (P2) and 222 (Y2)
// torsion-sim's default measurement noise (rad/s rms), added to the independent implementation's
// noise-free IAS as a measured IAS always has one (docs/model.md, "Measurement noise").
constexpr double kMeasurementNoise = 0.005;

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

// Copies in tests/data (see its README), so this runs without the shared folder. The records are
// noise-free; with a measured IAS's noise floor the absolute verdict is right (without it the
// healthy planet bearing's own lines decide: docs/chain.md).
TEST(ReferenceData, SimulatedHealthyAndInnerRace) {
  for (const auto& [name, want] : {std::pair{"ref-healthy", DiagnosisState::healthy},
                                   std::pair{"ref-inner_race", DiagnosisState::inner_race}}) {
    const std::string base = std::string(TORSION_TEST_DATA_DIR) + "/" + name;
    const signal::SignalMeta meta = signal::load_signal_meta(base + ".json");
    signal::Signal sig = signal::read_signal(base + ".wav");
    std::mt19937_64 rng(7);
    std::normal_distribution<double> noise(0.0, kMeasurementNoise);
    for (float& v : sig.samples) v = static_cast<float>(v + noise(rng));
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
      EXPECT_GT(r.kurtosis_med, r.kurtosis_lp + 1.0);  // under the noise floor MED brings the impulses out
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
  EXPECT_GE(cm[3][3], kDevBallFloor) << "ball faults found";
  // Floors reached honestly with the default chain (no per-record settings); ball faults on the
  // CWRU rig are known to be hard.
  EXPECT_GE(correct, kDevAccuracyFloor);
  EXPECT_GE(fault_correct, kDevRaceFaultFloor);
  EXPECT_EQ(cm[0][0], 1);  // the healthy baseline record is called healthy
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(cm[i][4], 0) << "no record may be unanalysable";
}

namespace {

// One dev record by file name, with its machine from dev-records.json.
struct DevRecord {
  std::vector<float> samples;
  MachineConfig machine;
  double fs = 0;
  DiagnosisState truth = DiagnosisState::unknown;
};

DevRecord dev_record(const std::string& file) {
  std::ifstream in(kShared + "/dev-records.json");
  for (const auto& rec : nlohmann::json::parse(in)) {
    if (rec.at("file").get<std::string>() != file) continue;
    DevRecord d;
    const std::string path = kShared + "/" + file;
    d.samples = signal::read_signal(path).samples;
    d.machine.rotating_race = RotatingRace::inner;
    d.machine.shaft_speed_hz = rec.at("shaft_rpm").get<double>() / 60.0;
    const auto& b = rec.at("bearing");
    d.machine.bearing.rolling_elements = b.at("rolling_elements").get<int>();
    d.machine.bearing.element_diameter_m = b.at("element_diameter_m").get<double>();
    d.machine.bearing.pitch_diameter_m = b.at("pitch_diameter_m").get<double>();
    d.fs = rec.at("sample_rate_hz").get<double>();
    d.truth = state_of(rec.at("fault").get<std::string>());
    return d;
  }
  ADD_FAILURE() << file << " not in dev-records.json";
  return {};
}

}  // namespace

// The ball record Smith & Randall grade clearly diagnosable (222, Y2) is found.
TEST(ReferenceData, ClearBallFaultIsFound) {
  if (!shared_present("dev-records.json")) GTEST_SKIP() << "shared data absent: " << kShared << "/dev-records.json";
  const DevRecord d = dev_record("cwru/12k_Drive_End_B021_0_222.mat");
  const WindowResult r = analyze_whole(d.samples, d.machine, d.fs);
  EXPECT_EQ(r.diagnosis.state, DiagnosisState::ball) << "scores " << r.diagnosis.scores_db[0] << " "
                                                     << r.diagnosis.scores_db[1] << " " << r.diagnosis.scores_db[2];
}

// One sample set to five times the signal's peak (an EMI spike) on three clear records: the
// diagnosis stays, the spike is flagged, the scores move by little.
TEST(ReferenceData, OneSpikeKeepsTheDiagnosisOfClearRecords) {
  if (!shared_present("dev-records.json")) GTEST_SKIP() << "shared data absent: " << kShared << "/dev-records.json";
  for (const char* file : {"cwru/12k_Drive_End_OR021at6_0_234.mat", "mfpt/OuterRaceFault_vload_1.mat",
                           "cwru/12k_Drive_End_IR007_0_105.mat"}) {
    DevRecord d = dev_record(file);
    const WindowResult clean = analyze_whole(d.samples, d.machine, d.fs);
    ASSERT_EQ(clean.diagnosis.state, d.truth) << file;
    float peak = 0;
    for (float v : d.samples) peak = std::max(peak, std::abs(v));
    d.samples[d.samples.size() / 3] = 5 * peak;
    const WindowResult r = analyze_whole(d.samples, d.machine, d.fs);
    EXPECT_EQ(r.diagnosis.state, d.truth) << file;
    EXPECT_NE(r.flags & quality::kOutliers, 0u) << file;
    const auto k = static_cast<std::size_t>(d.truth) - 1;
    EXPECT_NEAR(r.diagnosis.scores_db[k], clean.diagnosis.scores_db[k], 3.0) << file;
  }
}
