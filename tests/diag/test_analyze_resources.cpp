// SPDX-License-Identifier: Apache-2.0
// torsion-analyze on inputs that used to cost it dearly or confuse it (issue 13, items 5a, 6):
// a long, highly compressible FLAC is read only as far as the analysed window (its peak memory
// stays near the window's, not the file's decoded size), and a signal path that is a FIFO gives
// a clear message with exit status 2, not "internal error: filesystem error".
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sndfile.h>

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int status = -1;
  long maxrss_kb = 0;
  std::string err;
};

class AnalyzeResources : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-analyze-resources-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Runs torsion-analyze with `args`; its exit status, peak RSS (wait4) and stderr.
  Outcome run(const std::vector<std::string>& args) const {
    const std::string err = (dir_ / "stderr").string();
    std::vector<char*> argv{const_cast<char*>(TORSION_ANALYZE_EXE)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(fd, STDERR_FILENO);
      ::dup2(null, STDOUT_FILENO);
      ::execv(TORSION_ANALYZE_EXE, argv.data());
      ::_exit(127);
    }
    Outcome o;
    int status = 0;
    rusage ru{};
    if (pid > 0 && ::wait4(pid, &status, 0, &ru) == pid) {
      o.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      o.maxrss_kb = ru.ru_maxrss;
    }
    std::ifstream in(err);
    std::stringstream s;
    s << in.rdbuf();
    o.err = s.str();
    return o;
  }
  fs::path dir_;
};

const std::vector<std::string> kMachine = {"--shaft-hz", "10", "--rolling-elements", "8", "--element-diameter-m",
                                           "0.01", "--pitch-diameter-m", "0.07"};

// 65536 x `blocks_of_65536` frames of silence as 16-bit FLAC (FLAC codes a constant block in a few bytes).
void write_silent_flac(const fs::path& p, int blocks_of_65536) {
  SF_INFO info{};
  info.samplerate = 48000;
  info.channels = 1;
  info.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
  SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  const std::vector<short> zeros(1 << 16, 0);
  for (int i = 0; i < blocks_of_65536; ++i) sf_writef_short(f, zeros.data(), static_cast<sf_count_t>(zeros.size()));
  sf_close(f);
}

// The same 65536-sample window of a 2^25-frame file (~100 kB of FLAC, 128 MB as float) and of a
// 2^17-frame one: the long file may cost little more (a whole read cost it 128-256 MB more).
// Compared with each other, not with a fixed figure, so a sanitizer build's overhead cancels.
TEST_F(AnalyzeResources, LongCompressibleFlacCostsTheWindowNotTheFile) {
  const fs::path longer = dir_ / "long.flac", shorter = dir_ / "short.flac";
  write_silent_flac(longer, 512);
  write_silent_flac(shorter, 2);
  ASSERT_LT(fs::file_size(longer), 2u << 20);
  Outcome o[2];
  const fs::path* files[2] = {&shorter, &longer};
  for (int i = 0; i < 2; ++i) {
    std::vector<std::string> args{files[i]->string(), "--window", "65536", "--json"};
    args.insert(args.end(), kMachine.begin(), kMachine.end());
    o[i] = run(args);
    // Silence cannot be analysed (exit 2, "constant"): what matters is that it got there cheaply.
    EXPECT_EQ(o[i].status, 2) << o[i].err;
    EXPECT_NE(o[i].err.find("constant"), std::string::npos) << o[i].err;
  }
  EXPECT_LT(o[1].maxrss_kb, o[0].maxrss_kb + 32 * 1024)
      << "peak RSS " << o[1].maxrss_kb << " kB for the long file, " << o[0].maxrss_kb << " kB for the short one";
}

TEST_F(AnalyzeResources, FifoAsARawSignalIsAClearUsageError) {
  const fs::path p = dir_ / "x.f32";
  ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0);
  std::vector<std::string> args{p.string()};
  args.insert(args.end(), kMachine.begin(), kMachine.end());
  args.push_back("--rate");
  args.push_back("1000");
  const Outcome o = run(args);
  EXPECT_EQ(o.status, 2) << o.err;
  EXPECT_EQ(o.err.find("internal error"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find(p.string() + ": is not a regular file"), std::string::npos) << o.err;
}

}  // namespace
