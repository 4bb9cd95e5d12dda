// SPDX-License-Identifier: Apache-2.0
// CAN wire-format encoders (docs/can-wire-format.md): batching of tick counts and IAS samples.
#include <algorithm>
#include <cmath>

#include "io/can_bytes.hpp"
#include "io/can_codec.hpp"

namespace torsion::io {
namespace {

std::uint8_t frame_flags(const CanChannelMap& m) noexcept {
  std::uint8_t f = 0;
  if (m.extended) f |= kCanExtended;
  if (m.fd) f |= kCanFd;
  if (m.fd && m.brs) f |= kCanBrs;
  return f;
}

void start_frame(const CanChannelMap& m, CanFrame& out) noexcept {
  out = CanFrame{};
  out.id = m.can_id;
  out.flags = frame_flags(m);
}

}  // namespace

CanTickEncoder::CanTickEncoder(const CanChannelMap& map, std::size_t max_edges, std::uint64_t initial_sequence,
                               std::uint32_t initial_latch)
    : map_(map), seq_(initial_sequence), ref_latch_(initial_latch) {
  const std::size_t limit = map.fd ? kCanFdTickMax : kCanClassicTickMax;
  max_ = max_edges == 0 ? limit : std::min(max_edges, limit);
}

void CanTickEncoder::build(CanFrame& out) noexcept {
  start_frame(map_, out);
  std::uint8_t* d = out.data;
  std::size_t first = 0;
  if (map_.fd) {
    detail::put_u32(d, static_cast<std::uint32_t>(seq_));
    d[4] = static_cast<std::uint8_t>(k_);
    detail::put_u32(d + 8, ref_latch_);
    first = 12;
    out.len = can_fd_length_for(15 + (k_ - 1));
  } else {
    detail::put_u16(d, static_cast<std::uint32_t>(seq_));
    first = 2;
    out.len = static_cast<std::uint8_t>(4 + k_);
  }
  detail::put_u24(d + first, std::min(pending_[0], kCanTickSaturated));
  for (std::size_t j = 1; j < k_; ++j) {
    const auto delta = static_cast<std::int64_t>(pending_[j]) - static_cast<std::int64_t>(pending_[j - 1]);
    d[first + 2 + j] = static_cast<std::uint8_t>(static_cast<std::int8_t>(delta));
  }
  std::uint32_t latch = ref_latch_;
  for (std::size_t j = 0; j < k_; ++j) latch += pending_[j];
  ref_latch_ = latch;
  seq_ += k_;
  k_ = 0;
}

bool CanTickEncoder::push(std::uint32_t ticks, CanFrame& out) noexcept {
  bool emitted = false;
  if (k_ > 0) {
    const auto delta = static_cast<std::int64_t>(ticks) - static_cast<std::int64_t>(pending_[k_ - 1]);
    // A saturated count travels alone; a delta outside i8 starts a new frame.
    if (k_ == max_ || pending_[0] >= kCanTickSaturated || ticks >= kCanTickSaturated || delta < -128 || delta > 127) {
      build(out);
      emitted = true;
    }
  }
  pending_[k_++] = ticks;
  if (!emitted && k_ == max_) {
    build(out);
    emitted = true;
  }
  return emitted;
}

bool CanTickEncoder::flush(CanFrame& out) noexcept {
  if (k_ == 0) return false;
  build(out);
  return true;
}

bool CanTickEncoder::skip(std::uint64_t lost, std::uint32_t elapsed_ticks, CanFrame& out) noexcept {
  const bool emitted = flush(out);
  seq_ += lost;
  ref_latch_ += elapsed_ticks;
  return emitted;
}

CanIasEncoder::CanIasEncoder(const CanChannelMap& map, std::size_t max_samples) : map_(map) {
  const bool f32 = map.payload == CanPayload::ias_f32;
  const std::size_t limit = map.fd ? (f32 ? kCanFdF32Max : kCanFdI16Max) : (f32 ? 1 : kCanClassicI16Max);
  max_ = max_samples == 0 ? limit : std::min(max_samples, limit);
}

void CanIasEncoder::build(CanFrame& out) noexcept {
  start_frame(map_, out);
  const bool f32 = map_.payload == CanPayload::ias_f32;
  const std::size_t width = f32 ? 4 : 2;
  std::uint8_t* d = out.data;
  std::size_t first = 0;
  if (map_.fd) {
    detail::put_u32(d, static_cast<std::uint32_t>(first_index_));
    d[4] = static_cast<std::uint8_t>(k_);
    first = 8;
    out.len = can_fd_length_for(8 + k_ * width);
  } else {
    detail::put_u16(d, static_cast<std::uint32_t>(first_index_));
    first = 2;
    out.len = static_cast<std::uint8_t>(2 + k_ * width);
  }
  for (std::size_t j = 0; j < k_; ++j) {
    std::uint8_t* p = d + first + j * width;
    const double v = pending_[j];
    if (f32) {
      detail::put_f32(p, static_cast<float>(v));
    } else {
      std::int32_t raw = INT16_MIN;  // invalid marker
      if (std::isfinite(v)) {
        const double q = std::round((v - map_.offset_rad_s) / map_.scale_rad_s);
        raw = static_cast<std::int32_t>(std::clamp(q, -32767.0, 32767.0));
      }
      detail::put_u16(p, static_cast<std::uint32_t>(static_cast<std::uint16_t>(static_cast<std::int16_t>(raw))));
    }
  }
  first_index_ += k_;
  k_ = 0;
}

bool CanIasEncoder::push(std::uint64_t index, double speed_rad_s, CanFrame& out) noexcept {
  bool emitted = false;
  if (k_ > 0 && (k_ == max_ || index != first_index_ + k_)) {
    build(out);
    emitted = true;
  }
  if (k_ == 0) first_index_ = index;
  pending_[k_++] = speed_rad_s;
  if (!emitted && k_ == max_) {
    build(out);
    emitted = true;
  }
  return emitted;
}

bool CanIasEncoder::flush(CanFrame& out) noexcept {
  if (k_ == 0) return false;
  build(out);
  return true;
}

}  // namespace torsion::io
