// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: any bytes as a signal file. The first byte picks the file name's extension
// (so read_signal dispatches to libsndfile, the CSV reader, matio or the raw reader) and the read
// options; the rest is the file. read_signal either returns samples or throws SignalError: any
// other exception escapes and aborts the run, and so does a "successful" read with no samples.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "signal/signal_reader.hpp"

namespace {
const torsion::fuzz::ScratchDir& scratch() {
  static const torsion::fuzz::ScratchDir dir;
  return dir;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace torsion;
  if (size == 0) return 0;
  static const char* const kNames[] = {"in.wav", "in.csv", "in.mat", "in.raw", "in.aiff", "in.txt", "in.flac", "in"};
  const std::uint8_t sel = data[0];
  signal::ReadOptions o;
  o.channel = (sel >> 3) & 1;
  o.column = (sel >> 4) & 1;
  static const char* const kVariables[] = {"", "*_DE_time", "bearing.gs", "X097_DE_time"};
  o.variable = kVariables[(sel >> 5) & 3];
  const std::string path = scratch().write(kNames[sel & 7], data + 1, size - 1);
  try {
    const signal::Signal s = signal::read_signal(path, o);
    if (s.samples.empty()) std::abort();
  } catch (const signal::SignalError&) {
  }
  return 0;
}
