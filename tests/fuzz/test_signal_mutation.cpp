// SPDX-License-Identifier: Apache-2.0
// Mutation fuzzing of signal sidecars and signal files (the gcc build's counterpart of
// fuzz_signal_meta and fuzz_signal_file). Sidecars: only problems with pointers into the
// document, never an exception while parsing, only ConfigError from load_signal_meta. Files:
// small valid WAV / AIFF / FLAC / CSV / MAT (plain and compressed) / raw files written here with
// libsndfile and matio, and the reference WAV of tests/data, damaged thousands of times:
// read_signal returns samples or throws SignalError, nothing else. If a run crashes, the input
// that did it is still in the torsion-fuzz-* scratch directory under $TMPDIR.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <matio.h>
#include <sndfile.h>

#include "config/json_reader.hpp"
#include "fuzz_support.hpp"
#include "mutate_json.hpp"
#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"

namespace {

using namespace torsion;
using nlohmann::json;

// Mutated strings may hold invalid UTF-8: the text then carries U+FFFD (parse_document would
// refuse the raw bytes anyway; mutate_bytes covers that).
std::string safe_dump(const json& doc, int indent = -1) {
  return doc.dump(indent, ' ', false, json::error_handler_t::replace);
}
using Bytes = std::vector<std::uint8_t>;

Bytes read_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string data_path(const std::string& name) { return std::string(TORSION_TEST_DATA_DIR) + "/" + name; }

// Parses a sidecar text; "" or why the run is wrong.
std::string run_sidecar(const std::string& text, bool& clean) {
  config::Problems problems;
  json doc;
  try {
    doc = config::parse_document(text, problems);
    if (problems.empty()) {
      config::ObjectReader r(doc, "", problems);
      signal::SignalMeta meta;
      signal::parse_signal_meta(r, meta);
    }
  } catch (const std::exception& e) {
    return std::string("parse threw ") + typeid(e).name() + ": " + e.what();
  }
  clean = problems.empty();
  if (doc.is_null()) return problems.size() == 1 ? "" : "bad syntax report";
  return fuzz::check_problems(doc, problems.list());
}

std::vector<json> sidecar_seeds() {
  std::vector<json> seeds;
  for (const char* name : {"ref-healthy.json", "ref-inner_race.json"}) {
    std::ifstream in(data_path(name));
    if (in) seeds.push_back(json::parse(in));
  }
  // An ordinary bearing (no gearbox), the holdout shape.
  seeds.push_back(json::parse(R"({"signal": "h01.wav", "quantity": "acceleration", "unit": "g",
    "sample_rate_hz": 48828.0, "shaft_speed_hz": 25.0, "rotating_race": "inner",
    "bearing": {"rolling_elements": 8, "element_diameter_m": 0.005969, "pitch_diameter_m": 0.031623,
                "contact_angle_deg": 0.0, "designation": "6205"}, "note": "n"})"));
  return seeds;
}

void write_sndfile(const std::string& path, int format, int channels, int rate, int frames) {
  SF_INFO info{};
  info.samplerate = rate;
  info.channels = channels;
  info.format = format;
  SNDFILE* f = sf_open(path.c_str(), SFM_WRITE, &info);
  ASSERT_NE(f, nullptr) << sf_strerror(nullptr);
  std::vector<float> x(static_cast<std::size_t>(frames * channels));
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5f * static_cast<float>(std::sin(0.05 * static_cast<double>(i)));
  sf_writef_float(f, x.data(), frames);
  sf_close(f);
}

void write_mat(const std::string& path, matio_compression compression) {
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, MAT_FT_MAT5);
  ASSERT_NE(mat, nullptr);
  std::vector<double> v(200);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = std::sin(0.1 * static_cast<double>(i));
  size_t dims[2] = {v.size(), 1};
  matvar_t* de = Mat_VarCreate("X097_DE_time", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, v.data(), 0);
  Mat_VarWrite(mat, de, compression);
  Mat_VarFree(de);
  double rpm = 1796;
  size_t one[2] = {1, 1};
  matvar_t* r = Mat_VarCreate("X097RPM", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, one, &rpm, 0);
  Mat_VarWrite(mat, r, compression);
  Mat_VarFree(r);
  const char* fields[] = {"sr", "gs", "rate"};
  matvar_t* st = Mat_VarCreateStruct("bearing", 2, one, fields, 3);
  std::uint16_t sr = 48828;
  std::uint8_t rate = 25;
  std::vector<float> gs(100, 0.25f);
  size_t gdims[2] = {1, gs.size()};
  Mat_VarSetStructFieldByName(st, "sr", 0, Mat_VarCreate("sr", MAT_C_UINT16, MAT_T_UINT16, 2, one, &sr, 0));
  Mat_VarSetStructFieldByName(st, "rate", 0, Mat_VarCreate("rate", MAT_C_UINT8, MAT_T_UINT8, 2, one, &rate, 0));
  Mat_VarSetStructFieldByName(st, "gs", 0, Mat_VarCreate("gs", MAT_C_SINGLE, MAT_T_SINGLE, 2, gdims, gs.data(), 0));
  Mat_VarWrite(mat, st, compression);
  Mat_VarFree(st);
  Mat_Close(mat);
}

struct Seed {
  std::string name;  // file name (its extension picks the reader)
  Bytes bytes;
};

Bytes mutate_file(Bytes b, std::mt19937_64& rng) {
  static const std::uint32_t kWords[] = {0, 1, 2, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu, 0xFFFFu, 44, 1024, 0x10000u};
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int i = 0; i < n && !b.empty(); ++i) {
    // Headers are where parsers go wrong: three mutations in four land in the first 256 bytes.
    const std::size_t span = rng() % 4 != 0 ? std::min<std::size_t>(b.size(), 256) : b.size();
    const std::size_t pos = rng() % span;
    switch (rng() % 6) {
      case 0: b[pos] = static_cast<std::uint8_t>(rng()); break;
      case 1: b[pos] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
      case 2:
        if (pos + 4 <= b.size()) {
          const std::uint32_t w = kWords[rng() % (sizeof(kWords) / sizeof(kWords[0]))];
          std::memcpy(&b[pos], &w, 4);
        }
        break;
      case 3: b.resize(pos); break;
      case 4: b.erase(b.begin() + static_cast<std::ptrdiff_t>(pos), b.begin() + static_cast<std::ptrdiff_t>(std::min(b.size(), pos + 1 + rng() % 16))); break;
      default: b.insert(b.begin() + static_cast<std::ptrdiff_t>(pos), 1 + rng() % 8, static_cast<std::uint8_t>(rng())); break;
    }
  }
  return b;
}

std::string hex_head(const Bytes& b) {
  static const char* const kHex = "0123456789abcdef";
  std::string s;
  for (std::size_t i = 0; i < std::min<std::size_t>(b.size(), 96); ++i) {
    s += kHex[b[i] >> 4];
    s += kHex[b[i] & 15];
  }
  return s + (b.size() > 96 ? "..." : "") + " (" + std::to_string(b.size()) + " bytes)";
}

}  // namespace

TEST(SignalFuzz, SidecarSeedsAreClean) {
  for (const json& seed : sidecar_seeds()) {
    bool clean = false;
    EXPECT_EQ(run_sidecar(seed.dump(), clean), "");
    EXPECT_TRUE(clean) << seed.dump(1);
  }
  EXPECT_EQ(sidecar_seeds().size(), 3u) << "tests/data/ref-*.json missing";
}

TEST(SignalFuzz, SidecarMutationsOnlyReportProblemsWithPointersIntoTheDocument) {
  const std::vector<json> seeds = sidecar_seeds();
  std::mt19937_64 rng(106304);
  int clean_runs = 0;
  constexpr int kRuns = 20000;
  for (int i = 0; i < kRuns; ++i) {
    json doc = seeds[rng() % seeds.size()];
    for (int m = 1 + static_cast<int>(rng() % 3); m > 0; --m) fuzz::mutate_once(doc, rng);
    const std::string text = i % 4 == 0 ? fuzz::mutate_bytes(safe_dump(doc), rng) : safe_dump(doc);
    bool clean = false;
    const std::string why = run_sidecar(text, clean);
    ASSERT_EQ(why, "") << "run " << i << ":\n" << text.substr(0, 4000);
    clean_runs += clean ? 1 : 0;
  }
  EXPECT_GT(clean_runs, 0);
  EXPECT_LT(clean_runs, kRuns / 2);
}

TEST(SignalFuzz, LoadSignalMetaThrowsOnlyConfigError) {
  const fuzz::ScratchDir dir;
  const std::vector<json> seeds = sidecar_seeds();
  std::mt19937_64 rng(4393);
  int thrown = 0;
  for (int i = 0; i < 1000; ++i) {
    json doc = seeds[rng() % seeds.size()];
    fuzz::mutate_once(doc, rng);
    const std::string text = i % 2 ? fuzz::mutate_bytes(safe_dump(doc, 1), rng) : safe_dump(doc, 1);
    const std::string path = dir.write("x.json", text.data(), text.size());
    try {
      (void)signal::load_signal_meta(path);
    } catch (const config::ConfigError& e) {
      ++thrown;
      EXPECT_EQ(e.source(), path);
      EXPECT_FALSE(e.problems().empty());
    } catch (const std::exception& e) {
      FAIL() << "load_signal_meta threw " << typeid(e).name() << ": " << e.what() << "\n" << text;
    }
  }
  EXPECT_GT(thrown, 300);
}

TEST(SignalFuzz, DamagedSignalFilesGiveSamplesOrSignalError) {
  const fuzz::ScratchDir dir;
  std::vector<Seed> seeds;
  auto add_file = [&](const std::string& name) { seeds.push_back({name, read_bytes((dir.path() / name).string())}); };
  const std::string d = dir.path().string() + "/";
  write_sndfile(d + "pcm16.wav", SF_FORMAT_WAV | SF_FORMAT_PCM_16, 2, 8000, 300);
  write_sndfile(d + "float.wav", SF_FORMAT_WAV | SF_FORMAT_FLOAT, 1, 20000, 300);
  write_sndfile(d + "ext.wav", SF_FORMAT_WAVEX | SF_FORMAT_PCM_24, 3, 44100, 100);
  write_sndfile(d + "pcm24.aiff", SF_FORMAT_AIFF | SF_FORMAT_PCM_24, 1, 48000, 300);
  write_sndfile(d + "pcm16.flac", SF_FORMAT_FLAC | SF_FORMAT_PCM_16, 1, 48000, 600);
  write_sndfile(d + "pcm16.au", SF_FORMAT_AU | SF_FORMAT_PCM_16, 1, 8000, 300);
  write_mat(d + "plain.mat", MAT_COMPRESSION_NONE);
  write_mat(d + "zlib.mat", MAT_COMPRESSION_ZLIB);
  for (const char* n : {"pcm16.wav", "float.wav", "ext.wav", "pcm24.aiff", "pcm16.flac", "pcm16.au", "plain.mat", "zlib.mat"})
    add_file(n);
  const std::string csv = "# exported\ntime,speed\n0,1.5\n0.001;2.5\n0.002\t-3e2\n0.003  4\n0.004,5,6\r\n";
  seeds.push_back({"x.csv", Bytes(csv.begin(), csv.end())});
  std::vector<float> raw(64, 1.25f);
  Bytes raw_bytes(raw.size() * 4);
  std::memcpy(raw_bytes.data(), raw.data(), raw_bytes.size());
  seeds.push_back({"x.raw", raw_bytes});
  {
    Bytes ref = read_bytes(data_path("ref-healthy.wav"));
    ASSERT_FALSE(ref.empty()) << "tests/data/ref-healthy.wav missing";
    ref.resize(4096);  // the header and the first samples: the data chunk then claims more than there is
    seeds.push_back({"ref.wav", ref});
  }
  for (const Seed& s : seeds) {  // every seed reads as it is
    const std::string p = dir.write("seed-" + s.name, s.bytes.data(), s.bytes.size());
    EXPECT_NO_THROW((void)signal::read_signal(p)) << s.name;
  }

  static const char* const kExtensions[] = {".wav", ".csv", ".mat", ".raw", ".flac", ""};
  static const char* const kVariables[] = {"", "*_DE_time", "bearing.gs", "bearing.sr", "X097RPM", "nothing.x"};
  std::mt19937_64 rng(20190304);
  int read_ok = 0, refused = 0;
  constexpr int kRuns = 3000;  // ~5 ms a file (write + open + read) on a loaded 2-core VM
  for (int i = 0; i < kRuns; ++i) {
    const Seed& seed = seeds[rng() % seeds.size()];
    const Bytes bytes = mutate_file(seed.bytes, rng);
    std::string name = seed.name;
    if (rng() % 8 == 0) name = "wrong" + std::string(kExtensions[rng() % 6]);  // the wrong reader
    const std::string path = dir.write(name, bytes.data(), bytes.size());
    signal::ReadOptions o;
    o.channel = rng() % 8 == 0 ? 1 : 0;
    o.column = rng() % 8 == 0 ? 1 + rng() % 3 : 0;
    if (rng() % 4 == 0) o.variable = kVariables[rng() % 6];
    try {
      const signal::Signal s = signal::read_signal(path, o);
      ASSERT_FALSE(s.samples.empty()) << name << ": " << hex_head(bytes);
      ++read_ok;
    } catch (const signal::SignalError& e) {
      ++refused;
      ASSERT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      const std::string kept = (std::filesystem::temp_directory_path() / ("torsion-fuzz-failure-" + name)).string();
      std::ofstream(kept, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                  static_cast<std::streamsize>(bytes.size()));
      FAIL() << "run " << i << ", " << name << " (kept as " << kept << ")" << ": read_signal threw " << typeid(e).name() << ": " << e.what()
             << "\ninput: " << hex_head(bytes);
    }
  }
  EXPECT_GT(read_ok, kRuns / 10);
  EXPECT_GT(refused, kRuns / 10);
}
