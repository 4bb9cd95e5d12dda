// SPDX-License-Identifier: Apache-2.0
#pragma once
// Reading recorded signals for offline analysis (torsion-analyze, tests): one channel as float
// samples, plus what the file itself says about its rate and speed.
//
// Formats (by extension, or forced):
// - WAV and the other formats libsndfile reads (float or PCM; PCM is scaled to [-1, 1] by
//   libsndfile): rate from the header; `channel` picks the channel.
// - CSV / TXT: one number per row in column `column` (0-based); separators ',', ';', tab or blanks;
//   '#' comment lines and one header line are skipped. No rate in the file.
// - MATLAB level-5 .mat (matio, compressed or not): `variable` names what to read - an exact name,
//   "*suffix" for the variable ending in suffix, or "struct.field". By default: the MFPT struct
//   `bearing` (field gs, rate from sr, shaft speed from rate), else the CWRU drive-end channel
//   (the variable ending in _DE_time; record numbers and variable names do not always match, so
//   the file name's record number only breaks ties), else the only numeric vector in the file.
//   CWRU's X<rec>RPM gives the shaft speed.
// - raw float32 little-endian (.f32, .raw, .bin): no rate in the file; a size that is not a
//   multiple of 4 reads the whole samples and sets Signal::truncated.
//
// Every failure throws SignalError naming the file and the reason (unreadable, empty, no such
// variable - with the list of variables present -, a malformed CSV row with its line number, a
// .mat file that looks truncated). A file cut short but still readable is read, with
// Signal::truncated set.

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace torsion::signal {

enum class Format { automatic, sndfile, csv, mat, raw_f32 };

const char* to_string(Format f) noexcept;
// "wav", "sndfile", "csv", "mat", "raw", "f32", "auto"; throws std::invalid_argument otherwise.
Format parse_format(const std::string& name);

// What a reader does with a signal longer than ReadOptions::max_samples.
enum class OverLimit {
  refuse,  // throw SignalError naming the length and the limit (nothing is read when a header says so)
  cut,     // keep the first max_samples samples and set Signal::cut_at_limit
};

struct ReadOptions {
  Format format = Format::automatic;
  std::string variable;    // MAT variable (see above); empty: the default choice
  std::size_t channel = 0; // WAV channel / MAT matrix column
  std::size_t column = 0;  // CSV column
  // The most samples (of the channel read) a reader holds; 0: no limit. A highly compressible
  // file (FLAC, zlib-compressed .mat) can expand a few MB into GB, so callers that only need a
  // bounded window say so here and the readers stop (or refuse) before allocating more: the
  // header's frame count / the file size is checked first, and data is read in bounded blocks.
  // A .mat variable is read whole by matio: in cut mode one of more than
  // kMatWholeFactor x max_samples elements is refused all the same.
  std::size_t max_samples = 0;
  OverLimit over_limit = OverLimit::refuse;
};

inline constexpr std::size_t kMatWholeFactor = 16;

struct Signal {
  std::vector<float> samples;
  double sample_rate_hz = 0;        // what the file says (0: nothing)
  double shaft_speed_hz_hint = 0;   // what the file says (CWRU X*RPM / 60, MFPT bearing.rate; 0: nothing)
  std::string variable;             // MAT variable read, CSV column, WAV channel
  Format format = Format::automatic;
  // The file ends before its own header says it should (a copy or a recording cut short):
  // a WAV/AIFF data chunk declared longer than the file holds, fewer frames decoded than the
  // header's count (FLAC and the other libsndfile formats), a raw float32 file whose size is not
  // a multiple of 4 (the trailing bytes are dropped), a .mat file whose variables after the one
  // read are cut (a cut signal variable throws instead: matio would return garbage for it).
  // `samples` holds what could be read, whole frames only. CSV has no header to check against.
  bool truncated = false;
  // The file holds more than ReadOptions::max_samples and only that many were read (cut mode).
  bool cut_at_limit = false;
};

class SignalError : public std::runtime_error {
 public:
  SignalError(const std::string& path, const std::string& what);
  [[nodiscard]] const std::string& path() const noexcept { return path_; }

 private:
  std::string path_;
};

Format detect_format(const std::string& path) noexcept;

Signal read_signal(const std::string& path, const ReadOptions& options = {});

// Format-specific readers (read_signal dispatches to them).
Signal read_sndfile(const std::string& path, const ReadOptions& options);
Signal read_csv(const std::string& path, const ReadOptions& options);
Signal read_mat(const std::string& path, const ReadOptions& options);
Signal read_raw_f32(const std::string& path, const ReadOptions& options);

// The rate to analyse at, from what the file, the sidecar and the command line say (0 = silent).
// The command line wins; otherwise file and sidecar must agree within 0.1 % (a sidecar that
// disagrees with its file is a wrong-rate error, thrown as SignalError naming both values);
// no rate from anywhere is an error too.
double reconcile_sample_rate(const std::string& path, double file_hz, double sidecar_hz, double cli_hz);

}  // namespace torsion::signal
