// SPDX-License-Identifier: Apache-2.0
#include "io/counter_record.hpp"

#include <array>
#include <cstring>

#include "io/can_bytes.hpp"

namespace torsion::io {
namespace {
constexpr std::uint8_t kMagic[4] = {'T', 'C', 'N', 'T'};
}  // namespace

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, no final xor. One table lookup a
// byte: every record of a card's stream is checked, and bit by bit it was a sixth of the host's
// time on a 32-channel daemon.
namespace {
constexpr std::array<std::uint16_t, 256> make_crc16_table() noexcept {
  std::array<std::uint16_t, 256> t{};
  for (unsigned v = 0; v < 256; ++v) {
    auto crc = static_cast<std::uint16_t>(v << 8);
    for (int i = 0; i < 8; ++i) crc = static_cast<std::uint16_t>((crc & 0x8000) ? (crc << 1) ^ 0x1021 : crc << 1);
    t[v] = crc;
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kCrc16Table = make_crc16_table();
}  // namespace

std::uint16_t crc16_ccitt(std::span<const std::uint8_t> bytes) noexcept {
  std::uint16_t crc = 0xFFFF;
  for (std::uint8_t b : bytes) crc = static_cast<std::uint16_t>((crc << 8) ^ kCrc16Table[((crc >> 8) ^ b) & 0xFF]);
  return crc;
}

void encode_counter_header(const CounterStreamHeader& h, std::span<std::uint8_t, kCounterHeaderSize> out) noexcept {
  std::uint8_t* p = out.data();
  std::memset(p, 0, kCounterHeaderSize);
  std::memcpy(p, kMagic, 4);
  detail::put_u16(p + 4, h.version);
  detail::put_u16(p + 6, kCounterHeaderSize);
  detail::put_u32(p + 8, h.counter_clock_hz);
  detail::put_u32(p + 12, h.lines_per_rev);
  detail::put_u64(p + 16, static_cast<std::uint64_t>(h.start_time_ns));
  detail::put_u32(p + 24, h.channels);
}

void encode_counter_record(const CounterRecord& r, std::span<std::uint8_t, kCounterRecordSize> out) noexcept {
  std::uint8_t* p = out.data();
  p[0] = kCounterRecordSync;
  p[1] = static_cast<std::uint8_t>(r.kind);
  detail::put_u16(p + 2, r.channel);
  detail::put_u32(p + 4, r.sequence);
  detail::put_u32(p + 8, r.value);
  detail::put_u16(p + 12, r.flags);
  detail::put_u16(p + 14, crc16_ccitt(std::span<const std::uint8_t>(p, 14)));
}

std::string_view to_string(CounterHeaderError e) noexcept {
  switch (e) {
    case CounterHeaderError::none: return "none";
    case CounterHeaderError::bad_magic: return "bad magic (expected \"TCNT\")";
    case CounterHeaderError::bad_version: return "unsupported format version";
    case CounterHeaderError::bad_size: return "unexpected header size";
    case CounterHeaderError::bad_clock: return "counter clock of 0 Hz";
    case CounterHeaderError::bad_lines: return "lines_per_rev of 0";
  }
  return "unknown";
}

CounterStreamDecoder::CounterStreamDecoder(bool expect_header) noexcept : header_done_(!expect_header) {}

bool CounterStreamDecoder::parse_header() noexcept {
  const std::uint8_t* p = buf_.data();
  if (std::memcmp(p, kMagic, 4) != 0) header_error_ = CounterHeaderError::bad_magic;
  else if (detail::get_u16(p + 4) != kCounterFormatVersion) header_error_ = CounterHeaderError::bad_version;
  else if (detail::get_u16(p + 6) != kCounterHeaderSize) header_error_ = CounterHeaderError::bad_size;
  else if (detail::get_u32(p + 8) == 0) header_error_ = CounterHeaderError::bad_clock;
  else if (detail::get_u32(p + 12) == 0) header_error_ = CounterHeaderError::bad_lines;
  if (header_error_ != CounterHeaderError::none) return false;
  header_.version = static_cast<std::uint16_t>(detail::get_u16(p + 4));
  header_.counter_clock_hz = detail::get_u32(p + 8);
  header_.lines_per_rev = detail::get_u32(p + 12);
  header_.start_time_ns = static_cast<std::int64_t>(detail::get_u64(p + 16));
  header_.channels = detail::get_u32(p + 24);
  header_done_ = true;
  fill_ = 0;
  return true;
}

bool CounterStreamDecoder::parse_record(CounterRecord& r) const noexcept {
  const std::uint8_t* p = buf_.data();
  if (p[0] != kCounterRecordSync) return false;
  if (p[1] != static_cast<std::uint8_t>(CounterKind::latch) && p[1] != static_cast<std::uint8_t>(CounterKind::ticks))
    return false;
  if (crc16_ccitt(std::span<const std::uint8_t>(p, 14)) != detail::get_u16(p + 14)) return false;
  r.kind = static_cast<CounterKind>(p[1]);
  r.channel = static_cast<std::uint16_t>(detail::get_u16(p + 2));
  r.sequence = detail::get_u32(p + 4);
  r.value = detail::get_u32(p + 8);
  r.flags = static_cast<std::uint16_t>(detail::get_u16(p + 12));
  return true;
}

void CounterStreamDecoder::drop_front(std::size_t n) noexcept {
  if (n >= fill_) {
    fill_ = 0;
    return;
  }
  std::memmove(buf_.data(), buf_.data() + n, fill_ - n);
  fill_ -= n;
}

void CounterStreamDecoder::note_sequence(const CounterRecord& r) noexcept {
  if (r.channel >= kMaxChannels) return;
  if (have_seq_[r.channel] && r.sequence != next_seq_[r.channel]) {
    ++stats_.sequence_gaps;
    const std::uint32_t jump = r.sequence - next_seq_[r.channel];
    if (jump < 0x80000000u) stats_.lost_records += jump;
  }
  have_seq_[r.channel] = true;
  next_seq_[r.channel] = r.sequence + 1;
}

}  // namespace torsion::io
