// SPDX-License-Identifier: Apache-2.0
#pragma once
// Shared helpers for the CAN codec tests.

#include <cstdint>
#include <vector>

#include "io/can_codec.hpp"

namespace torsion::test {

inline io::CanMapping standard_mapping() {
  io::CanMapping m;
  io::CanChannelMap ticks;
  ticks.can_id = 0x120;
  ticks.channel = 0;
  ticks.payload = io::CanPayload::ticks;
  io::CanChannelMap ticks_fd = ticks;
  ticks_fd.can_id = 0x121;
  ticks_fd.channel = 1;
  ticks_fd.fd = true;
  io::CanChannelMap f32;
  f32.can_id = 0x18FF0010;
  f32.extended = true;
  f32.channel = 2;
  f32.payload = io::CanPayload::ias_f32;
  io::CanChannelMap i16;
  i16.can_id = 0x130;
  i16.channel = 3;
  i16.payload = io::CanPayload::ias_i16;
  i16.scale_rad_s = 1e-3;
  i16.offset_rad_s = 27.5;
  m.channels = {ticks, ticks_fd, f32, i16};
  return m;
}

// Worst-case bits on the wire for a classic data frame with n payload bytes, including the
// maximum number of stuff bits: 47 fixed bits (44 + 3 interframe) and one stuff bit per 4 bits
// of the stuffed region (SOF..CRC: 34 + 8n bits standard, 54 + 8n extended).
inline unsigned classic_frame_bits_worst(unsigned n, bool extended = false) {
  const unsigned stuffed = (extended ? 54u : 34u) + 8u * n;
  const unsigned fixed = (extended ? 67u : 47u);
  return fixed + 8u * n + (stuffed - 1u) / 4u;
}

}  // namespace torsion::test
