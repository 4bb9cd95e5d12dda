// SPDX-License-Identifier: Apache-2.0
// torsion-sim's fault schedule: --fault-onset-s / --growth-mm-per-h on the --fault faults, or a
// schedule file (--faults FILE); the run is healthy until the onset, and the schedule is recorded
// in the sidecar (note and fault_schedule_comment) and the --json summary; bad schedules and
// contradicting arguments exit 2 naming the file and the entry's JSON pointer.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1;
  std::string out, err;
};

class SimSchedule : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-sim-schedule-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome sim(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd =
        std::string(TORSION_SIM_EXE) + " --no-progress " + args + " >" + out.string() + " 2>" + err.string();
    const int rc = std::system(cmd.c_str());
    return Outcome{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, slurp(out), slurp(err)};
  }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // The rows of a --out CSV (t_s, speed as written), header dropped.
  std::vector<std::pair<double, std::string>> rows(const std::string& name) const {
    std::ifstream in(dir_ / name);
    std::vector<std::pair<double, std::string>> v;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) v.emplace_back(std::stod(line.substr(0, line.find(','))), line);
    return v;
  }
  nlohmann::json sidecar(const std::string& name) const { return nlohmann::json::parse(slurp(dir_ / name)); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

}  // namespace

TEST_F(SimSchedule, FaultOnsetKeepsTheRunHealthyUntilThenAndIsRecorded) {
  ASSERT_EQ(sim("--fault none --seconds 1 --noise-rad-s 0 --out " + path("h.csv")).status, 0);
  const Outcome f =
      sim("--fault inner --fault-onset-s 0.5 --growth-mm-per-h 0.5 --depth-mm 0.05 --seconds 1 "
          "--noise-rad-s 0 --json --out " +
          path("f.csv"));
  ASSERT_EQ(f.status, 0) << f.err;
  const auto h = rows("h.csv"), g = rows("f.csv");
  ASSERT_EQ(h.size(), g.size());
  std::size_t first = h.size();
  for (std::size_t i = 0; i < h.size() && first == h.size(); ++i)
    if (h[i].second != g[i].second) first = i;
  ASSERT_LT(first, h.size()) << "the spall never showed";
  EXPECT_GE(g[first].first, 0.5);
  EXPECT_LT(g[first].first, 0.55);
  // The summary and the sidecar name the schedule.
  const auto j = nlohmann::json::parse(f.out);
  ASSERT_EQ(j.at("faults").size(), 1U) << f.out;
  EXPECT_EQ(j["faults"][0]["kind"], "inner");
  EXPECT_DOUBLE_EQ(j["faults"][0]["onset_s"].get<double>(), 0.5);
  EXPECT_NEAR(j["faults"][0]["growth_mm_per_h"].get<double>(), 0.5, 1e-12);
  const auto meta = sidecar("f.json");
  const std::string note = meta.at("note");
  EXPECT_NE(note.find("inner_race spall on planet 1 from t = 0.5 s (0.05 mm deep, growing 0.5 mm/h"),
            std::string::npos)
      << note;
  ASSERT_EQ(meta.at("fault_schedule_comment").size(), 1U);
  const auto entry = nlohmann::json::parse(meta["fault_schedule_comment"][0].get<std::string>());
  EXPECT_DOUBLE_EQ(entry.at("depth_mm").get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(entry.at("onset_s").get<double>(), 0.5);
}

TEST_F(SimSchedule, ScheduleFileRunsSeveralFaultsAndIsRecorded) {
  std::ofstream(dir_ / "schedule.json") << R"({"comment": "two faults and a slip", "faults": [
      {"kind": "inner", "planet": 1, "onset_s": 0.2, "depth_mm": 0.04, "growth_mm_per_h": 1.0},
      {"kind": "outer", "planet": 2, "onset_s": 0.4, "length_mm": 1.0},
      {"kind": "slip", "planet": 3, "onset_s": 0.1}]})";
  const Outcome r = sim("--faults " + path("schedule.json") + " --seconds 0.6 --json --out " + path("s.wav"));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("faults").size(), 3U) << r.out;
  EXPECT_EQ(j["faults"][1]["kind"], "outer");
  EXPECT_EQ(j["faults"][1]["planet"], 2);
  EXPECT_EQ(j["faults"][2]["kind"], "slip");
  EXPECT_EQ(j["faults"][2]["planet"], 3);
  const auto meta = sidecar("s.json");
  EXPECT_EQ(meta.at("fault_schedule_comment").size(), 3U);
  const std::string note = meta.at("note");
  EXPECT_NE(note.find("outer_race spall on planet 2 from t = 0.4 s"), std::string::npos) << note;
  EXPECT_NE(note.find("jitter slip on planet 3 from t = 0.1 s"), std::string::npos) << note;
}

TEST_F(SimSchedule, OneFaultOptionsStayAOneEntryScheduleFromTheStart) {
  const Outcome r = sim("--fault inner,slip --planet 2 --depth-mm 0.05 --seconds 0.1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.at("faults").size(), 2U) << r.out;
  EXPECT_EQ(j["faults"][0]["kind"], "inner");
  EXPECT_EQ(j["faults"][0]["planet"], 2);
  EXPECT_DOUBLE_EQ(j["faults"][0]["onset_s"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(j["faults"][0]["growth_mm_per_h"].get<double>(), 0.0);
  EXPECT_EQ(j["faults"][1]["kind"], "slip");
}

TEST_F(SimSchedule, BadSchedulesAndContradictionsExit2) {
  std::ofstream(dir_ / "bad.json") << R"([{"kind": "inner", "planet": 4}, {"kind": "outer", "depth_mm": -1},
                                          {"kind": "ball", "ball": 9}])";
  const Outcome bad = sim("--faults " + path("bad.json") + " --json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("bad.json"), std::string::npos) << bad.err;
  EXPECT_NE(bad.err.find("/1/depth_mm"), std::string::npos) << bad.err;
  std::ofstream(dir_ / "planet.json") << R"([{"kind": "inner", "planet": 4}, {"kind": "ball", "ball": 9}])";
  const Outcome planet = sim("--faults " + path("planet.json") + " --json");
  EXPECT_EQ(planet.status, 2);
  EXPECT_NE(planet.err.find("/0/planet: planet 4 does not exist (1..3)"), std::string::npos) << planet.err;
  EXPECT_NE(planet.err.find("/1/ball"), std::string::npos) << planet.err;
  for (const std::string& args :
       {"--faults " + path("planet.json") + " --fault inner --json",
        std::string("--fault slip --growth-mm-per-h 1 --json"), std::string("--fault-onset-s 5 --json"),
        std::string("--fault inner --fault-onset-s -1 --json"),
        std::string("--faults /nonexistent.json --json")}) {
    const Outcome r = sim(args);
    EXPECT_EQ(r.status, 2) << args;
    EXPECT_FALSE(r.err.empty()) << args;
  }
}

// Outputs never overwrite inputs: `--config box.json --out box.wav` would have replaced the
// gearbox file by the signal's sidecar (issue 13); nothing is written, exit 2, both named.
TEST_F(SimSchedule, OutputThatWouldOverwriteAnInputIsRefused) {
  const fs::path box = dir_ / "box.json";
  fs::copy_file(fs::path(TORSION_SOURCE_DIR) / "configs" / "paper-gearbox.json", box);
  const auto before = fs::file_size(box);
  const Outcome r = sim("--config " + box.string() + " --out " + (dir_ / "box.wav").string() + " --seconds 0.1");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("would overwrite --config"), std::string::npos) << r.err;
  EXPECT_EQ(fs::file_size(box), before);
  EXPECT_FALSE(fs::exists(dir_ / "box.wav"));
}

// A diverging model (mesh stiffness 1e30) wrote an all -inf WAV and exited 0 (issue 13): now it
// says the model diverged, exits 2 and leaves no output behind.
TEST_F(SimSchedule, DivergingModelIsAnErrorAndLeavesNoOutput) {
  std::ifstream in(fs::path(TORSION_SOURCE_DIR) / "configs" / "paper-gearbox.json");
  nlohmann::json g = nlohmann::json::parse(in);
  g["mesh"]["sun_planet_mean_stiffness_n_m"] = 1e30;
  std::ofstream(dir_ / "stiff.json") << g.dump();
  const Outcome r = sim("--config " + (dir_ / "stiff.json").string() + " --out " + (dir_ / "ias.wav").string() +
                        " --seconds 0.1");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the model diverged"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "ias.wav"));
}
