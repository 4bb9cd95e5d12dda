// SPDX-License-Identifier: Apache-2.0
#include "signal/signal_reader.hpp"
#include "signal/sndfile_errors.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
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

// Bytes that a RIFF/RIFX WAV's 'data' chunk, or a FORM AIFF/AIFC's 'SSND' chunk, declares beyond
// the end of the file (libsndfile quietly shortens the chunk to what is there): 0 if it fits, if
// the file is no such container or has no such chunk, and for the "length unknown" 0xFFFFFFFF
// that streaming writers leave. Reads chunk headers only.
std::uint64_t missing_data_bytes(const std::string& path) {
  std::error_code ec;
  const std::uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return 0;
  std::ifstream f(path, std::ios::binary);
  unsigned char h[12];
  if (!f.read(reinterpret_cast<char*>(h), sizeof h)) return 0;
  const auto is = [](const unsigned char* p, const char* id) { return std::memcmp(p, id, 4) == 0; };
  bool big_endian = false;
  const char* data_id = "data";
  if (is(h, "RIFF") && is(h + 8, "WAVE")) {
    big_endian = false;
  } else if (is(h, "RIFX") && is(h + 8, "WAVE")) {
    big_endian = true;
  } else if (is(h, "FORM") && (is(h + 8, "AIFF") || is(h + 8, "AIFC"))) {
    big_endian = true;
    data_id = "SSND";
  } else {
    return 0;
  }
  std::uint64_t at = 12;
  for (int chunk = 0; chunk < 4096 && at + 8 <= size; ++chunk) {
    unsigned char c[8];
    f.seekg(static_cast<std::streamoff>(at));
    if (!f.read(reinterpret_cast<char*>(c), sizeof c)) return 0;
    const auto b = [&](int i) { return static_cast<std::uint32_t>(c[i]); };
    const std::uint32_t len = big_endian ? (b(4) << 24 | b(5) << 16 | b(6) << 8 | b(7))
                                         : (b(7) << 24 | b(6) << 16 | b(5) << 8 | b(4));
    if (is(c, data_id)) {
      if (len == 0xFFFFFFFFu) return 0;
      const std::uint64_t end = at + 8 + len;
      return end > size ? end - size : 0;
    }
    at += 8 + std::uint64_t{len} + (len & 1u);  // chunks are padded to an even size
  }
  return 0;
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

namespace {

// The refusal for a signal longer than ReadOptions::max_samples; `how_many` says what is known
// ("declares 536870912 frames", "holds more than ...").
SignalError over_limit_error(const std::string& path, const std::string& how_many, std::size_t limit) {
  return SignalError(path, how_many + ", over the limit of " + std::to_string(limit) +
                               " samples (held in memory whole, a longer signal could need GB before "
                               "anything is analysed)");
}

// Whether `n` samples are over the limit: throws in refuse mode, says so in cut mode.
bool over_limit(const std::string& path, const ReadOptions& o, std::uint64_t n, const std::string& how_many) {
  if (o.max_samples == 0 || n <= o.max_samples) return false;
  if (o.over_limit == OverLimit::refuse) throw over_limit_error(path, how_many, o.max_samples);
  return true;
}

}  // namespace

Signal read_sndfile(const std::string& path, const ReadOptions& o) {
  require_readable(path);
  SF_INFO info{};
  std::unique_ptr<SNDFILE, SndCloser> f(sf_open(path.c_str(), SFM_READ, &info));
  if (!f) throw SignalError(path, sndfile_open_error(path, sf_strerror(nullptr)));
  if (info.frames <= 0) throw SignalError(path, "holds no samples");
  if (info.channels <= 0 || o.channel >= static_cast<std::size_t>(info.channels))
    throw SignalError(path, "has " + std::to_string(info.channels) + " channel(s); channel " +
                                std::to_string(o.channel) + " asked for");
  const int major = info.format & SF_FORMAT_TYPEMASK;
  const bool counted = major != SF_FORMAT_OGG && major != SF_FORMAT_MPEG && info.frames != SF_COUNT_MAX;
  // Checked before a sample is decoded: an 8 MB FLAC of silence declares 2^29 frames.
  if (counted) over_limit(path, o, static_cast<std::uint64_t>(info.frames),
                          "declares " + std::to_string(info.frames) + " frames");
  // Float data is read as stored; PCM is scaled to [-1, 1] (libsndfile's default).
  // The header's frame count is not trusted for sizing (a damaged header can claim 2^34
  // frames): read in blocks of at most 2^18 samples (all channels) until the data or the limit ends.
  // Sized in samples, not frames: in frames a 4 KB header claiming 1024 channels made the block
  // 256 MiB (fuzz_signal_file, docs/fuzzing.md).
  const auto chans = static_cast<std::size_t>(info.channels);
  const auto block_frames = static_cast<sf_count_t>(std::max<std::size_t>(1, (std::size_t{1} << 18) / chans));
  std::vector<float> block(static_cast<std::size_t>(block_frames) * chans);
  Signal s;
  s.format = Format::sndfile;
  s.sample_rate_hz = info.samplerate;
  s.variable = "channel " + std::to_string(o.channel);
  // One frame past the limit is asked for so that a stream without a count still shows it is longer.
  const std::uint64_t want = o.max_samples == 0 ? UINT64_MAX : std::uint64_t{o.max_samples} + 1;
  sf_count_t frames = 0;
  while (static_cast<std::uint64_t>(frames) < want) {
    const auto ask = static_cast<sf_count_t>(std::min<std::uint64_t>(static_cast<std::uint64_t>(block_frames),
                                                                     want - static_cast<std::uint64_t>(frames)));
    const sf_count_t got = sf_readf_float(f.get(), block.data(), ask);
    if (got <= 0) break;
    frames += got;
    for (sf_count_t i = 0; i < got; ++i) s.samples.push_back(block[static_cast<std::size_t>(i) * chans + o.channel]);
  }
  if (s.samples.empty()) throw SignalError(path, "could not read samples: " + std::string(sf_strerror(f.get())));
  if (over_limit(path, o, s.samples.size(), "has more than " + std::to_string(o.max_samples) + " frames")) {
    s.samples.resize(o.max_samples);
    s.cut_at_limit = true;
    return s;  // not read to its end: whether it is cut short is not known
  }
  // Cut short: fewer frames decoded than the header counts (FLAC and most others; not for the
  // lossy streams, whose count may be an estimate), or - WAV, AIFF, where libsndfile shortens the
  // count to the file - a data chunk declared longer than the file.
  s.truncated = (counted && frames < info.frames) || missing_data_bytes(path) > 0;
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
    if (over_limit(path, o, s.samples.size() + 1, "has more than " + std::to_string(o.max_samples) + " rows")) {
      s.cut_at_limit = true;
      break;
    }
    s.samples.push_back(static_cast<float>(x));
  }
  if (s.samples.empty()) throw SignalError(path, "holds no samples");
  return s;
}

Signal read_raw_f32(const std::string& path, const ReadOptions& o) {
  // Raw data has no header: its length is the file's size, which only a regular file has (a
  // FIFO or /dev/zero made file_size throw a bare "filesystem error"; opening a FIFO blocks).
  std::error_code ec;
  const auto type = std::filesystem::status(path, ec).type();
  if (type != std::filesystem::file_type::regular && type != std::filesystem::file_type::directory &&
      type != std::filesystem::file_type::not_found)
    throw SignalError(path, "is not a regular file: raw float32 data is read by the file's size");
  require_readable(path);
  const auto bytes = std::filesystem::file_size(path, ec);
  if (ec) throw SignalError(path, "cannot get its size: " + ec.message());
  if (bytes == 0) throw SignalError(path, "holds no samples");
  if (bytes < sizeof(float))
    throw SignalError(path, "size " + std::to_string(bytes) + " bytes is less than one float32 sample");
  Signal s;
  s.format = Format::raw_f32;
  s.variable = "float32";
  // A size that is not a multiple of 4: a file cut short; the whole samples are read, the
  // trailing bytes dropped.
  s.truncated = bytes % sizeof(float) != 0;
  std::size_t n = bytes / sizeof(float);
  if (over_limit(path, o, n, "holds " + std::to_string(n) + " float32 samples")) {
    n = o.max_samples;
    s.cut_at_limit = true;
    s.truncated = false;  // the end was not read
  }
  s.samples.resize(n);
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(s.samples.data()),
          static_cast<std::streamsize>(s.samples.size() * sizeof(float)));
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
