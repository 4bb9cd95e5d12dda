// SPDX-License-Identifier: Apache-2.0
#pragma once
// The counter-card binary record stream (docs/counter-card-format.md is normative).
//
// A stream (character device, FIFO or file) is one 32-byte header followed by 16-byte records,
// all little-endian:
//   header: [0..3] magic "TCNT"  [4..5] u16 version (1)  [6..7] u16 header bytes (32)
//           [8..11] u32 counter_clock_hz  [12..15] u32 lines_per_rev  [16..23] i64 start_time_ns
//           (CLOCK_REALTIME of the counter start, 0 = unknown)  [24..27] u32 channel count
//           [28..31] u32 reserved (0)
//   record: [0] 0xA5 sync  [1] u8 kind (1 latch, 2 ticks)  [2..3] u16 channel  [4..7] u32 sequence
//           (edge number per channel, wraps)  [8..11] u32 value (latched counter value or tick
//           difference)  [12..13] u16 flags  [14..15] u16 CRC-16/CCITT-FALSE of bytes 0..13
// The decoder accepts bytes in arbitrary chunks (records may straddle reads), validates the
// header, and on a bad record (sync, kind or CRC) skips one byte and searches for the next valid
// record, counting what it skipped. It never throws on content and does not allocate per call.

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace torsion::io {

inline constexpr std::size_t kCounterHeaderSize = 32;
inline constexpr std::size_t kCounterRecordSize = 16;
inline constexpr std::uint16_t kCounterFormatVersion = 1;
inline constexpr std::uint8_t kCounterRecordSync = 0xA5;

enum class CounterKind : std::uint8_t { latch = 1, ticks = 2 };

// CounterRecord::flags bits:
inline constexpr std::uint16_t kCounterOverflow = 1u << 0;  // the card's counter overflowed between edges (count unreliable)
inline constexpr std::uint16_t kCounterGap = 1u << 1;       // the card lost edges before this record (FIFO overrun)
inline constexpr std::uint16_t kCounterIndex = 1u << 2;     // this edge is the encoder's index (reference) pulse

struct CounterStreamHeader {
  std::uint16_t version = kCounterFormatVersion;
  std::uint32_t counter_clock_hz = 80'000'000;
  std::uint32_t lines_per_rev = 5000;
  std::int64_t start_time_ns = 0;
  std::uint32_t channels = 1;
};

struct CounterRecord {
  CounterKind kind = CounterKind::ticks;
  std::uint16_t channel = 0;
  std::uint32_t sequence = 0;
  std::uint32_t value = 0;
  std::uint16_t flags = 0;
};

[[nodiscard]] std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes) noexcept;
void encode_counter_header(const CounterStreamHeader& h, std::span<std::uint8_t, kCounterHeaderSize> out) noexcept;
void encode_counter_record(const CounterRecord& r, std::span<std::uint8_t, kCounterRecordSize> out) noexcept;

enum class CounterHeaderError : std::uint8_t { none, bad_magic, bad_version, bad_size, bad_clock, bad_lines };
[[nodiscard]] std::string_view to_string(CounterHeaderError e) noexcept;

struct CounterDecodeStats {
  std::uint64_t records = 0;
  std::uint64_t bad_records = 0;     // resynchronisations (each a run of skipped bytes)
  std::uint64_t skipped_bytes = 0;
  std::uint64_t sequence_gaps = 0;   // per-channel sequence jumps
  std::uint64_t lost_records = 0;    // records missing across those jumps
};

class CounterStreamDecoder {
 public:
  // expect_header = false for streams without a header (raw device read mid-stream).
  explicit CounterStreamDecoder(bool expect_header = true) noexcept;

  // Consumes `in` (any chunk size); calls on_record(const CounterRecord&) per valid record.
  // Returns false once the header is invalid (see header_error()); later calls do nothing.
  template <class F>
  bool feed(std::span<const std::uint8_t> in, F&& on_record);

  [[nodiscard]] bool header_done() const noexcept { return header_done_; }
  [[nodiscard]] const CounterStreamHeader& header() const noexcept { return header_; }
  [[nodiscard]] CounterHeaderError header_error() const noexcept { return header_error_; }
  [[nodiscard]] const CounterDecodeStats& stats() const noexcept { return stats_; }

 private:
  // Tries to parse buf_[0..kCounterRecordSize) as a record.
  [[nodiscard]] bool parse_record(CounterRecord& r) const noexcept;
  bool parse_header() noexcept;
  void drop_front(std::size_t n) noexcept;
  void note_sequence(const CounterRecord& r) noexcept;

  static constexpr std::size_t kMaxChannels = 256;
  std::array<std::uint8_t, kCounterHeaderSize> buf_{};
  std::size_t fill_ = 0;
  bool header_done_;
  CounterHeaderError header_error_ = CounterHeaderError::none;
  CounterStreamHeader header_{};
  bool in_resync_ = false;
  std::array<std::uint32_t, kMaxChannels> next_seq_{};
  std::array<bool, kMaxChannels> have_seq_{};
  CounterDecodeStats stats_{};
};

template <class F>
bool CounterStreamDecoder::feed(std::span<const std::uint8_t> in, F&& on_record) {
  if (header_error_ != CounterHeaderError::none) return false;
  std::size_t pos = 0;
  while (pos < in.size()) {
    const std::size_t want = header_done_ ? kCounterRecordSize : kCounterHeaderSize;
    const std::size_t take = std::min(want - fill_, in.size() - pos);
    for (std::size_t i = 0; i < take; ++i) buf_[fill_ + i] = in[pos + i];
    fill_ += take;
    pos += take;
    if (fill_ < want) break;
    if (!header_done_) {
      if (!parse_header()) return false;
      continue;
    }
    CounterRecord r;
    if (parse_record(r)) {
      in_resync_ = false;
      fill_ = 0;
      ++stats_.records;
      note_sequence(r);
      on_record(static_cast<const CounterRecord&>(r));
    } else {
      if (!in_resync_) {
        in_resync_ = true;
        ++stats_.bad_records;
      }
      drop_front(1);
      ++stats_.skipped_bytes;
    }
  }
  return true;
}

}  // namespace torsion::io
