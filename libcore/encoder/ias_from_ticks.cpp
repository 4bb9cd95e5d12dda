// SPDX-License-Identifier: Apache-2.0
#include "encoder/ias_from_ticks.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace torsion::encoder {

IasFromTicks::IasFromTicks(const EncoderConfig& cfg)
    : lines_(cfg.lines_per_rev),
      f_counter_(cfg.counter_clock_hz),
      pitch_rad_(0.0),
      speed_numerator_(0.0),
      tol_(cfg.glitch_tolerance),
      median_len_(cfg.median_length) {
  validate(cfg);
  pitch_rad_ = 2.0 * std::numbers::pi / static_cast<double>(lines_);
  speed_numerator_ = 2.0 * std::numbers::pi * f_counter_ / static_cast<double>(lines_);  // eq. 40
}

void IasFromTicks::history_push(std::uint32_t n) noexcept {
  // Keep a sorted copy of the window: remove the evicted count, insert the new one (M <= 63).
  auto* first = sorted_.begin();
  auto* last = sorted_.begin() + static_cast<std::ptrdiff_t>(hist_count_);
  if (hist_count_ == median_len_) {
    auto* old = std::lower_bound(first, last, history_[hist_pos_]);
    std::copy(old + 1, last, old);
    --last;
  } else {
    ++hist_count_;
  }
  auto* at = std::upper_bound(first, last, n);
  std::copy_backward(at, last, last + 1);
  *at = n;
  history_[hist_pos_] = n;
  hist_pos_ = (hist_pos_ + 1) % median_len_;
  median_ = sorted_[hist_count_ / 2];
}

void IasFromTicks::rebuild_sorted() noexcept {
  std::copy_n(history_.begin(), hist_count_, sorted_.begin());
  std::sort(sorted_.begin(), sorted_.begin() + static_cast<std::ptrdiff_t>(hist_count_));
  median_ = sorted_[hist_count_ / 2];
}

void IasFromTicks::reset_detector() noexcept {
  hist_count_ = 0;
  hist_pos_ = 0;
  median_ = 0.0;
  rejected_count_ = 0;
  fragment_lines_ = 0.0;
  fragment_advanced_ = 0;
}

void IasFromTicks::mark_gap(std::uint64_t lost_edges, std::uint64_t elapsed_ticks) noexcept {
  if (have_latch_ && lost_edges > 0) {
    if (!latch_gap_) {
      latch_gap_ = true;
      gap_ticks_before_ = ticks_total_;
      gap_elapsed_ = 0;
    }
    gap_elapsed_ += elapsed_ticks;
  }
  angle_index_ += lost_edges;
  ticks_total_ += elapsed_ticks;
  pending_flags_ |= kIasGapBefore;
  fragment_lines_ = 0.0;
  fragment_advanced_ = 0;
  ++stats_.gaps;
}

IasSample IasFromTicks::push_ticks(std::uint32_t n, std::uint32_t extra_flags) noexcept {
  IasSample s;
  s.ticks = n;
  s.flags = extra_flags | pending_flags_;
  pending_flags_ = 0;
  ticks_total_ += n;
  s.t_s = static_cast<double>(ticks_total_) / f_counter_;
  s.speed_rad_s = n > 0 ? speed_numerator_ / static_cast<double>(n) : 0.0;  // eq. 40
  ++stats_.samples;

  std::uint64_t advance = 1;
  bool fragment = false;
  if (s.flags & kIasFirstEdge) {
    // Counted from the counter start, not from an edge: the reference edge, angle index stays.
    advance = angle_index_ == 0 ? 0 : 1;
  } else if (hist_count_ < median_len_ / 2 + 1 && n > 0) {
    s.flags |= kIasWarmup;
    history_push(n);
  } else {
    const double ratio = median_ > 0.0 ? static_cast<double>(n) / median_ : 0.0;
    if (n == 0) {
      s.flags |= kIasZeroTicks;
      ++stats_.zero_ticks;
    }
    if (n > 0 && std::abs(ratio - 1.0) <= tol_) {
      history_push(n);
      rejected_count_ = 0;
    } else {
      if (ratio < 1.0 - tol_) {
        s.flags |= kIasExtraEdge;
        ++stats_.extra_edges;
        fragment = true;
        fragment_lines_ += ratio;
        const auto total = static_cast<std::uint64_t>(std::llround(fragment_lines_));
        advance = total > fragment_advanced_ ? total - fragment_advanced_ : 0;
        fragment_advanced_ += advance;
      } else {
        const double k = std::round(ratio);
        if (k >= 2.0 && std::abs(ratio / k - 1.0) <= tol_) {
          s.flags |= kIasMissingEdge;
          advance = static_cast<std::uint64_t>(k);
          stats_.missing_edges += advance - 1;
        } else {
          s.flags |= kIasOutlier;
          ++stats_.outliers;
        }
      }
      // A run of consistent rejected counts is a real speed change: re-learn the median.
      if (n > 0) {
        rejected_[rejected_count_++] = n;
        if (rejected_count_ == median_len_) {
          std::array<std::uint32_t, kMaxMedian> tmp = rejected_;
          const std::size_t mid = median_len_ / 2;
          std::nth_element(tmp.begin(), tmp.begin() + static_cast<std::ptrdiff_t>(mid),
                           tmp.begin() + static_cast<std::ptrdiff_t>(median_len_));
          const double m = tmp[mid];
          const bool agree = std::all_of(rejected_.begin(), rejected_.begin() + static_cast<std::ptrdiff_t>(median_len_),
                                         [&](std::uint32_t v) { return std::abs(v / m - 1.0) <= tol_; });
          if (agree) {
            history_ = rejected_;
            hist_count_ = median_len_;
            hist_pos_ = 0;
            rebuild_sorted();
            s.flags |= kIasRelearned;
            ++stats_.relearns;
          }
          rejected_count_ = 0;
        }
      } else {
        rejected_count_ = 0;
      }
    }
  }
  if (!fragment) {
    fragment_lines_ = 0.0;
    fragment_advanced_ = 0;
  }
  angle_index_ += advance;
  s.angle_index = angle_index_;
  s.angle_rad = static_cast<double>(angle_index_) * pitch_rad_;
  return s;
}

bool IasFromTicks::push_latch(std::uint32_t latch, IasSample& out, std::uint32_t extra_flags) noexcept {
  if (!have_latch_) {
    have_latch_ = true;
    last_latch_ = latch;
    return false;
  }
  const std::uint32_t n = latch - last_latch_;  // modular: wrap-around of the 32-bit counter
  last_latch_ = latch;
  if (latch_gap_) {
    // The interval spans the lost lines and this one: it is not a line's eq. 40 sample (it would
    // be flagged missing_edge and advance the angle a second time). The true span S satisfies
    // S ≡ n (mod 2^32) and S > the ticks known over the lost lines (the closing interval is
    // < 2^32), so S = known + ((n − known) mod 2^32): exact even for a gap longer than a
    // counter period when the caller knew its length, and n itself when it did not.
    latch_gap_ = false;
    const std::uint32_t closing = n - static_cast<std::uint32_t>(gap_elapsed_);  // mod 2^32
    ticks_total_ = gap_ticks_before_ + gap_elapsed_ + closing;
    ++angle_index_;
    fragment_lines_ = 0.0;
    fragment_advanced_ = 0;
    return false;
  }
  out = push_ticks(n, extra_flags);
  return true;
}

std::size_t IasFromTicks::push_ticks(std::span<const std::uint32_t> ticks, std::span<IasSample> out) noexcept {
  const std::size_t n = std::min(ticks.size(), out.size());
  for (std::size_t i = 0; i < n; ++i) out[i] = push_ticks(ticks[i]);
  return n;
}

}  // namespace torsion::encoder
