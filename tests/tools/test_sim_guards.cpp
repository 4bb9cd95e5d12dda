// SPDX-License-Identifier: Apache-2.0
// torsion-sim on long runs (issue 13, item 5c): an --out that cannot fit in the free space is
// refused before anything is written (exit 2, naming the size needed and the space free), and
// SIGINT/SIGTERM end a run cleanly: the samples so far stay in a valid WAV, the sidecar says the
// run was cut short, the exit status is 128 + the signal.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "signal/signal_reader.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

class SimGuards : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-sim-guards-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string slurp(const fs::path& p) {
    std::ifstream in(p);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Starts torsion-sim with `args` (stderr to dir_/stderr); returns its pid.
  pid_t spawn(const std::vector<std::string>& args) const {
    const std::string err = (dir_ / "stderr").string();
    std::vector<char*> argv{const_cast<char*>(TORSION_SIM_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      ::dup2(fd, STDERR_FILENO);
      ::execv(TORSION_SIM_EXE, argv.data());
      ::_exit(127);
    }
    return pid;
  }
  fs::path dir_;
};

TEST_F(SimGuards, OutputLargerThanTheFreeSpaceIsRefusedBeforeWriting) {
  struct statvfs st{};
  ASSERT_EQ(::statvfs(dir_.c_str(), &st), 0);
  const double free_bytes = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
  const double need = 4.0 * 1e6 * 1e7;  // --rate-hz 1e6 --seconds 1e7, float32: 40 TB
  if (free_bytes > need) GTEST_SKIP() << "this file system has more than 40 TB free";
  const fs::path out = dir_ / "big.wav";
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = spawn({"--seconds", "1e7", "--rate-hz", "1e6", "--no-progress", "--out", out.string()});
  ASSERT_GT(pid, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string err = slurp(dir_ / "stderr");
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_NE(err.find("--out '" + out.string() + "' would need about 40.0 TB"), std::string::npos) << err;
  EXPECT_NE(err.find(" free"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out)) << "the refused output was created";
  EXPECT_FALSE(fs::exists(dir_ / "big.json"));
  EXPECT_LT(wall, 30.0);
}

// --edges is checked too, once the model's speed is known (edges = lines x revolutions), before
// the file is opened.
TEST_F(SimGuards, EdgeFileLargerThanTheFreeSpaceIsRefusedBeforeWriting) {
  struct statvfs st{};
  ASSERT_EQ(::statvfs(dir_.c_str(), &st), 0);
  const double free_bytes = static_cast<double>(st.f_bavail) * static_cast<double>(st.f_frsize);
  // 1e7 s x 1e6 lines x ~4 rev/s x ~30 bytes: about 1 EB.
  if (free_bytes > 1e15) GTEST_SKIP() << "this file system has more than 1 PB free";
  const fs::path edges = dir_ / "edges.csv";
  const pid_t pid = spawn({"--seconds", "1e7", "--lines", "1000000", "--no-progress", "--edges", edges.string()});
  ASSERT_GT(pid, 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  const std::string err = slurp(dir_ / "stderr");
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 2) << err;
  EXPECT_NE(err.find("--edges '" + edges.string() + "' would need about"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(edges));
}

// A long run stopped by `sig` keeps what it wrote, readable, with a sidecar saying so.
void expect_clean_stop(pid_t pid, const fs::path& out, int sig) {
  ASSERT_GT(pid, 0);
  // Wait until samples are being written (past the start-up transient).
  std::error_code ec;
  const auto until = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < until && !(fs::exists(out, ec) && fs::file_size(out, ec) > 200'000))
    std::this_thread::sleep_for(20ms);
  ASSERT_GT(fs::file_size(out, ec), 200'000u) << "torsion-sim wrote nothing within 60 s";
  ASSERT_EQ(::kill(pid, sig), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of stopping cleanly: " << status;
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
  const torsion::signal::Signal s = torsion::signal::read_signal(out.string());
  EXPECT_GT(s.samples.size(), 50'000u);
  EXPECT_FALSE(s.truncated) << "the WAV header does not match its data";
  // Every byte after the header (RIFF, fmt, fact, PEAK: under 256 bytes) is a sample read back.
  EXPECT_GE(fs::file_size(out), 4 * s.samples.size());
  EXPECT_LT(fs::file_size(out) - 4 * s.samples.size(), 256u);
  fs::path sidecar = out;
  sidecar.replace_extension(".json");
  ASSERT_TRUE(fs::exists(sidecar)) << "no sidecar for the interrupted run";
  const auto meta = nlohmann::json::parse(std::ifstream(sidecar));
  EXPECT_EQ(meta["note"].get<std::string>().rfind("INTERRUPTED", 0), 0u) << meta["note"];
  const std::string why = meta["interrupted_comment"].get<std::string>();
  EXPECT_NE(why.find("signal " + std::to_string(sig)), std::string::npos) << why;
  EXPECT_NE(why.find(std::to_string(s.samples.size()) + " samples"), std::string::npos) << why;
}

TEST_F(SimGuards, SigintKeepsAValidWavAndMarksTheSidecar) {
  const fs::path out = dir_ / "long.wav";
  expect_clean_stop(spawn({"--seconds", "100000", "--no-progress", "--out", out.string()}), out, SIGINT);
}

TEST_F(SimGuards, SigtermKeepsAValidWavAndMarksTheSidecar) {
  const fs::path out = dir_ / "long.wav";
  expect_clean_stop(spawn({"--seconds", "100000", "--no-progress", "--out", out.string()}), out, SIGTERM);
}

}  // namespace
