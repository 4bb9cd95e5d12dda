// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's labels (format.hpp).

#include "format.hpp"

#include <cstdio>

namespace torsion::detectability {

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}

std::string hz_label(double hz) {
  if (hz >= 1e6) return fmt("%gM", hz / 1e6);
  if (hz >= 1e3) return fmt("%gk", hz / 1e3);
  return fmt("%g", hz);
}

// Appended piece by piece: GCC 12 at -O3 reports a false -Wrestrict for "literal" + std::string&&.
std::string encoder_label(const EncoderCase& e, bool with_jitter) {
  std::string s = "R";
  s += std::to_string(e.lines);
  s += '/';
  s += hz_label(e.counter_hz);
  if (with_jitter) {
    s += '/';
    s += fmt("%gns", e.jitter_s * 1e9);
  }
  return s;
}

std::string spall_label(const SpallCase& sp) {
  return fmt("%g", sp.length_m * 1e3) + "x" + fmt("%g", sp.depth_m * 1e3);
}

}  // namespace torsion::detectability
