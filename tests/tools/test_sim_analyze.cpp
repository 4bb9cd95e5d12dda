// SPDX-License-Identifier: Apache-2.0
// torsion-sim → torsion-analyze, as README's "typical uses" run them: a simulated gearbox, written
// with the default measurement noise, is diagnosed right from the file and its sidecar alone; the
// noise is seeded (same seed, same file), can be switched off (the model's exact IAS), and bad
// noise arguments are refused with exit status 2.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
};

class SimAnalyze : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-sim-analyze-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& exe, const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = exe + " " + args + " >" + out.string() + " 2>" + err.string();
    const int rc = std::system(cmd.c_str());
    return Outcome{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Simulates `args` into <name>.wav (+ sidecar) and returns torsion-analyze's JSON of it.
  nlohmann::json simulate_and_analyze(const std::string& name, const std::string& args) const {
    const fs::path wav = dir_ / (name + ".wav");
    const Outcome s = run(TORSION_SIM_EXE, args + " --no-progress --out " + wav.string());
    EXPECT_EQ(s.status, 0) << s.err;
    EXPECT_TRUE(fs::exists(dir_ / (name + ".json"))) << "no sidecar beside " << wav;
    const Outcome a = run(TORSION_ANALYZE_EXE, wav.string() + " --json");
    EXPECT_EQ(a.status, 0) << a.err;
    return nlohmann::json::parse(a.out, nullptr, false);
  }
  fs::path dir_;
};

TEST_F(SimAnalyze, SlipFreeHealthyGearboxIsHealthy) {
  for (const char* seed : {"1", "2"}) {
    const auto j = simulate_and_analyze(std::string("healthy") + seed, std::string("--fault none --seconds 4 --seed ") + seed);
    ASSERT_TRUE(j.is_object());
    EXPECT_EQ(j["diagnosis"]["state"], "healthy") << j["diagnosis"].dump();
    EXPECT_NEAR(j["kurtosis"]["raw"].get<double>(), 3.0, 0.3);  // a measured floor is Gaussian
  }
}

TEST_F(SimAnalyze, SeededDefectsAreNamed) {
  const std::pair<const char*, const char*> cases[] = {
      {"inner", "inner_race"}, {"inner,slip", "inner_race"}, {"outer,slip", "outer_race"}, {"ball,slip", "ball"}};
  for (const auto& [fault, expected] : cases) {
    const auto j = simulate_and_analyze("f", std::string("--fault ") + fault + " --seconds 4 --seed 3");
    ASSERT_TRUE(j.is_object()) << fault;
    EXPECT_EQ(j["diagnosis"]["state"], expected) << fault << ": " << j["diagnosis"].dump();
  }
}

TEST_F(SimAnalyze, NoiseIsSeededRecordedAndCanBeSwitchedOff) {
  auto samples = [&](const std::string& name, const std::string& args) {
    const fs::path wav = dir_ / (name + ".wav");
    const Outcome s = run(TORSION_SIM_EXE, args + " --fault none --seconds 0.2 --no-progress --out " + wav.string());
    EXPECT_EQ(s.status, 0) << s.err;
    return torsion::signal::read_signal(wav.string()).samples;
  };
  const auto a = samples("a", "--seed 5");
  const auto b = samples("b", "--seed 5");
  const auto c = samples("c", "--seed 6");
  const auto exact = samples("exact", "--seed 5 --noise-rad-s 0");
  ASSERT_EQ(a.size(), exact.size());
  ASSERT_EQ(a.size(), c.size());
  EXPECT_EQ(a, b);
  double d2 = 0, dc = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d2 += (a[i] - exact[i]) * (a[i] - exact[i]);
    dc += (a[i] - c[i]) * (a[i] - c[i]);
  }
  const double rms = std::sqrt(d2 / static_cast<double>(a.size()));
  EXPECT_NEAR(rms, 0.005, 0.0005);  // the default, white
  EXPECT_GT(dc, 0.0);               // another seed, another realisation
  const auto meta = torsion::signal::load_signal_meta((dir_ / "a.json").string());
  EXPECT_NE(meta.note.find("measurement noise 0.005"), std::string::npos) << meta.note;
  const auto exact_meta = torsion::signal::load_signal_meta((dir_ / "exact.json").string());
  EXPECT_NE(exact_meta.note.find("exact IAS"), std::string::npos) << exact_meta.note;
}

TEST_F(SimAnalyze, BadNoiseArgumentsAreRefused) {
  for (const char* bad : {"--noise-rad-s -1", "--noise-rad-s abc", "--edge-jitter-ns -5"}) {
    const Outcome r = run(TORSION_SIM_EXE, std::string(bad) + " --json");
    EXPECT_EQ(r.status, 2) << bad;
    EXPECT_FALSE(r.err.empty()) << bad;
  }
}

}  // namespace
