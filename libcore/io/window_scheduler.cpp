// SPDX-License-Identifier: Apache-2.0
#include "io/window_scheduler.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace torsion::io {
namespace {

constexpr double kMaxWindowSamples = 1 << 26;

bool is_integer(double v) { return std::isfinite(v) && v == std::floor(v); }

}  // namespace

void parse_window_config(config::ObjectReader& r, WindowConfig& out) {
  r.optional("length", out.length, {0.0, kMaxWindowSamples, true, false});
  r.optional("hop", out.hop, {0.0, kMaxWindowSamples, true, false});
  r.optional_enum("unit", out.unit, {{"samples", WindowUnit::samples}, {"revolutions", WindowUnit::revolutions}});
  r.optional_enum("gap_policy", out.gap_policy, {{"skip", GapPolicy::skip}, {"flag", GapPolicy::flag}});
  if (out.unit == WindowUnit::samples) {
    if (!is_integer(out.length)) r.report("length", "must be an integer number of samples with unit \"samples\"");
    if (!is_integer(out.hop)) r.report("hop", "must be an integer number of samples with unit \"samples\"");
  }
  if (out.hop > out.length)
    r.report("hop", "must not exceed length (" + std::to_string(out.length) + "), got " + std::to_string(out.hop));
  r.finish();
}

WindowScheduler::WindowScheduler(const WindowConfig& cfg, double samples_per_rev)
    : cfg_(cfg), samples_per_rev_(samples_per_rev), length_(0), hop_(0) {
  auto fail = [](const std::string& why) { throw std::invalid_argument("WindowScheduler: " + why); };
  if (cfg.unit == WindowUnit::samples) {
    if (!is_integer(cfg.length) || !is_integer(cfg.hop)) fail("length and hop must be integers with unit samples");
    length_ = static_cast<std::size_t>(cfg.length);
    hop_ = static_cast<std::size_t>(cfg.hop);
  } else {
    if (!(samples_per_rev > 0.0) || !std::isfinite(samples_per_rev))
      fail("unit revolutions needs samples_per_rev > 0, got " + std::to_string(samples_per_rev));
    length_ = static_cast<std::size_t>(std::llround(cfg.length * samples_per_rev));
    hop_ = static_cast<std::size_t>(std::llround(cfg.hop * samples_per_rev));
  }
  if (length_ == 0 || hop_ == 0) fail("window length and hop must be at least one sample");
  if (static_cast<double>(length_) > kMaxWindowSamples) fail("window longer than 2^26 samples");
  if (hop_ > length_) fail("hop (" + std::to_string(hop_) + " samples) exceeds length (" + std::to_string(length_) + ")");
  values_.assign(length_, 0.0f);
  index_.assign(length_, 0);
  time_ns_.assign(length_, 0);
  lost_before_.assign(length_, 0);
  bad_.assign(length_, 0);
}

void WindowScheduler::apply_pending_shift() noexcept {
  if (!shift_pending_) return;
  shift_pending_ = false;
  const std::size_t keep = length_ - hop_;
  if (keep > 0) {
    std::copy(values_.begin() + static_cast<std::ptrdiff_t>(hop_), values_.end(), values_.begin());
    std::copy(index_.begin() + static_cast<std::ptrdiff_t>(hop_), index_.end(), index_.begin());
    std::copy(time_ns_.begin() + static_cast<std::ptrdiff_t>(hop_), time_ns_.end(), time_ns_.begin());
    if (cfg_.gap_policy == GapPolicy::flag) {
      std::copy(lost_before_.begin() + static_cast<std::ptrdiff_t>(hop_), lost_before_.end(), lost_before_.begin());
      std::copy(bad_.begin() + static_cast<std::ptrdiff_t>(hop_), bad_.end(), bad_.begin());
    }
  }
  fill_ = keep;
  const auto h = static_cast<std::ptrdiff_t>(hop_);
  last_gap_pos_ -= h;
  last_bad_pos_ -= h;
  last_disorder_pos_ -= h;
}

void WindowScheduler::restart_after_defect() noexcept {
  if (fill_ > 0) {
    stats_.windows_skipped += (fill_ + hop_ - 1) / hop_;  // windows under way at buffer offsets 0, hop, …
    stats_.samples_discarded += fill_;
  }
  fill_ = 0;
  to_drop_ = stagger_;
  last_gap_pos_ = last_bad_pos_ = last_disorder_pos_ = -1;
}

std::size_t WindowScheduler::samples_to_next_window() const noexcept {
  const std::size_t fill = shift_pending_ ? length_ - hop_ : fill_;
  return to_drop_ + (length_ - fill);
}

void WindowScheduler::set_stagger(std::size_t samples) noexcept {
  stagger_ = std::min(samples, hop_ - 1);
  if (fill_ == 0) to_drop_ = stagger_;
}

void WindowScheduler::reset() noexcept {
  apply_pending_shift();
  restart_after_defect();
  have_last_ = false;
}

bool WindowScheduler::push(const Sample& s) noexcept {
  apply_pending_shift();
  ++stats_.samples_in;
  bool gap = false, disorder = false;
  std::uint64_t lost = 0;
  if (have_last_) {
    if (s.index > last_index_ + 1) {
      gap = true;
      lost = s.index - last_index_ - 1;
    } else if (s.index <= last_index_) {
      disorder = true;
    }
  }
  if ((s.flags & kSampleGapBefore) && !gap && have_last_) gap = true;
  const bool bad = (s.flags & kSampleBadMask) != 0;
  have_last_ = true;
  last_index_ = s.index;
  if (gap) {
    ++stats_.gaps;
    stats_.lost_samples += lost;
  }
  if (disorder) ++stats_.disorders;
  if (bad) ++stats_.bad_samples;

  const bool flag_policy = cfg_.gap_policy == GapPolicy::flag;
  if (!flag_policy) {
    if (gap || disorder || bad) restart_after_defect();
    if (bad) {
      ++stats_.samples_discarded;
      return false;
    }
  }
  if (to_drop_ > 0 && fill_ == 0) {
    --to_drop_;
    ++stats_.samples_discarded;
    return false;
  }
  const std::size_t pos = fill_;
  values_[pos] = static_cast<float>(s.value);
  index_[pos] = s.index;
  time_ns_[pos] = s.timestamp_ns;
  if (flag_policy) {
    lost_before_[pos] = static_cast<std::uint32_t>(std::min<std::uint64_t>(lost, 0xFFFFFFFFu));
    bad_[pos] = bad ? 1 : 0;
    const auto p = static_cast<std::ptrdiff_t>(pos);
    if (gap) last_gap_pos_ = p;
    if (disorder) last_disorder_pos_ = p;
    if (bad) last_bad_pos_ = p;
  }
  ++fill_;
  if (fill_ < length_) return false;
  shift_pending_ = true;
  ++stats_.windows_emitted;
  if (flag_policy && (last_gap_pos_ >= 1 || last_disorder_pos_ >= 1 || last_bad_pos_ >= 0)) ++stats_.windows_flagged;
  return true;
}

Window WindowScheduler::window() const noexcept {
  Window w;
  w.values = std::span<const float>(values_.data(), fill_);
  if (fill_ == 0) return w;
  WindowInfo& info = w.info;
  info.sequence = stats_.windows_emitted == 0 ? 0 : stats_.windows_emitted - 1;
  info.first_index = index_[0];
  info.last_index = index_[fill_ - 1];
  info.first_timestamp_ns = time_ns_[0];
  info.last_timestamp_ns = time_ns_[fill_ - 1];
  info.revolutions = samples_per_rev_ > 0.0 ? static_cast<double>(fill_) / samples_per_rev_ : 0.0;
  if (cfg_.gap_policy == GapPolicy::flag) {
    // A gap or disorder at position p lies between samples p−1 and p: inside only for p >= 1.
    if (last_gap_pos_ >= 1) info.flags |= kWindowGap;
    if (last_disorder_pos_ >= 1) info.flags |= kWindowDisorder;
    if (last_bad_pos_ >= 0) info.flags |= kWindowBadSample;
    if (info.flags != 0) {
      info.lost_samples = std::accumulate(lost_before_.begin() + 1, lost_before_.begin() + static_cast<std::ptrdiff_t>(fill_),
                                          std::uint64_t{0});
      info.bad_samples = static_cast<std::uint32_t>(
          std::count(bad_.begin(), bad_.begin() + static_cast<std::ptrdiff_t>(fill_), std::uint8_t{1}));
    }
  }
  return w;
}

}  // namespace torsion::io
