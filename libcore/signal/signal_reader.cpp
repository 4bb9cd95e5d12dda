// SPDX-License-Identifier: Apache-2.0
#include "signal/signal_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string_view>

#include <sndfile.h>

namespace torsion::signal {

SignalError::SignalError(const std::string& path, const std::string& what)
    : std::runtime_error(path + ": " + what), path_(path) {}

const char* to_string(Format f) noexcept {
  switch (f) {
    case Format::automatic: return "auto";
    case Format::sndfile: return "sndfile";
    case Format::csv: return "csv";
    case Format::mat: return "mat";
    case Format::raw_f32: return "raw";
  }
  return "?";
}

Format parse_format(const std::string& n) {
  if (n == "auto") return Format::automatic;
  if (n == "wav" || n == "sndfile") return Format::sndfile;
  if (n == "csv" || n == "txt") return Format::csv;
  if (n == "mat") return Format::mat;
  if (n == "raw" || n == "f32") return Format::raw_f32;
  throw std::invalid_argument("unknown signal format '" + n + "' (auto, wav, csv, mat, raw)");
}

Format detect_format(const std::string& path) noexcept {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".csv" || ext == ".txt") return Format::csv;
  if (ext == ".mat") return Format::mat;
  if (ext == ".f32" || ext == ".raw" || ext == ".bin") return Format::raw_f32;
  return Format::sndfile;
}

namespace {

void require_readable(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SignalError(path, "no such file");
  if (std::filesystem::is_directory(path, ec)) throw SignalError(path, "is a directory, not a signal file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw SignalError(path, std::string("cannot open: ") + std::strerror(errno));
}

struct SndCloser {
  void operator()(SNDFILE* f) const noexcept { sf_close(f); }
};

// Splits a CSV row into fields on , ; tab or blanks.
std::vector<std::string_view> split_row(std::string_view line) {
  std::vector<std::string_view> out;
  const bool has_delim = line.find_first_of(",;\t") != std::string_view::npos;
  std::size_t i = 0;
  while (i <= line.size()) {
    std::size_t j = has_delim ? line.find_first_of(",;\t", i) : line.find_first_of(" ", i);
    if (j == std::string_view::npos) j = line.size();
    std::string_view f = line.substr(i, j - i);
    while (!f.empty() && std::isspace(static_cast<unsigned char>(f.front()))) f.remove_prefix(1);
    while (!f.empty() && std::isspace(static_cast<unsigned char>(f.back()))) f.remove_suffix(1);
    if (has_delim || !f.empty()) out.push_back(f);
    i = j + 1;
  }
  return out;
}

bool parse_number(std::string_view s, double& v) {
  if (s.empty()) return false;
  const std::string tmp(s);
  char* end = nullptr;
  errno = 0;
  v = std::strtod(tmp.c_str(), &end);
  return end == tmp.c_str() + tmp.size() && errno != ERANGE;
}

}  // namespace

Signal read_sndfile(const std::string& path, const ReadOptions& o) {
  require_readable(path);
  SF_INFO info{};
  std::unique_ptr<SNDFILE, SndCloser> f(sf_open(path.c_str(), SFM_READ, &info));
  if (!f) throw SignalError(path, std::string("not a readable sound file: ") + sf_strerror(nullptr));
  if (info.frames <= 0) throw SignalError(path, "holds no samples");
  if (info.channels <= 0 || o.channel >= static_cast<std::size_t>(info.channels))
    throw SignalError(path, "has " + std::to_string(info.channels) + " channel(s); channel " +
                                std::to_string(o.channel) + " asked for");
  // Float data is read as stored; PCM is scaled to [-1, 1] (libsndfile's default).
  // The header's frame count is not trusted for sizing (a damaged header can claim 2^34
  // frames): read in blocks until the data ends.
  const auto chans = static_cast<std::size_t>(info.channels);
  constexpr sf_count_t kBlockFrames = 65536;
  std::vector<float> block(static_cast<std::size_t>(kBlockFrames) * chans);
  Signal s;
  s.format = Format::sndfile;
  s.sample_rate_hz = info.samplerate;
  s.variable = "channel " + std::to_string(o.channel);
  for (;;) {
    const sf_count_t got = sf_readf_float(f.get(), block.data(), kBlockFrames);
    if (got <= 0) break;
    for (sf_count_t i = 0; i < got; ++i) s.samples.push_back(block[static_cast<std::size_t>(i) * chans + o.channel]);
  }
  if (s.samples.empty()) throw SignalError(path, "could not read samples: " + std::string(sf_strerror(f.get())));
  return s;
}

Signal read_csv(const std::string& path, const ReadOptions& o) {
  require_readable(path);
  std::ifstream in(path);
  Signal s;
  s.format = Format::csv;
  s.variable = "column " + std::to_string(o.column);
  std::string line;
  std::size_t line_no = 0;
  bool seen_data = false, seen_header = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::string_view v(line);
    while (!v.empty() && std::isspace(static_cast<unsigned char>(v.front()))) v.remove_prefix(1);
    if (v.empty() || v.front() == '#') continue;
    const auto fields = split_row(v);
    double x = 0;
    const bool ok = o.column < fields.size() && parse_number(fields[o.column], x);
    if (!ok) {
      if (!seen_data && !seen_header) {  // one header line
        seen_header = true;
        continue;
      }
      throw SignalError(path, "line " + std::to_string(line_no) + ": no number in column " + std::to_string(o.column) +
                                  " (" + std::to_string(fields.size()) + " field(s))");
    }
    seen_data = true;
    s.samples.push_back(static_cast<float>(x));
  }
  if (s.samples.empty()) throw SignalError(path, "holds no samples");
  return s;
}

Signal read_raw_f32(const std::string& path, const ReadOptions&) {
  require_readable(path);
  const auto bytes = std::filesystem::file_size(path);
  if (bytes == 0) throw SignalError(path, "holds no samples");
  if (bytes % sizeof(float) != 0)
    throw SignalError(path, "size " + std::to_string(bytes) + " bytes is not a whole number of float32 samples");
  Signal s;
  s.format = Format::raw_f32;
  s.variable = "float32";
  s.samples.resize(bytes / sizeof(float));
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(s.samples.data()), static_cast<std::streamsize>(bytes));
  if (!in) throw SignalError(path, "short read");
  return s;
}

Signal read_signal(const std::string& path, const ReadOptions& o) {
  const Format f = o.format == Format::automatic ? detect_format(path) : o.format;
  switch (f) {
    case Format::csv: return read_csv(path, o);
    case Format::mat: return read_mat(path, o);
    case Format::raw_f32: return read_raw_f32(path, o);
    case Format::sndfile:
    case Format::automatic: break;
  }
  return read_sndfile(path, o);
}

double reconcile_sample_rate(const std::string& path, double file_hz, double sidecar_hz, double cli_hz) {
  auto bad = [](double v) { return !(v >= 0) || !std::isfinite(v); };
  if (bad(file_hz) || bad(sidecar_hz) || bad(cli_hz)) throw SignalError(path, "sample rate must be finite and > 0");
  if (cli_hz > 0) return cli_hz;
  if (file_hz > 0 && sidecar_hz > 0 && std::abs(file_hz - sidecar_hz) > 1e-3 * std::max(file_hz, sidecar_hz)) {
    std::ostringstream m;
    m << "wrong sample rate: the file says " << file_hz << " Hz, its sidecar says " << sidecar_hz
      << " Hz (give --rate to override)";
    throw SignalError(path, m.str());
  }
  if (sidecar_hz > 0) return sidecar_hz;
  if (file_hz > 0) return file_hz;
  throw SignalError(path, "no sample rate: the file has none and no sidecar or --rate gives one");
}

}  // namespace torsion::signal
