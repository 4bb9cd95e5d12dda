// SPDX-License-Identifier: Apache-2.0
// ReadOptions::max_samples: a highly compressible file (a FLAC of silence: a few kB that decode
// to millions of samples) is refused from its header before a sample is decoded, or read only up
// to the limit; the same for raw float32, CSV and .mat. Without the limit the readers expand the
// whole file (torsion-analyze reached 2 GB on an 8 MB FLAC).
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <matio.h>
#include <sndfile.h>

#include "signal/signal_reader.hpp"

namespace fs = std::filesystem;
using namespace torsion::signal;

namespace {

constexpr std::size_t kLimit = std::size_t{1} << 16;

class SignalLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("torsion-signal-limits-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // `frames` frames of silence as 16-bit FLAC: FLAC codes a constant block in a few bytes.
  fs::path silent_flac(const std::string& name, sf_count_t frames) const {
    const fs::path p = dir_ / name;
    SF_INFO info{};
    info.samplerate = 48000;
    info.channels = 1;
    info.format = SF_FORMAT_FLAC | SF_FORMAT_PCM_16;
    SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
    EXPECT_NE(f, nullptr) << sf_strerror(nullptr);
    const std::vector<short> zeros(1 << 16, 0);
    for (sf_count_t done = 0; f != nullptr && done < frames;) {
      const sf_count_t n = std::min<sf_count_t>(static_cast<sf_count_t>(zeros.size()), frames - done);
      sf_writef_short(f, zeros.data(), n);
      done += n;
    }
    if (f != nullptr) sf_close(f);
    return p;
  }
  ReadOptions limited(OverLimit how) const {
    ReadOptions o;
    o.max_samples = kLimit;
    o.over_limit = how;
    return o;
  }
  fs::path dir_;
};

TEST_F(SignalLimits, CompressibleFlacIsRefusedFromItsHeader) {
  const fs::path p = silent_flac("silence.flac", 1 << 20);
  ASSERT_LT(fs::file_size(p), 64u * 1024) << "the test needs a highly compressed file";
  try {
    read_signal(p.string(), limited(OverLimit::refuse));
    FAIL() << "a FLAC declaring 2^20 frames was read under a limit of 2^16";
  } catch (const SignalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
    EXPECT_NE(what.find("declares 1048576 frames"), std::string::npos) << what;
    EXPECT_NE(what.find("65536"), std::string::npos) << what;
  }
}

TEST_F(SignalLimits, CompressibleFlacIsCutAtTheLimit) {
  const fs::path p = silent_flac("silence.flac", 1 << 20);
  const Signal s = read_signal(p.string(), limited(OverLimit::cut));
  EXPECT_EQ(s.samples.size(), kLimit);
  EXPECT_TRUE(s.cut_at_limit);
  EXPECT_FALSE(s.truncated);
  // At or under the limit the whole file is read and nothing is flagged.
  const Signal whole = read_signal(silent_flac("short.flac", kLimit).string(), limited(OverLimit::refuse));
  EXPECT_EQ(whole.samples.size(), kLimit);
  EXPECT_FALSE(whole.cut_at_limit);
}

// The peak memory of a cut read of 2^25 frames (128 MB as float; a whole read grows the vector to
// 128-256 MB) stays near the limit's 256 kB: measured as the growth of maxrss in a child process,
// so the test's own allocations do not count. 64 MB leaves room for a sanitizer's allocator.
TEST_F(SignalLimits, CutReadOfALongFlacAllocatesBoundedMemory) {
  const fs::path p = silent_flac("long.flac", sf_count_t{1} << 25);
  ASSERT_LT(fs::file_size(p), 2u * 1024 * 1024);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    rusage before{}, after{};
    ::getrusage(RUSAGE_SELF, &before);
    std::size_t n = 0;
    try {
      n = read_signal(p.string(), limited(OverLimit::cut)).samples.size();
    } catch (...) {
      ::_exit(3);
    }
    ::getrusage(RUSAGE_SELF, &after);
    const long grown_kb = after.ru_maxrss - before.ru_maxrss;
    ::_exit(n == kLimit && grown_kb < 64 * 1024 ? 0 : 4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "3: the read threw; 4: wrong count or maxrss grew by 64 MB or more";
}

TEST_F(SignalLimits, RawAndCsvAreBoundedToo) {
  const fs::path raw = dir_ / "a.f32";
  {
    const std::vector<float> x(kLimit + 10, 0.5f);
    std::ofstream(raw, std::ios::binary).write(reinterpret_cast<const char*>(x.data()),
                                               static_cast<std::streamsize>(x.size() * sizeof(float)));
  }
  EXPECT_THROW(read_signal(raw.string(), limited(OverLimit::refuse)), SignalError);
  const Signal r = read_signal(raw.string(), limited(OverLimit::cut));
  EXPECT_EQ(r.samples.size(), kLimit);
  EXPECT_TRUE(r.cut_at_limit);

  const fs::path csv = dir_ / "a.csv";
  {
    std::ofstream out(csv);
    for (std::size_t i = 0; i < kLimit + 3; ++i) out << "1\n";
  }
  EXPECT_THROW(read_signal(csv.string(), limited(OverLimit::refuse)), SignalError);
  const Signal c = read_signal(csv.string(), limited(OverLimit::cut));
  EXPECT_EQ(c.samples.size(), kLimit);
  EXPECT_TRUE(c.cut_at_limit);
}

TEST_F(SignalLimits, MatVariableOverTheWholeReadLimitIsRefusedBeforeItIsRead) {
  const fs::path p = dir_ / "big.mat";
  {
    // Zeros compress to almost nothing with zlib: 2^21 doubles (16 MB) in a few kB.
    std::vector<double> v(std::size_t{1} << 21, 0.0);
    mat_t* mat = Mat_CreateVer(p.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    size_t dims[2] = {v.size(), 1};
    matvar_t* m = Mat_VarCreate("x", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0);
    Mat_VarWrite(mat, m, MAT_COMPRESSION_ZLIB);
    Mat_VarFree(m);
    Mat_Close(mat);
  }
  ASSERT_LT(fs::file_size(p), 1u << 20);
  ReadOptions o = limited(OverLimit::cut);  // 2^21 > 16 x 2^16: too big to read whole even to cut
  try {
    read_signal(p.string(), o);
    FAIL() << "a variable of 2^21 elements was read whole under a limit of 2^16";
  } catch (const SignalError& e) {
    EXPECT_NE(std::string(e.what()).find("variable 'x' declares 2097152 elements"), std::string::npos) << e.what();
  }
  o.max_samples = std::size_t{1} << 20;  // read whole (2^21 <= 16 x 2^20), then cut
  const Signal s = read_signal(p.string(), o);
  EXPECT_EQ(s.samples.size(), std::size_t{1} << 20);
  EXPECT_TRUE(s.cut_at_limit);
  o.over_limit = OverLimit::refuse;
  EXPECT_THROW(read_signal(p.string(), o), SignalError);
}

}  // namespace
