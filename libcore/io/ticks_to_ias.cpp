// SPDX-License-Identifier: Apache-2.0
#include "io/ticks_to_ias.hpp"

#include <cmath>

namespace torsion::io {

std::size_t TicksToIas::convert(std::span<const Sample> in, std::span<Sample> out,
                                std::uint64_t gap_elapsed_ticks) noexcept {
  std::size_t written = 0;
  for (std::size_t i = 0; i < in.size() && written < out.size(); ++i) {
    const Sample& s = in[i];
    if (s.kind != SampleKind::tick_count && s.kind != SampleKind::latch) {
      ++ignored_;
      continue;
    }
    if (!anchored_) {
      anchored_ = true;
      anchor_ns_ = s.timestamp_ns;
      // The first count closes edge s.index (a latch only sets the reference: its successor does).
      ias_.set_next_angle_index(s.kind == SampleKind::latch ? s.index + 1 : s.index);
    }
    const bool latch = s.kind == SampleKind::latch;
    // A latch difference measures its own time: elapsed ticks only add to what it cannot span.
    const std::uint64_t elapsed = i == 0 ? gap_elapsed_ticks : 0;
    if (have_last_ && s.index > last_index_ + 1) {
      // Latch form: IasFromTicks turns the difference spanning the loss into time only.
      ias_.mark_gap(s.index - last_index_ - 1, elapsed);
    } else if (have_last_ && s.index <= last_index_) {
      // Duplicate or out of order: no edge count is known. A stale latch must not become a
      // difference (it would span back in time): the next latch restarts the reference.
      ias_.mark_gap(0, latch ? 0 : elapsed);
      if (latch) ias_.restart_latch();
    } else if (s.flags & kSampleGapBefore) {
      ias_.mark_gap(0, latch ? 0 : elapsed);
    }
    have_last_ = true;
    last_index_ = s.index;
    const std::uint32_t carried = s.flags & (kSampleFirstEdge | kSampleGapBefore);
    encoder::IasSample r;
    const std::uint32_t raw = s.value >= 4294967295.0 ? 0xFFFFFFFFu
                              : s.value > 0.0       ? static_cast<std::uint32_t>(s.value)
                                                    : 0u;
    if (latch) {
      if (!ias_.push_latch(raw, r, carried)) continue;
    } else {
      r = ias_.push_ticks(raw, carried);
    }
    Sample o;
    o.index = r.angle_index;
    o.timestamp_ns = anchor_ns_ + static_cast<std::int64_t>(std::llround(r.t_s * 1e9));
    o.value = r.speed_rad_s;
    o.flags = r.flags | (s.flags & (kSampleSaturated | kSampleInvalid));
    o.channel = s.channel;
    o.kind = SampleKind::ias;
    out[written++] = o;
  }
  return written;
}

}  // namespace torsion::io
