// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the CAN decoder never crashes and accounts for every frame.
// Input: a sequence of frames, each [flags][len][id 4 bytes LE][64 data bytes], truncated freely.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "io/can_codec.hpp"

using namespace torsion::io;

namespace {
CanMapping mapping() {
  CanMapping m;
  CanChannelMap a;
  a.can_id = 0x120;
  CanChannelMap b = a;
  b.can_id = 0x121;
  b.channel = 1;
  b.fd = true;
  CanChannelMap c;
  c.can_id = 0x18FF0010;
  c.extended = true;
  c.channel = 2;
  c.payload = CanPayload::ias_f32;
  CanChannelMap d;
  d.can_id = 0x130;
  d.channel = 3;
  d.payload = CanPayload::ias_i16;
  m.channels = {a, b, c, d};
  return m;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const CanMapping m = mapping();
  CanDecoder dec(m);
  std::vector<Sample> out(kCanMaxSamplesPerFrame);
  std::uint64_t frames = 0;
  constexpr std::size_t kRecord = 2 + 4 + 64;
  for (std::size_t pos = 0; pos < size; pos += kRecord) {
    CanFrame f;
    const std::size_t n = size - pos < kRecord ? size - pos : kRecord;
    std::uint8_t rec[kRecord] = {};
    std::memcpy(rec, data + pos, n);
    f.flags = rec[0];
    f.len = rec[1];
    f.id = static_cast<std::uint32_t>(rec[2]) | static_cast<std::uint32_t>(rec[3]) << 8 |
           static_cast<std::uint32_t>(rec[4]) << 16 | static_cast<std::uint32_t>(rec[5] & 0x1F) << 24;
    std::memcpy(f.data, rec + 6, 64);
    const CanDecodeResult r = dec.decode(f, 0, out);
    if (r.count > kCanMaxSamplesPerFrame || (!r.accepted && r.count != 0)) std::abort();
    ++frames;
  }
  if (dec.stats().frames_ok + dec.stats().rejected_total() != frames) std::abort();
  return 0;
}
