// SPDX-License-Identifier: Apache-2.0
// CAN wire-format decoder (docs/can-wire-format.md). Validates a whole frame before it touches
// any state, so a rejected frame leaves the channel's sequence and latch tracking unchanged.
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "io/can_bytes.hpp"
#include "io/can_codec.hpp"

namespace torsion::io {
namespace {

std::uint64_t key_of(std::uint32_t id, bool extended) noexcept {
  return (static_cast<std::uint64_t>(extended) << 32) | id;
}


// The accounting both payload kinds share once a frame's sequence is accepted: the gap before
// it, the frame itself, and the samples that do not fit `out` (counted as lost, never dropped
// silently). Returns how many of the frame's k samples are written.
std::size_t account_accepted(CanDecodeStats& stats, std::uint64_t lost, std::size_t k,
                             std::size_t capacity) noexcept {
  if (lost > 0) {
    ++stats.sequence_jumps;
    stats.lost_samples += lost;
  }
  ++stats.frames_ok;
  const std::size_t fit = std::min(k, capacity);
  stats.lost_samples += k - fit;
  stats.samples += fit;
  return fit;
}

// The fields every decoded sample carries, before its value.
void start_sample(Sample& o, std::uint64_t index, std::int64_t ts, std::uint16_t channel, SampleKind kind,
                  bool gap_before) noexcept {
  o = Sample{};
  o.index = index;
  o.timestamp_ns = ts;
  o.channel = channel;
  o.kind = kind;
  if (gap_before) o.flags |= kSampleGapBefore;
}
}  // namespace

CanDecoder::CanDecoder(const CanMapping& mapping) : mapping_(mapping) {
  std::vector<std::pair<std::uint64_t, std::size_t>> keyed;
  for (std::size_t i = 0; i < mapping_.channels.size(); ++i) {
    const CanChannelMap& m = mapping_.channels[i];
    if (m.can_id > (m.extended ? 0x1FFFFFFFu : 0x7FFu))
      throw std::invalid_argument("CanDecoder: CAN id " + std::to_string(m.can_id) + " out of range");
    keyed.emplace_back(key_of(m.can_id, m.extended), i);
  }
  std::sort(keyed.begin(), keyed.end());
  for (std::size_t i = 1; i < keyed.size(); ++i)
    if (keyed[i].first == keyed[i - 1].first)
      throw std::invalid_argument("CanDecoder: CAN id " + std::to_string(keyed[i].first & 0xFFFFFFFFu) + " mapped twice");
  for (const auto& [k, slot] : keyed) {
    keys_.push_back(k);
    key_slot_.push_back(slot);
  }
  state_.resize(mapping_.channels.size());
}

std::ptrdiff_t CanDecoder::find(std::uint32_t id, bool extended) const noexcept {
  const std::uint64_t k = key_of(id, extended);
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  if (it == keys_.end() || *it != k) return -1;
  return static_cast<std::ptrdiff_t>(key_slot_[static_cast<std::size_t>(it - keys_.begin())]);
}

void CanDecoder::reset_sequences() noexcept {
  for (ChannelState& s : state_) s = ChannelState{};
}

CanDecodeResult CanDecoder::reject(CanReject r) noexcept {
  ++stats_.rejected[static_cast<std::size_t>(r)];
  CanDecodeResult res;
  res.reason = r;
  return res;
}

bool CanDecoder::extend_sequence(ChannelState& st, std::uint64_t wire, unsigned bits, std::uint64_t& seq,
                                 std::uint64_t& lost) const noexcept {
  lost = 0;
  if (!st.have) {
    seq = wire;
    return true;
  }
  const std::uint64_t mask = (std::uint64_t{1} << bits) - 1;
  const std::uint64_t diff = (wire - st.next_seq) & mask;
  if (diff >= (std::uint64_t{1} << (bits - 1))) return false;  // backwards: stale or duplicate
  seq = st.next_seq + diff;
  lost = diff;
  return true;
}

CanDecodeResult CanDecoder::decode(const CanFrame& f, std::int64_t ts, std::span<Sample> out) noexcept {
  if (f.flags & (kCanRtr | kCanError)) return reject(CanReject::not_data);
  const std::ptrdiff_t slot = find(f.id, (f.flags & kCanExtended) != 0);
  if (slot < 0) return reject(CanReject::unknown_id);
  const bool fd = (f.flags & kCanFd) != 0;
  if (fd ? !can_fd_length_valid(f.len) : f.len > 8) return reject(CanReject::bad_length);
  const auto s = static_cast<std::size_t>(slot);
  return mapping_.channels[s].payload == CanPayload::ticks ? decode_ticks(f, s, ts, out) : decode_ias(f, s, ts, out);
}

CanDecodeResult CanDecoder::decode_ticks(const CanFrame& f, std::size_t slot, std::int64_t ts,
                                         std::span<Sample> out) noexcept {
  const bool fd = (f.flags & kCanFd) != 0;
  const std::uint8_t* d = f.data;
  std::size_t k = 0, first = 0;
  std::uint64_t wire = 0;
  std::uint32_t ref_latch = 0;
  if (!fd) {
    if (f.len < 5) return reject(CanReject::bad_length);
    k = f.len - 4u;
    wire = detail::get_u16(d);
    first = 2;
  } else {
    if (f.len < 15) return reject(CanReject::bad_length);
    k = d[4];
    if (k == 0 || k > kCanFdTickMax || d[5] != 0 || d[6] != 0 || d[7] != 0) return reject(CanReject::bad_header);
    if (f.len != can_fd_length_for(15 + (k - 1))) return reject(CanReject::bad_length);
    wire = detail::get_u32(d);
    ref_latch = detail::get_u32(d + 8);
    first = 12;
  }
  std::array<std::uint32_t, kCanFdTickMax> n{};
  n[0] = detail::get_u24(d + first);
  if (n[0] == 0 || (n[0] == kCanTickSaturated && k > 1)) return reject(CanReject::impossible_count);
  for (std::size_t j = 1; j < k; ++j) {
    const auto delta = static_cast<std::int8_t>(d[first + 2 + j]);
    const std::int64_t v = static_cast<std::int64_t>(n[j - 1]) + delta;
    if (v < 1 || v >= kCanTickSaturated) return reject(CanReject::impossible_count);
    n[j] = static_cast<std::uint32_t>(v);
  }
  ChannelState& st = state_[slot];
  std::uint64_t seq = 0, lost = 0;
  if (!extend_sequence(st, wire, fd ? 32 : 16, seq, lost)) return reject(CanReject::sequence_stale);

  CanDecodeResult res;
  res.accepted = true;
  res.channel = mapping_.channels[slot].channel;
  res.lost_samples = lost;
  if (fd) {
    if (st.have_latch) {
      if (lost > 0) res.gap_elapsed_ticks = static_cast<std::uint32_t>(ref_latch - st.latch);
      else if (ref_latch != st.latch) ++stats_.latch_mismatches;
    }
    std::uint32_t latch = ref_latch;
    for (std::size_t j = 0; j < k; ++j) latch += n[j];  // modular: counter wrap-around
    st.latch = latch;
    // A saturated count hides the true ticks: the next frame's reference latch re-anchors.
    st.have_latch = n[0] != kCanTickSaturated;
  } else {
    st.have_latch = false;
  }
  st.have = true;
  st.next_seq = seq + k;
  const std::size_t fit = account_accepted(stats_, lost, k, out.size());
  for (std::size_t j = 0; j < fit; ++j) {
    Sample& o = out[j];
    start_sample(o, seq + j, ts, res.channel, SampleKind::tick_count, j == 0 && lost > 0);
    o.value = static_cast<double>(n[j]);
    if (n[j] == kCanTickSaturated) o.flags |= kSampleSaturated;
  }
  res.count = fit;
  return res;
}

CanDecodeResult CanDecoder::decode_ias(const CanFrame& f, std::size_t slot, std::int64_t ts,
                                       std::span<Sample> out) noexcept {
  const CanChannelMap& m = mapping_.channels[slot];
  const bool fd = (f.flags & kCanFd) != 0;
  const bool f32 = m.payload == CanPayload::ias_f32;
  const std::size_t width = f32 ? 4 : 2;
  const std::uint8_t* d = f.data;
  std::size_t k = 0, first = 0;
  std::uint64_t wire = 0;
  if (!fd) {
    if (f.len < 2 + width || (f.len - 2) % width != 0) return reject(CanReject::bad_length);
    k = (f.len - 2u) / width;
    if (k > (f32 ? 1 : kCanClassicI16Max)) return reject(CanReject::bad_length);
    wire = detail::get_u16(d);
    first = 2;
  } else {
    if (f.len < 8 + width) return reject(CanReject::bad_length);
    k = d[4];
    if (k == 0 || k > (f32 ? kCanFdF32Max : kCanFdI16Max) || d[5] != 0 || d[6] != 0 || d[7] != 0)
      return reject(CanReject::bad_header);
    if (f.len != can_fd_length_for(8 + k * width)) return reject(CanReject::bad_length);
    wire = detail::get_u32(d);
    first = 8;
  }
  ChannelState& st = state_[slot];
  std::uint64_t seq = 0, lost = 0;
  if (!extend_sequence(st, wire, fd ? 32 : 16, seq, lost)) return reject(CanReject::sequence_stale);
  st.have = true;
  st.next_seq = seq + k;
  st.have_latch = false;
  CanDecodeResult res;
  res.accepted = true;
  res.channel = m.channel;
  res.lost_samples = lost;
  const std::size_t fit = account_accepted(stats_, lost, k, out.size());
  for (std::size_t j = 0; j < fit; ++j) {
    Sample& o = out[j];
    start_sample(o, seq + j, ts, m.channel, SampleKind::ias, j == 0 && lost > 0);
    const std::uint8_t* p = d + first + j * width;
    if (f32) {
      const float v = detail::get_f32(p);
      if (std::isfinite(v)) o.value = v;
      else o.flags |= kSampleInvalid;
    } else {
      const auto raw = static_cast<std::int16_t>(detail::get_u16(p));
      if (raw == INT16_MIN) {
        o.flags |= kSampleInvalid;
      } else {
        o.value = m.offset_rad_s + m.scale_rad_s * raw;
        if (raw == INT16_MAX || raw == -INT16_MAX) o.flags |= kSampleClipped;
      }
    }
  }
  res.count = fit;
  return res;
}

}  // namespace torsion::io
