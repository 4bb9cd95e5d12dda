// SPDX-License-Identifier: Apache-2.0
// Signal readers (WAV, CSV, MAT, raw float32) and JSON sidecars: round trips through files written
// here with libsndfile / matio, the CWRU and MFPT quirks, the shared data, and clear errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include <matio.h>
#include <nlohmann/json.hpp>
#include <sndfile.h>

#include "config/json_reader.hpp"
#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"

namespace fs = std::filesystem;
using namespace torsion;
using namespace torsion::signal;

namespace {

const std::string kShared = TORSION_SHARED_DATA_DIR;

class SignalFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("torsion-signal-test-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }
  fs::path text(const std::string& name, const std::string& body) const {
    std::ofstream(path(name)) << body;
    return path(name);
  }
  void wav(const fs::path& p, const std::vector<float>& interleaved, int channels, int rate) const {
    SF_INFO info{};
    info.samplerate = rate;
    info.channels = channels;
    info.format = SF_FORMAT_WAV | SF_FORMAT_FLOAT;
    SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
    ASSERT_NE(f, nullptr);
    sf_writef_float(f, interleaved.data(), static_cast<sf_count_t>(interleaved.size() / channels));
    sf_close(f);
  }
  fs::path dir_;
};

void mat_double(mat_t* mat, const char* name, const std::vector<double>& v) {
  size_t dims[2] = {v.size(), 1};
  matvar_t* m = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(v.data()), 0);
  Mat_VarWrite(mat, m, MAT_COMPRESSION_NONE);
  Mat_VarFree(m);
}

std::vector<double> ramp(std::size_t n, double scale) {
  std::vector<double> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = scale * std::sin(0.01 * static_cast<double>(i));
  return v;
}

bool problem_at(const config::ConfigError& e, const std::string& pointer) {
  for (const auto& p : e.problems())
    if (p.pointer == pointer) return true;
  return false;
}

}  // namespace

TEST_F(SignalFiles, FloatWavRoundTripAndChannels) {
  std::vector<float> inter;
  for (int i = 0; i < 1000; ++i) {
    inter.push_back(static_cast<float>(i) * 0.5f);  // float WAV keeps values outside [-1, 1]
    inter.push_back(-static_cast<float>(i));
  }
  wav(path("a.wav"), inter, 2, 48000);
  const Signal s0 = read_signal(path("a.wav").string());
  EXPECT_EQ(s0.samples.size(), 1000u);
  EXPECT_DOUBLE_EQ(s0.sample_rate_hz, 48000.0);
  EXPECT_FLOAT_EQ(s0.samples[999], 499.5f);
  ReadOptions o;
  o.channel = 1;
  EXPECT_FLOAT_EQ(read_signal(path("a.wav").string(), o).samples[10], -10.0f);
  o.channel = 2;
  EXPECT_THROW(read_signal(path("a.wav").string(), o), SignalError);
}

TEST_F(SignalFiles, CsvColumnsHeaderCommentsAndErrors) {
  const fs::path p = text("a.csv", "# recorded on the rig\ntime,speed\n0.0, 27.5\n0.001 ,27.6\n\n0.002,27.4\n");
  ReadOptions o;
  o.column = 1;
  const Signal s = read_signal(p.string(), o);
  ASSERT_EQ(s.samples.size(), 3u);
  EXPECT_FLOAT_EQ(s.samples[1], 27.6f);
  EXPECT_EQ(s.sample_rate_hz, 0.0);
  const fs::path bad = text("b.csv", "1\n2\nthree\n");
  try {
    read_signal(bad.string());
    FAIL();
  } catch (const SignalError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_signal(text("c.csv", "# nothing\n").string()), SignalError);
  o.column = 5;
  EXPECT_THROW(read_signal(p.string(), o), SignalError);
}

TEST_F(SignalFiles, RawFloat32) {
  std::vector<float> x = {1.5f, -2.0f, 3.25f};
  {
    std::ofstream f(path("a.f32"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(x.data()), 12);
  }
  EXPECT_EQ(read_signal(path("a.f32").string()).samples, x);
  EXPECT_FALSE(read_signal(path("a.f32").string()).truncated);
  std::ofstream(path("b.f32"), std::ios::binary) << "abcde";  // one sample and a byte: cut short
  const Signal b = read_signal(path("b.f32").string());
  EXPECT_EQ(b.samples.size(), 1u);
  EXPECT_TRUE(b.truncated);
  std::ofstream(path("c.raw"), std::ios::binary);
  EXPECT_THROW(read_signal(path("c.raw").string()), SignalError);
  std::ofstream(path("d.raw"), std::ios::binary) << "abc";  // less than one sample
  EXPECT_THROW(read_signal(path("d.raw").string()), SignalError);
}

// Files cut short (a copy interrupted, a recorder killed): what remains is read, whole frames
// only, and Signal::truncated says so.
namespace {
fs::path cut_copy(const fs::path& from, const fs::path& to, std::uintmax_t bytes_off) {
  fs::copy_file(from, to, fs::copy_options::overwrite_existing);
  fs::resize_file(to, fs::file_size(from) - bytes_off);
  return to;
}
}  // namespace

TEST_F(SignalFiles, RawFloat32CutMidSample) {
  std::vector<float> x(250);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5f * static_cast<float>(i);
  {
    std::ofstream f(path("a.f32"), std::ios::binary);
    f.write(reinterpret_cast<const char*>(x.data()), static_cast<std::streamsize>(x.size() * 4));
    f.write("\x01\x02", 2);  // 4 n + 2 bytes
  }
  ASSERT_EQ(fs::file_size(path("a.f32")), 4u * 250u + 2u);
  const Signal s = read_signal(path("a.f32").string());
  EXPECT_TRUE(s.truncated);
  EXPECT_EQ(s.samples, x);
}

TEST_F(SignalFiles, TruncatedWavReadsWhatRemains) {
  std::vector<float> mono(1000), stereo;
  for (std::size_t i = 0; i < mono.size(); ++i) {
    mono[i] = 0.001f * static_cast<float>(i);
    stereo.push_back(mono[i]);
    stereo.push_back(-mono[i]);
  }
  wav(path("mono.wav"), mono, 1, 48000);
  wav(path("stereo.wav"), stereo, 2, 48000);
  const Signal whole = read_signal(path("mono.wav").string());
  EXPECT_FALSE(whole.truncated);
  EXPECT_EQ(whole.samples.size(), 1000u);
  EXPECT_FALSE(read_signal(path("stereo.wav").string()).truncated);

  // 10 bytes off 4000 of float data: 997 whole samples remain.
  const Signal cut = read_signal(cut_copy(path("mono.wav"), path("cut.wav"), 10).string());
  EXPECT_TRUE(cut.truncated);
  ASSERT_EQ(cut.samples.size(), 997u);
  EXPECT_EQ(cut.samples, std::vector<float>(mono.begin(), mono.begin() + 997));
  EXPECT_DOUBLE_EQ(cut.sample_rate_hz, 48000.0);
  // On a frame boundary: 2 samples off.
  const Signal cut8 = read_signal(cut_copy(path("mono.wav"), path("cut8.wav"), 8).string());
  EXPECT_TRUE(cut8.truncated);
  EXPECT_EQ(cut8.samples.size(), 998u);
  // Stereo: 12 bytes off 8000, 998.5 frames: 998.
  ReadOptions right;
  right.channel = 1;
  const Signal cs = read_signal(cut_copy(path("stereo.wav"), path("cuts.wav"), 12).string(), right);
  EXPECT_TRUE(cs.truncated);
  ASSERT_EQ(cs.samples.size(), 998u);
  EXPECT_FLOAT_EQ(cs.samples[997], -mono[997]);
}

TEST_F(SignalFiles, TruncatedPcmWavAndFlac) {
  std::vector<float> x(20000);
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = 0.5f * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
  for (int format : {SF_FORMAT_WAV | SF_FORMAT_PCM_16, SF_FORMAT_FLAC | SF_FORMAT_PCM_16}) {
    const fs::path p = path((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_FLAC ? "a.flac" : "a.wav");
    SF_INFO info{};
    info.samplerate = 12000;
    info.channels = 1;
    info.format = format;
    SNDFILE* f = sf_open(p.c_str(), SFM_WRITE, &info);
    ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
    const auto frames = static_cast<sf_count_t>(x.size());
    ASSERT_EQ(sf_writef_float(f, x.data(), frames), frames);
    sf_close(f);
    const Signal whole = read_signal(p.string());
    EXPECT_FALSE(whole.truncated) << p;
    EXPECT_EQ(whole.samples.size(), x.size()) << p;
    const std::uintmax_t half = fs::file_size(p) / 2;
    const Signal cut = read_signal(cut_copy(p, path("cut" + p.extension().string()), half).string());
    EXPECT_TRUE(cut.truncated) << p;
    EXPECT_GT(cut.samples.size(), 0u) << p;
    EXPECT_LT(cut.samples.size(), x.size()) << p;
    if ((format & SF_FORMAT_TYPEMASK) == SF_FORMAT_WAV) {
      EXPECT_EQ(cut.samples.size(), (x.size() * 2 - half) / 2) << p;  // PCM16: 2 bytes a sample
    }
    for (std::size_t i = 0; i < cut.samples.size(); i += 997)
      EXPECT_NEAR(cut.samples[i], x[i], 1e-4) << p << " " << i;
  }
}

// matio reads a cut variable without complaint (zeros, or whatever its buffer held): the reader
// checks the file's layout, refuses a cut signal variable and reads an intact one.
TEST_F(SignalFiles, TruncatedMat) {
  for (auto compression : {MAT_COMPRESSION_NONE, MAT_COMPRESSION_ZLIB}) {
    SCOPED_TRACE(compression == MAT_COMPRESSION_NONE ? "plain" : "zlib");
    const fs::path p = path("normal_0_97.mat");
    fs::remove(p);
    {
      mat_t* mat = Mat_CreateVer(p.c_str(), nullptr, MAT_FT_MAT5);
      ASSERT_NE(mat, nullptr);
      const auto de = ramp(1000, 1.0);
      size_t dims[2] = {de.size(), 1};
      for (const auto& [name, values] : {std::pair<const char*, std::vector<double>>{"X097_DE_time", de},
                                         std::pair<const char*, std::vector<double>>{"X097RPM", {1796.0}}}) {
        dims[0] = values.size();
        matvar_t* m =
            Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, const_cast<double*>(values.data()), 0);
        ASSERT_EQ(Mat_VarWrite(mat, m, compression), 0);
        Mat_VarFree(m);
      }
      Mat_Close(mat);
    }
    const Signal whole = read_signal(p.string());
    EXPECT_FALSE(whole.truncated);
    EXPECT_NEAR(whole.shaft_speed_hz_hint, 1796.0 / 60.0, 1e-9);

    // The last byte off: the RPM variable is cut, the signal intact.
    const Signal rpm_cut = read_signal(cut_copy(p, path("rpm_cut_97.mat"), 1).string());
    EXPECT_TRUE(rpm_cut.truncated);
    EXPECT_EQ(rpm_cut.samples, whole.samples);
    EXPECT_EQ(rpm_cut.shaft_speed_hz_hint, 0.0);  // not read from a cut variable

    // Into the signal's data: refused, naming the file and saying why.
    const fs::path deep = cut_copy(p, path("deep_cut_97.mat"), 3000);
    try {
      const Signal s = read_signal(deep.string());
      ADD_FAILURE() << "read " << s.samples.size() << " samples of a cut variable";
    } catch (const SignalError& e) {
      EXPECT_NE(std::string(e.what()).find(deep.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
    }
  }
}

// Issue 13, item 7: the MAT reader multiplied the dimensions without checking for overflow, so a
// damaged header whose dimensions multiply to 2^64 counted as an empty variable and another was
// chosen silently; reading it must say it is damaged.
TEST_F(SignalFiles, Issue13MatDimensionsThatOverflowAreDamage) {
  const fs::path p = path("dims.mat");
  {
    mat_t* mat = Mat_CreateVer(p.c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    mat_double(mat, "a", ramp(1000, 1.0));
    const auto values = ramp(1000, 2.0);
    size_t dims[3] = {10, 10, 10};
    matvar_t* m = Mat_VarCreate("b", MAT_C_DOUBLE, MAT_T_DOUBLE, 3, dims, const_cast<double*>(values.data()), 0);
    ASSERT_EQ(Mat_VarWrite(mat, m, MAT_COMPRESSION_NONE), 0);
    Mat_VarFree(m);
    Mat_Close(mat);
  }
  // b's dimensions subelement: miINT32 (5), 12 bytes, 10 10 10 (little-endian) -> 2^22 x 2^21 x 2^21.
  std::string bytes;
  {
    std::ifstream in(p, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string tag("\x05\0\0\0\x0c\0\0\0\x0a\0\0\0\x0a\0\0\0\x0a\0\0\0", 20);
  const auto at = bytes.find(tag);
  ASSERT_NE(at, std::string::npos);
  const std::uint32_t big[3] = {1u << 22, 1u << 21, 1u << 21};
  std::memcpy(bytes.data() + at + 8, big, sizeof big);
  std::ofstream(p, std::ios::binary) << bytes;

  try {
    const Signal s = read_signal(p.string());
    ADD_FAILURE() << "read variable '" << s.variable << "' and ignored the damaged one";
  } catch (const SignalError& e) {
    EXPECT_NE(std::string(e.what()).find("variables: a, b"), std::string::npos) << e.what();
  }
  ReadOptions o;
  o.variable = "b";
  EXPECT_THROW(read_signal(p.string(), o), SignalError);
  o.variable = "a";
  EXPECT_EQ(read_signal(p.string(), o).samples.size(), 1000u);
}

TEST_F(SignalFiles, MissingAndUnreadableFiles) {
  for (const char* n : {"none.wav", "none.csv", "none.mat", "none.f32"}) {
    try {
      read_signal(path(n).string());
      FAIL() << n;
    } catch (const SignalError& e) {
      EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(read_signal(text("x.wav", "not audio").string()), SignalError);
  EXPECT_THROW(read_signal(text("x.mat", "not matlab").string()), SignalError);
  ReadOptions raw;
  raw.format = Format::raw_f32;
  EXPECT_THROW(read_signal(dir_.string(), raw), SignalError);
}

// CWRU: variables X<rec>_DE_time / _FE_time / X<rec>RPM, record numbers not always the file's.
TEST_F(SignalFiles, MatCwruDriveEndByRecordAndSuffix) {
  {
    mat_t* mat = Mat_CreateVer(path("normal_0_97.mat").c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    mat_double(mat, "X098_DE_time", ramp(500, 2.0));
    mat_double(mat, "X097_DE_time", ramp(600, 1.0));
    mat_double(mat, "X097_FE_time", ramp(600, 3.0));
    mat_double(mat, "X097RPM", {1796.0});
    Mat_Close(mat);
  }
  const Signal s = read_signal(path("normal_0_97.mat").string());
  EXPECT_EQ(s.variable, "X097_DE_time");  // the file's record number breaks the tie
  EXPECT_EQ(s.samples.size(), 600u);
  EXPECT_NEAR(s.shaft_speed_hz_hint, 1796.0 / 60.0, 1e-9);
  ReadOptions o;
  o.variable = "*_FE_time";
  const Signal fe = read_signal(path("normal_0_97.mat").string(), o);
  EXPECT_EQ(fe.variable, "X097_FE_time");
  EXPECT_NEAR(fe.samples[100], 3.0 * std::sin(1.0), 1e-6);
  o.variable = "X100_DE_time";
  try {
    read_signal(path("normal_0_97.mat").string(), o);
    FAIL();
  } catch (const SignalError& e) {
    EXPECT_NE(std::string(e.what()).find("X097_DE_time"), std::string::npos) << "lists the variables: " << e.what();
  }
  {  // record number in the name does not match the file: the only _DE_time variable is taken
    mat_t* mat = Mat_CreateVer(path("12k_Drive_End_B007_0_118.mat").c_str(), nullptr, MAT_FT_MAT5);
    mat_double(mat, "X119_DE_time", ramp(300, 1.0));
    Mat_Close(mat);
  }
  EXPECT_EQ(read_signal(path("12k_Drive_End_B007_0_118.mat").string()).variable, "X119_DE_time");
}

// MFPT: a zlib-compressed struct `bearing` with sr, gs, rate, load.
TEST_F(SignalFiles, MatMfptCompressedStruct) {
  {
    mat_t* mat = Mat_CreateVer(path("mfpt.mat").c_str(), nullptr, MAT_FT_MAT5);
    ASSERT_NE(mat, nullptr);
    const char* fields[] = {"sr", "gs", "load", "rate"};
    size_t one[2] = {1, 1};
    matvar_t* st = Mat_VarCreateStruct("bearing", 2, one, fields, 4);
    std::uint16_t sr = 48828;
    std::uint8_t rate = 25;
    double load = 270;
    const auto gs = ramp(1000, 0.5);
    size_t gdims[2] = {gs.size(), 1};
    Mat_VarSetStructFieldByName(st, "sr", 0, Mat_VarCreate("sr", MAT_C_UINT16, MAT_T_UINT16, 2, one, &sr, 0));
    Mat_VarSetStructFieldByName(st, "rate", 0, Mat_VarCreate("rate", MAT_C_UINT8, MAT_T_UINT8, 2, one, &rate, 0));
    Mat_VarSetStructFieldByName(st, "load", 0, Mat_VarCreate("load", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &load, 0));
    Mat_VarSetStructFieldByName(st, "gs", 0,
                                Mat_VarCreate("gs", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, gdims, const_cast<double*>(gs.data()), 0));
    ASSERT_EQ(Mat_VarWrite(mat, st, MAT_COMPRESSION_ZLIB), 0);
    Mat_VarFree(st);
    Mat_Close(mat);
  }
  const Signal s = read_signal(path("mfpt.mat").string());
  EXPECT_EQ(s.variable, "bearing.gs");
  EXPECT_EQ(s.samples.size(), 1000u);
  EXPECT_DOUBLE_EQ(s.sample_rate_hz, 48828.0);
  EXPECT_DOUBLE_EQ(s.shaft_speed_hz_hint, 25.0);
  EXPECT_NEAR(s.samples[500], 0.5 * std::sin(5.0), 1e-6);
  ReadOptions o;
  o.variable = "bearing.nope";
  EXPECT_THROW(read_signal(path("mfpt.mat").string(), o), SignalError);
}

TEST(SignalSharedData, DevRecordsReadWithTheirSampleCounts) {
  const std::string index = kShared + "/dev-records.json";
  if (!fs::exists(index)) GTEST_SKIP() << "shared data absent: " << index;
  std::ifstream in(index);
  for (const auto& rec : nlohmann::json::parse(in)) {
    const std::string file = kShared + "/" + rec.at("file").get<std::string>();
    const Signal s = read_signal(file);
    EXPECT_EQ(s.samples.size(), rec.at("samples").get<std::size_t>()) << file;
    if (s.sample_rate_hz > 0) {
      EXPECT_NEAR(s.sample_rate_hz, rec.at("sample_rate_hz").get<double>(), 1.0) << file;
    }
    EXPECT_GT(s.shaft_speed_hz_hint, 0.0) << file;
    for (float v : s.samples) ASSERT_TRUE(std::isfinite(v)) << file;
  }
}

// The sidecar contract: every shared sidecar (holdout and simulated) parses.
TEST(SignalMeta, SharedSidecarsParse) {
  int n = 0;
  for (const char* sub : {"holdout", "simulated"}) {
    const fs::path d = fs::path(kShared) / sub;
    if (!fs::exists(d)) continue;
    for (const auto& e : fs::directory_iterator(d)) {
      if (e.path().extension() != ".json") continue;
      const SignalMeta m = load_signal_meta(e.path().string());
      EXPECT_GT(m.sample_rate_hz, 0.0) << e.path();
      EXPECT_GT(m.machine.nominal_reference_hz(), 0.0) << e.path();
      EXPECT_EQ(fs::path(e.path()).replace_extension(".wav").filename().string(), m.signal);
      if (std::string(sub) == "simulated") {
        EXPECT_TRUE(m.machine.has_gearbox);
        EXPECT_EQ(m.machine.rotating_race, diag::RotatingRace::outer);
      }
      ++n;
    }
  }
  if (n == 0) GTEST_SKIP() << "shared data absent: " << kShared;
}

TEST_F(SignalFiles, SidecarProblemsCarryPointers) {
  const fs::path p = text("m.json", R"({"signal": "x.wav", "sample_rate_hz": -5, "rotating_race": "inner",
      "bearing": {"rolling_elements": 9, "pitch_diameter_m": 0.039}, "colour": "blue"})");
  try {
    load_signal_meta(p.string());
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_TRUE(problem_at(e, "/sample_rate_hz"));
    EXPECT_TRUE(problem_at(e, "/shaft_speed_hz"));
    EXPECT_TRUE(problem_at(e, "/bearing/element_diameter_m"));
    EXPECT_TRUE(problem_at(e, "/colour"));
  }
  EXPECT_THROW(load_signal_meta(path("absent.json").string()), config::ConfigError);
  EXPECT_THROW(load_signal_meta(text("bad.json", "{ not json").string()), config::ConfigError);
}

TEST_F(SignalFiles, SidecarFaultFrequenciesMustBeNumbers) {
  const fs::path p = text("f.json", R"({"sample_rate_hz": 20000, "rotating_race": "outer", "shaft_speed_hz": 11.1,
      "bearing": {"rolling_elements": 8, "element_diameter_m": 0.01, "pitch_diameter_m": 0.07},
      "fault_frequencies_hz": {"bpfi_hz": "fast", "bpfo_hz": -1}})");
  try {
    load_signal_meta(p.string());
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_TRUE(problem_at(e, "/fault_frequencies_hz/bpfi_hz"));
    EXPECT_TRUE(problem_at(e, "/fault_frequencies_hz/bpfo_hz"));
  }
}

TEST_F(SignalFiles, SidecarWriteReadRoundTrip) {
  SignalMeta m;
  m.signal = "sim.wav";
  m.quantity = "angular_speed";
  m.unit = "rad/s";
  m.sample_rate_hz = 10000;
  m.machine.rotating_race = diag::RotatingRace::outer;
  m.machine.has_gearbox = true;
  m.machine.gearbox.carrier_speed_hz = 4.377;
  m.machine.shaft_speed_hz = m.machine.race_speed_hz(4.377);
  m.fault_frequencies_hz = {{"bpfi_hz", 50.79}, {"bpfo_hz", 38.09}};
  const SignalMeta back = load_signal_meta(text("rt.json", to_json_text(m)).string());
  EXPECT_EQ(back.signal, "sim.wav");
  EXPECT_EQ(back.fault_frequencies_hz, m.fault_frequencies_hz);
  EXPECT_TRUE(back.machine.has_gearbox);
  EXPECT_NEAR(back.machine.shaft_speed_hz, m.machine.shaft_speed_hz, 1e-9);
  EXPECT_EQ(back.machine.bearing.rolling_elements, 8);
  EXPECT_EQ(default_sidecar_path("/a/b/h01.wav"), "/a/b/h01.json");
  EXPECT_EQ(default_sidecar_path("rec"), "rec.json");
}

TEST(SignalRate, Reconcile) {
  EXPECT_DOUBLE_EQ(reconcile_sample_rate("f", 20000, 20000, 0), 20000);
  EXPECT_DOUBLE_EQ(reconcile_sample_rate("f", 0, 12000, 0), 12000);
  EXPECT_DOUBLE_EQ(reconcile_sample_rate("f", 20000, 0, 0), 20000);
  EXPECT_DOUBLE_EQ(reconcile_sample_rate("f", 20000, 48000, 25000), 25000);  // the command line wins
  EXPECT_THROW(reconcile_sample_rate("f", 20000, 48000, 0), SignalError);    // wrong rate in the sidecar
  EXPECT_THROW(reconcile_sample_rate("f", 0, 0, 0), SignalError);
  EXPECT_THROW(reconcile_sample_rate("f", -1, 0, 0), SignalError);
}
