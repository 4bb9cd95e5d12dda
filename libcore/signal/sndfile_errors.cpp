// SPDX-License-Identifier: Apache-2.0
#include "signal/sndfile_errors.hpp"

#include <cstdint>
#include <cstring>
#include <fstream>
#include <optional>

namespace torsion::signal {

namespace {

std::uint32_t le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
unsigned le16(const unsigned char* p) { return static_cast<unsigned>(p[0]) | static_cast<unsigned>(p[1]) << 8; }

// What is impossible in a RIFF WAV's 'fmt ' chunk (channels, sample rate, bits per sample, block
// alignment of 0), or nullopt when the file is no RIFF WAV, has no such chunk or it looks sound.
std::optional<std::string> wav_fmt_problem(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  unsigned char h[12];
  if (!f.read(reinterpret_cast<char*>(h), sizeof h) || std::memcmp(h, "RIFF", 4) != 0 ||
      std::memcmp(h + 8, "WAVE", 4) != 0)
    return std::nullopt;
  for (int chunk = 0; chunk < 64; ++chunk) {
    unsigned char c[8];
    if (!f.read(reinterpret_cast<char*>(c), sizeof c)) return std::nullopt;
    const std::uint32_t len = le32(c + 4);
    if (std::memcmp(c, "fmt ", 4) != 0) {
      f.seekg(static_cast<std::streamoff>(len + (len & 1u)), std::ios::cur);
      continue;
    }
    unsigned char fmt[16];
    if (len < sizeof fmt || !f.read(reinterpret_cast<char*>(fmt), sizeof fmt))
      return "its 'fmt ' chunk is " + std::to_string(len) + " bytes, shorter than the 16 a WAV header needs";
    const unsigned channels = le16(fmt + 2), bits = le16(fmt + 14), align = le16(fmt + 12);
    const std::uint32_t rate = le32(fmt + 4);
    if (rate == 0) return std::string("its 'fmt ' chunk gives a sample rate of 0 Hz");
    if (channels == 0) return std::string("its 'fmt ' chunk gives 0 channels");
    if (bits == 0) return std::string("its 'fmt ' chunk gives 0 bits per sample");
    if (align == 0) return std::string("its 'fmt ' chunk gives a block alignment of 0 bytes");
    return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace

std::string sndfile_open_error(const std::string& path, const std::string& lib) {
  if (auto why = wav_fmt_problem(path)) return "not a readable WAV file: " + *why + " (libsndfile: " + lib + ")";
  // libsndfile's name for a header without a rate or channel count, in any container.
  if (lib.find("SF_INFO struct incomplete") != std::string::npos)
    return "not a readable sound file: its header gives no usable sample rate or channel count (libsndfile: " +
           lib + ")";
  return "not a readable sound file: " + lib;
}

}  // namespace torsion::signal
