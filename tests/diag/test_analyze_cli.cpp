// SPDX-License-Identifier: Apache-2.0
// torsion-analyze as a user runs it: the JSON contract, --bench, --plot, and every kind of bad
// input giving exit status 2 with a clear message (or a flagged result), never a crash.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diag/synthetic_signal.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kExe = TORSION_ANALYZE_EXE;
const std::string kShared = TORSION_SHARED_DATA_DIR;

struct Outcome {
  int status = -1;
  std::string out, err;
};

class AnalyzeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-analyze-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = kExe + " " + args + " >" + out.string() + " 2>" + err.string();
    const int rc = std::system(cmd.c_str());
    Outcome r;
    r.status = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path write_raw(const std::string& name, const std::vector<float>& x) const {
    const fs::path p = dir_ / name;
    std::ofstream o(p, std::ios::binary);
    o.write(reinterpret_cast<const char*>(x.data()), static_cast<std::streamsize>(x.size() * sizeof(float)));
    return p;
  }
  fs::path write_text(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }
  // A CWRU-like sidecar (12 kHz, 29.95 Hz shaft, SKF 6205), optionally without one key.
  std::string sidecar(const std::string& drop = "") const {
    nlohmann::json j = {{"signal", "x"},
                        {"quantity", "acceleration"},
                        {"unit", "g"},
                        {"sample_rate_hz", 12000},
                        {"shaft_speed_hz", 29.95},
                        {"rotating_race", "inner"},
                        {"bearing",
                         {{"rolling_elements", 9},
                          {"element_diameter_m", 0.00794004},
                          {"pitch_diameter_m", 0.0390398},
                          {"contact_angle_deg", 0.0}}}};
    if (!drop.empty()) j.erase(drop);
    return j.dump();
  }
  static std::vector<float> inner_fault(std::size_t n = 65536) {
    torsion::diag::SyntheticSignal s;
    s.sample_rate_hz = 12000;
    s.fault_hz = 5.4152 * 29.95;
    s.mod1_hz = 29.95;
    s.mod1_depth = 0.5;
    s.resonance_hz = 3300;
    s.damping_ratio = 0.04;
    s.noise_rms = 0.15;
    s.impulse_amplitude = 1.5;
    std::vector<float> x(n);
    torsion::diag::synthesize(s, x);
    return x;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(AnalyzeCli, JsonContractOnASyntheticInnerRaceFault) {
  const fs::path sig = write_raw("fault.f32", inner_fault());
  write_text("fault.json", sidecar());  // default sidecar: beside the signal
  const Outcome r = run(sig.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"raw", "lp", "med"}) EXPECT_TRUE(j.at("kurtosis").at(k).is_number());
  EXPECT_EQ(j.at("diagnosis").at("state"), "inner_race");
  EXPECT_GT(j.at("diagnosis").at("confidence").get<double>(), 0.5);
  ASSERT_GE(j.at("families").size(), 3u);
  for (const auto& f : j.at("families")) {
    EXPECT_TRUE(f.at("expected_hz").is_number());
    EXPECT_TRUE(f.at("found_hz").is_number());
    EXPECT_TRUE(f.at("snr_db").is_number());
  }
  EXPECT_EQ(j.at("families")[0].at("family"), "inner_race");
  EXPECT_NEAR(j.at("families")[0].at("expected_hz").get<double>(), 162.18, 0.05);
}

TEST_F(AnalyzeCli, ChainParametersFromTheCommandLine) {
  const fs::path sig = write_raw("fault.f32", inner_fault());
  const fs::path meta = write_text("m.json", sidecar());
  const Outcome r = run(sig.string() + " --meta " + meta.string() +
                    " --json --lp-order 40 --med-length 16 --med-iterations 5 --band fixed --band-low-hz 2000"
                    " --band-high-hz 4500 --harmonics 5");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("lp_order"), 40);
  EXPECT_LE(j.at("med_iterations").get<int>(), 5);
  EXPECT_DOUBLE_EQ(j.at("band").at("low_hz").get<double>(), 2000.0);
  EXPECT_DOUBLE_EQ(j.at("band").at("high_hz").get<double>(), 4500.0);
  EXPECT_LE(j.at("families")[0].at("harmonics").get<int>(), 5);
  EXPECT_EQ(run(sig.string() + " --meta " + meta.string() + " --lp-order 0").status, 2);
  EXPECT_EQ(run(sig.string() + " --meta " + meta.string() + " --band sideways").status, 2);
}

TEST_F(AnalyzeCli, BenchPrintsMedianAndStages) {
  const Outcome r = run("--bench 3");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_GT(j.at("median_s").get<double>(), 0.0);
  for (const char* k : {"lp", "med", "band", "envelope", "families"})
    EXPECT_GE(j.at("stages_median_s").at(k).get<double>(), 0.0);
  EXPECT_EQ(j.at("window_samples"), 65536);
}

TEST_F(AnalyzeCli, PlotWritesFiguresOrSaysWhyNot) {
  const fs::path sig = write_raw("fault.f32", inner_fault());
  write_text("fault.json", sidecar());
  const fs::path plots = dir_ / "plots";
  const Outcome r = run(sig.string() + " --plot " + plots.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(plots / "figures.gp"));
  if (r.err.find("gnuplot not found") != std::string::npos) GTEST_SKIP() << "gnuplot absent: " << r.err;
  for (const char* f : {"waveform.svg", "envelope_spectrum.svg", "order_spectrum.svg"}) {
    EXPECT_TRUE(fs::exists(plots / f)) << f << "\n" << r.err;
    EXPECT_GT(fs::file_size(plots / f), 1000u) << f;
  }
}

// Issue 13, item 6: an unwritable --plot folder was "internal error" (exit 1).
TEST_F(AnalyzeCli, Issue13UnwritablePlotFolderIsAUsageError) {
  const fs::path sig = write_raw("fault.f32", inner_fault());
  write_text("fault.json", sidecar());
  write_text("plain-file", "x");
  const std::string folder = (dir_ / "plain-file" / "plots").string();  // under a file: cannot exist
  const Outcome r = run(sig.string() + " --plot " + folder);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("torsion-analyze: --plot " + folder + ": cannot create plot directory"), std::string::npos)
      << r.err;
}

TEST_F(AnalyzeCli, BadInputIsAClearErrorNeverACrash) {
  write_text("m.json", sidecar());
  const std::string meta = " --meta " + (dir_ / "m.json").string();
  // Unreadable / missing file.
  Outcome r = run((dir_ / "nope.wav").string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.err;
  // Not a signal file at all.
  r = run(write_text("junk.wav", "this is not audio").string() + meta);
  EXPECT_EQ(r.status, 2) << r.err;
  // Empty.
  r = run(write_raw("empty.f32", {}).string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("no samples"), std::string::npos) << r.err;
  // Constant.
  r = run(write_raw("const.f32", std::vector<float>(65536, 0.5f)).string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("constant"), std::string::npos) << r.err;
  // NaN-carrying.
  auto x = inner_fault();
  x[777] = std::nanf("");
  r = run(write_raw("nan.f32", x).string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("non_finite"), std::string::npos) << r.err;
  // Too short.
  const auto full = inner_fault();
  r = run(write_raw("short.f32", std::vector<float>(full.begin(), full.begin() + 200)).string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("too_short"), std::string::npos) << r.err;
  // Malformed CSV row.
  r = run(write_text("bad.csv", "value\n1.0\n2.0\nabc\n").string() + meta);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("line 4"), std::string::npos) << r.err;
  // Sidecar missing a key: named with its pointer.
  write_text("nospeed.json", sidecar("shaft_speed_hz"));
  r = run(write_raw("s.f32", inner_fault()).string() + " --meta " + (dir_ / "nospeed.json").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/shaft_speed_hz"), std::string::npos) << r.err;
  write_text("nobearing.json", sidecar("bearing"));
  r = run((dir_ / "s.f32").string() + " --meta " + (dir_ / "nobearing.json").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("/bearing"), std::string::npos) << r.err;
  // Raw float32 without any rate.
  write_text("norate.json", sidecar("sample_rate_hz"));
  r = run((dir_ / "s.f32").string() + " --meta " + (dir_ / "norate.json").string());
  EXPECT_EQ(r.status, 2);
  // A rate far too low for this bearing's lines.
  r = run((dir_ / "s.f32").string() + meta + " --rate 300");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("bad_rate"), std::string::npos) << r.err;
  // No sidecar and no machine on the command line.
  r = run(write_raw("lonely.f32", inner_fault()).string() + " --rate 12000");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("--meta"), std::string::npos) << r.err;
}

TEST_F(AnalyzeCli, ClippedSignalIsFlagged) {
  auto x = inner_fault();
  for (auto& v : x) v = std::clamp(v, -1.5f, 1.5f);
  write_text("m.json", sidecar());
  const Outcome r = run(write_raw("clip.f32", x).string() + " --meta " + (dir_ / "m.json").string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool clipped = false;
  for (const auto& f : j.at("flags")) clipped |= f == "clipped";
  EXPECT_TRUE(clipped);
  EXPECT_LE(j.at("diagnosis").at("confidence").get<double>(), 0.5);
}

TEST_F(AnalyzeCli, WrongRateInSidecarIsRefused) {
  const std::string wav = kShared + "/simulated/ref-healthy.wav";
  if (!fs::exists(wav)) GTEST_SKIP() << "shared data absent: " << wav;
  std::ifstream in(kShared + "/simulated/ref-healthy.json");
  auto j = nlohmann::json::parse(in);
  j["sample_rate_hz"] = 48000;
  write_text("wrong.json", j.dump());
  const Outcome r = run(wav + " --meta " + (dir_ / "wrong.json").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("wrong sample rate"), std::string::npos) << r.err;
}

TEST_F(AnalyzeCli, MatFileWithMachineFromTheCommandLine) {
  const std::string mat = kShared + "/cwru/12k_Drive_End_IR007_0_105.mat";
  if (!fs::exists(mat)) GTEST_SKIP() << "shared data absent: " << mat;
  const Outcome r = run(mat + " --json --rate 12000 --rolling-elements 9 --element-diameter-m 0.00794004"
                          " --pitch-diameter-m 0.0390398 --rotating-race inner");  // shaft speed from X105RPM
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("variable"), "X105_DE_time");
  EXPECT_NEAR(j.at("machine").at("shaft_speed_hz").get<double>(), 1797.0 / 60.0, 0.2);
  EXPECT_EQ(j.at("diagnosis").at("state"), "inner_race");
}

namespace {

// A slightly faulty window: weak inner-race impulses that an absolute threshold calls a fault.
std::vector<float> weak_inner(double amplitude, std::uint64_t seed) {
  torsion::diag::SyntheticSignal s;
  s.sample_rate_hz = 12000;
  s.seed = seed;
  s.fault_hz = 5.4152 * 29.95;
  s.mod1_hz = 29.95;
  s.mod1_depth = 0.5;
  s.resonance_hz = 3300;
  s.damping_ratio = 0.04;
  s.noise_rms = 0.15;
  s.impulse_amplitude = amplitude;
  std::vector<float> x(65536);
  torsion::diag::synthesize(s, x);
  return x;
}

}  // namespace

// --baseline judges the scores against a healthy reference, from a signal or a saved file; a
// baseline of another machine or chain is refused with what differs.
TEST_F(AnalyzeCli, BaselineFromASignalOrASavedFile) {
  // A machine whose "healthy" state already carries the same lines: judged against itself it is healthy.
  const fs::path ref = write_raw("ref.f32", weak_inner(0.15, 1));
  write_text("ref.json", sidecar());
  const fs::path same = write_raw("same.f32", weak_inner(0.15, 2));
  write_text("same.json", sidecar());
  const fs::path worse = write_raw("worse.f32", weak_inner(0.5, 3));
  write_text("worse.json", sidecar());
  const Outcome abs = run(same.string() + " --json");
  ASSERT_EQ(abs.status, 0) << abs.err;
  ASSERT_EQ(nlohmann::json::parse(abs.out).at("diagnosis").at("state"), "inner_race");
  const Outcome rel = run(same.string() + " --json --baseline " + ref.string());
  ASSERT_EQ(rel.status, 0) << rel.err;
  const auto jr = nlohmann::json::parse(rel.out);
  EXPECT_EQ(jr.at("diagnosis").at("state"), "healthy");
  EXPECT_GT(jr.at("baseline").at("scores_db").at("inner_race").get<double>(), 3.0);
  EXPECT_EQ(jr.at("baseline").at("margin_db").get<double>(), 6.0);
  // A fault that grew stands out of the same baseline, saved and loaded.
  const fs::path saved = dir_ / "baseline.json";
  const Outcome sv = run(ref.string() + " --save-baseline " + saved.string());
  ASSERT_EQ(sv.status, 0) << sv.err;
  const Outcome grown = run(worse.string() + " --json --baseline " + saved.string());
  ASSERT_EQ(grown.status, 0) << grown.err;
  EXPECT_EQ(nlohmann::json::parse(grown.out).at("diagnosis").at("state"), "inner_race");
  // Another chain config, another machine: refused, naming the field.
  const Outcome chain = run(worse.string() + " --harmonics 6 --baseline " + saved.string());
  EXPECT_EQ(chain.status, 2);
  EXPECT_NE(chain.err.find("/chain/families/harmonics"), std::string::npos) << chain.err;
  const Outcome mach = run(worse.string() + " --shaft-hz 25 --baseline " + saved.string());
  EXPECT_EQ(mach.status, 2);
  EXPECT_NE(mach.err.find("/machine/shaft_speed_hz"), std::string::npos) << mach.err;
  const Outcome missing = run(worse.string() + " --baseline " + (dir_ / "nope.json").string());
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("nope.json"), std::string::npos) << missing.err;
}

// A raw file cut mid-sample is read (whole samples) and flagged truncated, not silently analysed.
TEST_F(AnalyzeCli, TruncatedFileIsFlagged) {
  const fs::path sig = write_raw("cut.f32", inner_fault());
  write_text("cut.json", sidecar());
  fs::resize_file(sig, fs::file_size(sig) - 2);
  const Outcome r = run(sig.string() + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto flags = nlohmann::json::parse(r.out).at("flags");
  EXPECT_NE(std::find(flags.begin(), flags.end(), "truncated"), flags.end()) << flags.dump();
}
