// SPDX-License-Identifier: Apache-2.0
#pragma once
// The torsion CAN wire format (docs/can-wire-format.md is the normative description): encoder
// tick counts and IAS samples in classic CAN (8-byte) and CAN FD (up to 64-byte) frames.
// Pure and fuzzable: no Linux headers; the SocketCAN plugin converts CanFrame <-> canfd_frame.
//
// Payload layouts (little-endian; k = samples in the frame):
//  ticks, classic:  [0..1] u16 edge sequence of the first edge   [2..4] u24 n_1
//                   [5..] k−1 × i8 δ_j = n_j − n_(j−1)            len = 4 + k, k = 1..4
//  ticks, FD:       [0..3] u32 edge sequence   [4] k   [5..7] 0   [8..11] u32 reference latch =
//                   counter value at the edge before the first   [12..14] u24 n_1
//                   [15..] k−1 × i8 δ_j                           k = 1..50, len = next FD size
//  ias_f32, classic:[0..1] u16 sample index   [2..5] f32 rad/s    len = 6, k = 1
//  ias_i16, classic:[0..1] u16 sample index   [2..] k × i16       len = 2 + 2k, k = 1..3
//  ias_f32, FD:     [0..3] u32 sample index   [4] k  [5..7] 0  [8..] k × f32   k = 1..14
//  ias_i16, FD:     [0..3] u32 sample index   [4] k  [5..7] 0  [8..] k × i16   k = 1..28
//  i16 value: rad/s = offset_rad_s + scale_rad_s · raw; raw ±32767 saturates (flag clipped),
//  −32768 marks an invalid sample.
// A tick count of 0xFFFFFF means "≥ 2^24 ticks" (saturated: standstill); such an edge is always
// alone in its frame. Sequence numbers are extended to 64 bits per channel by the decoder; a
// forward jump is a loss (decoded, counted, first sample flagged gap_before), a backward step is
// a stale/duplicate frame (rejected).

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "config/json_reader.hpp"
#include "io/sample.hpp"

namespace torsion::io {

// CanFrame::flags bits:
inline constexpr std::uint8_t kCanExtended = 1u << 0;  // 29-bit identifier
inline constexpr std::uint8_t kCanFd = 1u << 1;        // CAN FD frame (len up to 64)
inline constexpr std::uint8_t kCanBrs = 1u << 2;       // FD bit-rate switch (informational)
inline constexpr std::uint8_t kCanRtr = 1u << 3;       // remote request (never carries data here)
inline constexpr std::uint8_t kCanError = 1u << 4;     // error frame (SocketCAN CAN_ERR_FLAG)

struct CanFrame {
  std::uint32_t id = 0;      // 11- or 29-bit identifier, no flag bits
  std::uint8_t flags = 0;    // kCan* bits
  std::uint8_t len = 0;      // payload bytes (classic 0..8; FD 0..8,12,16,20,24,32,48,64)
  std::uint8_t reserved[2] = {0, 0};
  std::uint8_t data[64] = {};
};

enum class CanPayload : std::uint8_t { ticks, ias_f32, ias_i16 };

struct CanChannelMap {
  std::uint32_t can_id = 0;
  bool extended = false;
  std::uint16_t channel = 0;        // the source channel the samples belong to
  CanPayload payload = CanPayload::ticks;
  bool fd = false;                  // encoders: send FD frames (decoders accept both)
  bool brs = false;                 // encoders: set the FD bit-rate-switch flag
  double scale_rad_s = 1e-3;        // ias_i16 only
  double offset_rad_s = 0.0;        // ias_i16 only
};

// JSON:
//   { "channels": [ { "id": "0x120" | 288, "extended": false, "channel": 0,
//                     "payload": "ticks" | "ias_f32" | "ias_i16", "fd": false, "brs": false,
//                     "scale_rad_s": 0.001, "offset_rad_s": 0.0 } ] }
// IDs as a number or a "0x…" string; 11-bit IDs <= 0x7FF, 29-bit <= 0x1FFFFFFF; an (id, extended)
// pair or a channel may appear once. An empty list is reported.
struct CanMapping {
  std::vector<CanChannelMap> channels;
};
void parse_can_mapping(config::ObjectReader& r, CanMapping& out);

// Valid CAN FD payload sizes: the smallest >= n (n <= 64).
[[nodiscard]] std::uint8_t can_fd_length_for(std::size_t n) noexcept;
[[nodiscard]] bool can_fd_length_valid(std::size_t len) noexcept;

inline constexpr std::size_t kCanClassicTickMax = 4;
inline constexpr std::size_t kCanFdTickMax = 50;
inline constexpr std::size_t kCanClassicI16Max = 3;
inline constexpr std::size_t kCanFdF32Max = 14;
inline constexpr std::size_t kCanFdI16Max = 28;
inline constexpr std::size_t kCanMaxSamplesPerFrame = 50;
inline constexpr std::uint32_t kCanTickSaturated = 0xFFFFFF;

// ---------------------------------------------------------------- decoding
enum class CanReject : std::uint8_t {
  unknown_id,        // no mapping for (id, extended)
  not_data,          // remote or error frame
  bad_length,        // len impossible for the kind (or for classic/FD), k inconsistent with len
  bad_header,        // reserved header bytes not zero, k = 0
  impossible_count,  // a tick count of 0, or deltas leading below 1 or above 0xFFFFFE
  sequence_stale,    // sequence went backwards (duplicate or reordered frame)
};
inline constexpr std::size_t kCanRejectCount = 6;
[[nodiscard]] std::string_view to_string(CanReject r) noexcept;

struct CanDecodeStats {
  std::uint64_t frames_ok = 0;
  std::array<std::uint64_t, kCanRejectCount> rejected{};  // indexed by CanReject
  std::uint64_t sequence_jumps = 0;   // accepted frames that followed a loss
  std::uint64_t lost_samples = 0;     // samples missing across those jumps
  std::uint64_t latch_mismatches = 0; // FD ticks: reference latch disagreed with the running latch
  std::uint64_t samples = 0;          // samples written
  [[nodiscard]] std::uint64_t rejected_total() const noexcept;
  [[nodiscard]] std::uint64_t count(CanReject r) const noexcept { return rejected[static_cast<std::size_t>(r)]; }
};

struct CanDecodeResult {
  std::size_t count = 0;              // samples written to out
  bool accepted = false;              // false: rejected for `reason` (count == 0)
  CanReject reason = CanReject::unknown_id;
  std::uint16_t channel = 0;          // mapped channel (when the id was known)
  std::uint64_t lost_samples = 0;     // samples lost right before this frame's first
  std::uint64_t gap_elapsed_ticks = 0;// FD ticks: counter ticks over those lost edges (0 = unknown)
};

// One decoder per bus; keeps per-mapped-channel sequence state. Single-threaded (the acquisition
// thread); read stats() there and publish them. No allocation after construction.
class CanDecoder {
 public:
  // Throws std::invalid_argument on duplicate (id, extended) or out-of-range ids.
  explicit CanDecoder(const CanMapping& mapping);

  // Decodes one frame into out (needs kCanMaxSamplesPerFrame room, else bad input is not an
  // issue: at most out.size() samples are written and the rest is dropped and counted as lost).
  // Sample fields: index = extended sequence, timestamp_ns = rx_timestamp_ns, channel from the
  // mapping, kind tick_count (value = n) or ias (value = rad/s). Never throws, never crashes.
  CanDecodeResult decode(const CanFrame& frame, std::int64_t rx_timestamp_ns, std::span<Sample> out) noexcept;

  // Forget sequence state (e.g. after the interface came back up): the next frame starts afresh.
  void reset_sequences() noexcept;

  [[nodiscard]] const CanDecodeStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const CanMapping& mapping() const noexcept { return mapping_; }

 private:
  struct ChannelState {
    bool have = false;
    std::uint64_t next_seq = 0;  // expected extended sequence of the next frame's first sample
    std::uint32_t latch = 0;     // FD ticks: counter value at the last decoded edge
    bool have_latch = false;
  };
  [[nodiscard]] std::ptrdiff_t find(std::uint32_t id, bool extended) const noexcept;
  CanDecodeResult reject(CanReject r) noexcept;
  CanDecodeResult decode_ticks(const CanFrame& f, std::size_t slot, std::int64_t ts, std::span<Sample> out) noexcept;
  CanDecodeResult decode_ias(const CanFrame& f, std::size_t slot, std::int64_t ts, std::span<Sample> out) noexcept;
  // Extends a wrapped sequence number; false when it went backwards.
  bool extend_sequence(ChannelState& st, std::uint64_t wire, unsigned bits, std::uint64_t& seq,
                       std::uint64_t& lost) const noexcept;

  CanMapping mapping_;
  std::vector<std::uint64_t> keys_;        // sorted (extended << 32 | id)
  std::vector<std::size_t> key_slot_;      // mapping index for keys_[i]
  std::vector<ChannelState> state_;        // per mapping index
  CanDecodeStats stats_{};
};

// ---------------------------------------------------------------- encoding
// Batches one channel's edge tick counts into frames. push() returns true when `out` holds a
// finished frame (which may not contain the edge just pushed: a delta that does not fit in i8
// closes the frame before it). flush() emits a partial frame; call it on a batching timeout.
class CanTickEncoder {
 public:
  // max_edges 0 = the layout's maximum (4 classic, 50 FD). initial_sequence: the first edge's
  // sequence; initial_latch: the counter value before the first edge (FD reference latch).
  CanTickEncoder(const CanChannelMap& map, std::size_t max_edges = 0, std::uint64_t initial_sequence = 0,
                 std::uint32_t initial_latch = 0);
  [[nodiscard]] bool push(std::uint32_t ticks, CanFrame& out) noexcept;
  [[nodiscard]] bool flush(CanFrame& out) noexcept;
  // Declares `lost` edges (spanning `elapsed_ticks` counter ticks) that will not be sent: the
  // next frame's sequence (and FD reference latch) jumps accordingly, as after a real loss.
  // Flushes the pending batch first: returns true when that wrote a frame to `out`.
  [[nodiscard]] bool skip(std::uint64_t lost, std::uint32_t elapsed_ticks, CanFrame& out) noexcept;
  [[nodiscard]] std::uint64_t next_sequence() const noexcept { return seq_ + k_; }

 private:
  void build(CanFrame& out) noexcept;
  CanChannelMap map_;
  std::size_t max_;
  std::uint64_t seq_;        // sequence of the first edge in the pending batch
  std::uint32_t ref_latch_;  // counter value before the first pending edge
  std::array<std::uint32_t, kCanFdTickMax> pending_{};
  std::size_t k_ = 0;
};

// Batches one channel's IAS samples. A non-consecutive index closes the frame before it.
class CanIasEncoder {
 public:
  CanIasEncoder(const CanChannelMap& map, std::size_t max_samples = 0);
  [[nodiscard]] bool push(std::uint64_t index, double speed_rad_s, CanFrame& out) noexcept;
  [[nodiscard]] bool flush(CanFrame& out) noexcept;

 private:
  void build(CanFrame& out) noexcept;
  CanChannelMap map_;
  std::size_t max_;
  std::uint64_t first_index_ = 0;
  std::array<double, kCanFdI16Max> pending_{};
  std::size_t k_ = 0;
};

}  // namespace torsion::io
