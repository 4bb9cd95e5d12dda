// SPDX-License-Identifier: Apache-2.0
#pragma once
// Glue between acquisition and analysis for "input": "encoder_ticks" channels: tick-count (or
// latch) samples, as the CAN decoder or the counter-card plugin produce them, to angle-domain IAS
// samples through encoder::IasFromTicks (eq. 40).
//
// Index gaps in the input (lost frames, ring evictions, kSampleGapBefore) become
// IasFromTicks::mark_gap(lost, elapsed) so the angle index stays aligned with the carrier and the
// window scheduler sees the gap. Latch form: the latch after a loss spans lost+1 lines, so it
// yields no sample (IasFromTicks::push_latch counts it once, as time); a duplicate or out-of-order
// latch restarts the reference. `gap_elapsed_ticks` means ticks over the lost edges only (the
// latch difference measures the rest). Output samples: kind ias, value = rad/s, index = angle index
// (= the input's edge sequence while no edges go missing), flags = kIas* flag bits,
// timestamp_ns = the first input's timestamp + Σ ticks / f_counter (the counter card's own time
// base, anchored once). No allocation; noexcept.

#include <cstddef>
#include <cstdint>
#include <span>

#include "encoder/ias_from_ticks.hpp"
#include "io/sample.hpp"

namespace torsion::io {

class TicksToIas {
 public:
  explicit TicksToIas(const encoder::EncoderConfig& cfg) : ias_(cfg) {}

  // Converts tick_count/latch samples (others are ignored and counted). out.size() >= in.size().
  // `gap_elapsed_ticks`: counter ticks spanned by a gap right before in[0], when the wire
  // format knows it (CanDecodeResult::gap_elapsed_ticks), else 0. Returns samples written.
  std::size_t convert(std::span<const Sample> in, std::span<Sample> out,
                      std::uint64_t gap_elapsed_ticks = 0) noexcept;

  [[nodiscard]] const encoder::IasFromTicks& ias() const noexcept { return ias_; }
  [[nodiscard]] std::uint64_t ignored() const noexcept { return ignored_; }

 private:
  encoder::IasFromTicks ias_;
  bool have_last_ = false;
  std::uint64_t last_index_ = 0;
  bool anchored_ = false;
  std::int64_t anchor_ns_ = 0;
  std::uint64_t ignored_ = 0;
};

}  // namespace torsion::io
