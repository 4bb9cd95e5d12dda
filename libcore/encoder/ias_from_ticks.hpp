// SPDX-License-Identifier: Apache-2.0
#pragma once
// IAS from counter-card tick counts, the elapsed-time method of eq. 40:
//   ω_i = Δθ / Δt = 2π f_counter / (R n_i).
// The output is sampled in angle (one sample per encoder line), so order spectra come directly;
// see encoder/resample.hpp for the time domain.
//
// Edge faults. A tick count is compared with the running median of the last `median_length`
// accepted counts (a causal median: one sample, one decision, no latency):
//  * n > (1 + tol)·median and n/median near an integer k >= 2: `missing_edge` — k−1 edges were
//    not seen; the angle index advances by k so the revolution count stays right.
//  * n < (1 − tol)·median: `extra_edge` — a spurious edge split an interval; the angle index
//    advances by the rounded running sum of such fragments (two halves advance it by one).
//  * any other deviation beyond tol: `outlier`.
// Flagged samples keep the eq. 40 value of their own raw count — they are never replaced by an
// interpolated value — and they do not enter the median. If `median_length` consecutive counts
// are flagged but agree with each other (a genuine speed step), the median is re-learnt from them
// and the sample that completes the run carries `relearned`. The first median_length/2 samples
// after start (or a reset) carry `warmup` (no median yet; they are not checked).
// Hot path: noexcept, no allocation after construction.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "encoder/encoder_config.hpp"

namespace torsion::encoder {

// Sample flags (bit-identical to the low bits of io::Sample::flags; see io/sample.hpp).
// Flag bits (kIas*):
inline constexpr std::uint32_t kIasMissingEdge = 1u << 0;  // the interval spans k >= 2 lines
inline constexpr std::uint32_t kIasExtraEdge = 1u << 1;    // the interval is a fragment of one line
inline constexpr std::uint32_t kIasOutlier = 1u << 2;      // far from the median but neither of the above
inline constexpr std::uint32_t kIasZeroTicks = 1u << 3;    // n = 0 (impossible; speed reported as 0)
inline constexpr std::uint32_t kIasGapBefore = 1u << 4;    // upstream loss before this sample (mark_gap)
inline constexpr std::uint32_t kIasWarmup = 1u << 5;       // not checked: running median not yet established
inline constexpr std::uint32_t kIasRelearned = 1u << 6;    // the median was re-learnt (speed step) at this sample
inline constexpr std::uint32_t kIasFirstEdge = 1u << 7;    // the count runs from the counter start, not from an edge
// Flags that make a sample unusable for analysis (the window scheduler's gap policy applies).
inline constexpr std::uint32_t kIasBadMask = kIasMissingEdge | kIasExtraEdge | kIasOutlier |
                                             kIasZeroTicks | kIasFirstEdge;

struct IasSample {
  std::uint64_t angle_index = 0;  // encoder lines since start: angle = angle_index · 2π/R
  double angle_rad = 0.0;         // angle_index · 2π/R
  double t_s = 0.0;               // time of the closing edge: Σ ticks / f_counter since start
  double speed_rad_s = 0.0;       // eq. 40 from this sample's own count
  std::uint32_t ticks = 0;        // n_i
  std::uint32_t flags = 0;        // kIas* flag bits
};

struct IasStats {
  std::uint64_t samples = 0;
  std::uint64_t missing_edges = 0;  // edges inferred missing (k−1 per missing_edge sample)
  std::uint64_t extra_edges = 0;    // samples flagged extra_edge
  std::uint64_t outliers = 0;
  std::uint64_t zero_ticks = 0;
  std::uint64_t gaps = 0;           // mark_gap calls
  std::uint64_t relearns = 0;
};

class IasFromTicks {
 public:
  // Throws std::invalid_argument (via validate) for an unusable config.
  explicit IasFromTicks(const EncoderConfig& cfg);

  // Difference form: n_i ticks since the previous edge (as the counter card reports it).
  [[nodiscard]] IasSample push_ticks(std::uint32_t ticks, std::uint32_t extra_flags = 0) noexcept;

  // Latched form: the raw 32-bit counter at each edge. The first latch only sets the reference
  // (returns false, nothing written); later ones give n = latch − previous (mod 2^32), which
  // handles counter wrap-around. The first latch after mark_gap(lost_edges > 0) closes an interval
  // spanning lost_edges + 1 lines, which is no eq. 40 sample: it advances the angle by one line
  // (mark_gap advanced it by the lost ones) and the time by the exact latch difference, becomes
  // the new reference and returns false; the next sample carries kIasGapBefore.
  [[nodiscard]] bool push_latch(std::uint32_t latch, IasSample& out, std::uint32_t extra_flags = 0) noexcept;

  // Forget the latch reference (a stale or out-of-order latch): the next latch only sets it.
  void restart_latch() noexcept {
    have_latch_ = false;
    latch_gap_ = false;
  }

  // Batch form of push_ticks; out.size() must be >= ticks.size(). Returns the count written.
  std::size_t push_ticks(std::span<const std::uint32_t> ticks, std::span<IasSample> out) noexcept;

  // Upstream loss (e.g. a CAN sequence jump): `lost_edges` lines passed unseen and, when
  // known (`elapsed_ticks` > 0), that many counter ticks elapsed over them. Advances the angle
  // index (and time when known); the next sample carries kIasGapBefore. The running median is
  // kept. In the latched form the next latch carries the elapsed time itself (see push_latch).
  void mark_gap(std::uint64_t lost_edges, std::uint64_t elapsed_ticks = 0) noexcept;

  // Aligns the angle index with an external sequence: the next sample closes edge `index`
  // (e.g. the wire format's edge sequence of the first count received).
  void set_next_angle_index(std::uint64_t index) noexcept { angle_index_ = index - 1; }  // mod 2^64

  // Forget the median (e.g. after a restart of the source); angle/time continue.
  void reset_detector() noexcept;

  [[nodiscard]] const IasStats& stats() const noexcept { return stats_; }
  [[nodiscard]] double median_ticks() const noexcept { return median_; }
  [[nodiscard]] double counter_clock_hz() const noexcept { return f_counter_; }
  [[nodiscard]] std::uint32_t lines_per_rev() const noexcept { return lines_; }

 private:
  void history_push(std::uint32_t n) noexcept;
  void rebuild_sorted() noexcept;

  static constexpr std::size_t kMaxMedian = 63;
  std::uint32_t lines_;
  double f_counter_;
  double pitch_rad_;
  double speed_numerator_;  // 2π f / R
  double tol_;
  std::size_t median_len_;

  std::array<std::uint32_t, kMaxMedian> history_{};  // ring of accepted counts
  std::array<std::uint32_t, kMaxMedian> sorted_{};   // the same counts, sorted (median by index)
  std::size_t hist_count_ = 0;
  std::size_t hist_pos_ = 0;
  double median_ = 0.0;

  std::array<std::uint32_t, kMaxMedian> rejected_{};  // run of consecutive flagged counts
  std::size_t rejected_count_ = 0;

  double fragment_lines_ = 0.0;      // running sum of n/median over consecutive extra_edge samples
  std::uint64_t fragment_advanced_ = 0;

  std::uint64_t angle_index_ = 0;
  std::uint64_t ticks_total_ = 0;
  std::uint32_t pending_flags_ = 0;
  bool have_latch_ = false;
  std::uint32_t last_latch_ = 0;
  bool latch_gap_ = false;            // the next latch spans a mark_gap(lost_edges > 0)
  std::uint64_t gap_ticks_before_ = 0;  // ticks_total_ before that mark_gap
  std::uint64_t gap_elapsed_ = 0;       // its elapsed_ticks
  IasStats stats_{};
};

}  // namespace torsion::encoder
