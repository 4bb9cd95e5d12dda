// SPDX-License-Identifier: Apache-2.0
#pragma once
// The element type of the acquisition rings: one measured value of one channel.
// Fixed size (32 bytes), trivially copyable, no padding surprises.

#include <cstdint>
#include <type_traits>

#include "encoder/ias_from_ticks.hpp"

namespace torsion::io {

enum class SampleKind : std::uint8_t {
  tick_count = 0,  // value = n_i, ticks between two encoder edges (exact in a double)
  latch = 1,       // value = raw 32-bit counter value latched at an edge
  ias = 2,         // value = instantaneous angular speed, rad/s
};

// Flag bits. The low byte is encoder::kIas* (same bits); higher bits are io's own.

inline constexpr std::uint32_t kSampleMissingEdge = encoder::kIasMissingEdge;
inline constexpr std::uint32_t kSampleExtraEdge = encoder::kIasExtraEdge;
inline constexpr std::uint32_t kSampleOutlier = encoder::kIasOutlier;
inline constexpr std::uint32_t kSampleZeroTicks = encoder::kIasZeroTicks;
inline constexpr std::uint32_t kSampleGapBefore = encoder::kIasGapBefore;  // samples were lost upstream right before this one
inline constexpr std::uint32_t kSampleWarmup = encoder::kIasWarmup;
inline constexpr std::uint32_t kSampleRelearned = encoder::kIasRelearned;
inline constexpr std::uint32_t kSampleFirstEdge = encoder::kIasFirstEdge;
inline constexpr std::uint32_t kSampleSaturated = 1u << 8;   // a tick count hit the wire format's maximum (standstill/overflow)
inline constexpr std::uint32_t kSampleClipped = 1u << 9;     // a scaled-integer IAS value hit its range limit
inline constexpr std::uint32_t kSampleInvalid = 1u << 10;    // source marked the value invalid (NaN, sensor error)
// Samples carrying any of these count as lost data for the window scheduler's gap policy.
inline constexpr std::uint32_t kSampleBadMask =
    encoder::kIasBadMask | kSampleSaturated | kSampleClipped | kSampleInvalid;

struct Sample {
  std::uint64_t index = 0;       // per-channel sequence: angle index (edges) or time-sample number;
                                 // consecutive samples differ by 1, a larger step is a gap
  std::int64_t timestamp_ns = 0; // acquisition time (CLOCK_REALTIME or the source's clock)
  double value = 0.0;            // see kind
  std::uint32_t flags = 0;       // kSample* flag bits
  std::uint16_t channel = 0;     // source channel
  SampleKind kind = SampleKind::ias;
  std::uint8_t reserved = 0;
};
static_assert(sizeof(Sample) == 32);
static_assert(std::is_trivially_copyable_v<Sample>);

}  // namespace torsion::io
