// SPDX-License-Identifier: Apache-2.0
#pragma once
// Input conditioning before the diagnostic chain: finds and repairs what is not the machine in a
// window - isolated spikes (EMI, a bit error), dropouts (a run of exactly equal samples: a lost
// packet filled with zeros, a stuck converter), denormal floats - and counts NaN/inf. Every
// statistic the chain relies on (kurtosis, MED's objective, the kurtogram's SK) is a 4th-order
// measure, so one sample at 5x the signal's peak outweighs a whole train of fault impulses and the
// chain locks onto it; Randall & Antoni ("Rolling element bearing diagnostics - a tutorial", MSSP
// 25 (2011) 485) warn that envelope analysis is ruined the same way by non-stationary spikes. The
// conditioner removes them first.
//
// Outliers. A bearing fault's impulses are resonances ringing over many samples, repeated every
// fault period; an EMI spike is one or a few samples far beyond everything else. Scale-free rule:
//   c = median of the window, d_i = |x_i - c|, R = the k-th largest d_i, k = max(outlier_min_rank,
//   n / outlier_rank_divisor) (16 up to 64 Ki samples: R sits at the 2.4e-4 tail quantile, 3.7
//   sigma for Gaussian noise, whose largest of 2^20 samples is near 5.3 sigma, i.e. 1.5 R; for a
//   fault signal R is at the level of the repeated impulses' peaks).
//   A run of consecutive samples with d > outlier_factor * R (default 3) is an outlier run if it
//   is at most max_outlier_run samples long (default 4) and isolated: its largest d is at least
//   outlier_isolation (default 2) times every d in the outlier_guard (default 8) samples on each
//   side beyond the repair margin. A resonance rings: its next half-cycle is nearly as large as
//   its first, so a genuine impact that stands out of a window (one large impact among few) fails
//   the isolation test and is left alone (counted as an excursion); so are longer runs.
// Repair: the run and repair_margin (default 1) neighbours on each side - the converter's
// anti-alias filter smears a spike into its neighbours - are replaced by linear interpolation
// between the good samples on either side (one side: held; neither: the median). Linear
// interpolation, rather than the local median, keeps the waveform continuous: a median fill
// leaves a step to each neighbour, a small impulse of its own. Over 3-6 samples the loss of the
// signal's own content is negligible next to the spike's 4th-power weight.
//
// Dropouts. A run of >= min_dropout_run (default 24) exactly equal consecutive samples in a window
// that otherwise varies. Coarsely quantised signals (16-bit PCM of a quiet sensor, an encoder's
// IAS) repeat values legitimately, so the run must also be improbable for that signal:
//   - pooled: with p the fraction of adjacent pairs that are equal, runs of L or more occur about
//     n p^(L-1) times in a window; a run counts only if n p^(L-1) <= dropout_false_alarm (1e-3),
//     which raises the minimum length for a signal that holds values (a sample-and-hold staircase
//     never qualifies);
//   - at an extreme of the window (its maximum or minimum): clipping if the rest of the signal
//     runs up to it - the gap to the next distinct value is at most a tenth of the window's range
//     - which is left for the chain's clipping check (libcore/diag/chain.cpp), not duplicated
//     here and never reported; a dropout if it stands apart (zeros in an IAS window, speed ~27);
//   - inside the range, judged against its own level v (the most common level of a quiet
//     quantised signal holds far longer than the pooled p says, and mixes short holds - zero
//     crossings in a burst - with long ones - the quiet between bursts): not a dropout if 4 other
//     runs at v are at least a quarter as long (octave resolution: L' / 4, L' = L rounded down to
//     a power of two); else, with run lengths taken as geometric (memoryless), the stay
//     probability q of the level's tail below - its runs of L' / 16 .. L' / 4 - 1, else all
//     shorter ones - gives the expected number of runs of L or more, and the run is a dropout if
//     that is <= dropout_false_alarm. A level seen nowhere else (exact zeros in a float signal,
//     however many dropouts share them, up to 4) always counts.
// Runs up to max_dropout_run (default 2048, 1/32 of a daemon window) are filled with the mean of
// the good samples: after the chain's mean removal the gap is exactly zero, so it adds no
// impulse, no power and no shift of the mean; a linear or zero fill of a window with a large mean
// (IAS) would leave a step of that size at each end. Longer runs are reported, not repaired: the
// window has lost too much to be trusted (usable() is false).
//
// Denormals (non-zero, |x| < FLT_MIN) are counted and flushed to zero: they slow every later
// multiply by ~100x and carry no signal. NaN/inf are counted and written as 0; they are left out of
// every statistic and no repair touches them. The chain refuses such a window anyway (status).
//
// Detection reads the input; repairs go to the output, so the verdicts do not depend on the
// order of the runs. The median and R are exact order statistics of the good samples (finite,
// not in a dropout), found in O(n): the median by radix selection on the floats'
// order-preserving bit patterns, R by a streaming top-k heap; the whole call takes about half the
// time of one nth_element over a copy of the window (~0.26 ms for 65,536 samples on the dev VM).
// A Conditioner owns its workspace (a float scratch and a byte mask of the maximum window, a
// 2048-bucket histogram); condition() allocates nothing and never throws. One per analysis
// thread.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "dsp/status.hpp"

namespace torsion::dsp {

struct ConditioningParams {
  bool enabled = true;                      // false: a verbatim copy; non-finite and denormals only counted
  double outlier_factor = 3.0;              // threshold, in units of the reference deviation R
  std::size_t outlier_min_rank = 16;        // k >= this (> max_outlier_run: a spike cannot set R)
  std::size_t outlier_rank_divisor = 4096;  // k >= n / this: R stays at the same tail quantile
  std::size_t max_outlier_run = 4;          // longer runs above the threshold are not spikes
  double outlier_isolation = 2.0;           // run peak / largest deviation in the guard zones
  std::size_t outlier_guard = 8;            // samples inspected on each side of a run
  std::size_t repair_margin = 1;            // neighbours replaced with the run, each side
  std::size_t min_dropout_run = 24;         // shortest run of equal samples that can be a dropout
  std::size_t max_dropout_run = 2048;       // longest one repaired
  double dropout_false_alarm = 1e-3;        // runs per window allowed to count by chance
};

// Throws std::invalid_argument naming the field: outlier_factor > 1, outlier_min_rank >
// max_outlier_run >= 1, outlier_rank_divisor >= 1, outlier_isolation >= 1, outlier_guard >= 1,
// repair_margin <= outlier_guard, 2 <= min_dropout_run <= max_dropout_run, 0 < dropout_false_alarm
// < 1 (all finite).
void validate(const ConditioningParams& p);

struct ConditioningReport {
  // kEmpty; kTooLong (above max_window) or kBadArgument (out of another size, overlapping in, bad
  // params): nothing written. kNonFinite: NaN/inf present (takes precedence), the rest conditioned.
  // kConstant: every finite sample equal after flushing (all zeros, denormals only): copied,
  // nothing detected. kOk.
  Status status = Status::kEmpty;
  std::size_t samples = 0;
  std::size_t outliers = 0;  // samples in repaired outlier runs (margins not counted)
  std::size_t outlier_runs = 0;
  std::size_t excursions = 0;       // runs above the threshold left alone (too long, or not isolated)
  std::size_t dropout_samples = 0;  // in repaired dropouts
  std::size_t dropout_runs = 0;
  std::size_t long_dropout_samples = 0;  // in runs longer than max_dropout_run: not repaired
  std::size_t long_dropout_runs = 0;
  std::size_t denormals = 0;        // flushed to zero
  std::size_t non_finite = 0;       // written as zero
  std::size_t repaired = 0;         // output samples rewritten: outlier spans with margins, dropout fills
  double centre = 0;                // median of the good samples
  double reference_level = 0;       // R (see above)
  double outlier_threshold = 0;     // outlier_factor * R; 0: outlier stage not run (< 64 good
                                    // samples, or R == 0: no spread to measure against)
  std::size_t min_dropout_run = 0;  // the length a dropout needed in this window (pooled rule)
  double dropout_fill = 0;          // value written into repaired dropouts

  // The chain may analyse the output: status kOk and no long dropout.
  [[nodiscard]] bool usable() const noexcept { return status == Status::kOk && long_dropout_runs == 0; }
};

// A stretch of the output that the conditioner rewrote, [begin, end) in samples. Later stages
// that predict a sample from its neighbours (LP whitening) must not trust what they compute there:
// even a good repair is not the machine's signal, and an AR residual turns its error into an impulse.
struct RepairedSpan {
  std::size_t begin = 0;
  std::size_t end = 0;
};
inline constexpr std::size_t kMaxRepairedSpans = 256;

class Conditioner {
 public:
  // Workspace for windows of up to max_window samples. Throws std::invalid_argument if 0.
  explicit Conditioner(std::size_t max_window);

  std::size_t max_window() const noexcept { return work_.size(); }

  // Writes the conditioned copy of in to out (out.size() == in.size(), no overlap).
  ConditioningReport condition(std::span<const float> in, std::span<float> out,
                               const ConditioningParams& params = {}) noexcept;

  // The stretches the last condition() repaired (outlier runs with their margins, dropouts), in
  // order; at most kMaxRepairedSpans (spans_truncated() says when more were repaired).
  [[nodiscard]] std::span<const RepairedSpan> repaired_spans() const noexcept { return {spans_.data(), span_count_}; }
  [[nodiscard]] bool spans_truncated() const noexcept { return spans_truncated_; }

 private:
  std::vector<float> work_;         // the order statistics' scratch (radix-selection candidates, top-k heap)
  std::vector<std::uint8_t> mask_;  // per sample: good, non-finite, dropout, long dropout
  std::vector<std::size_t> hist_;   // radix-selection histogram (2048 buckets)
  std::array<RepairedSpan, kMaxRepairedSpans> spans_{};
  std::size_t span_count_ = 0;
  bool spans_truncated_ = false;
  void note_span(std::size_t begin, std::size_t end) noexcept;
};

}  // namespace torsion::dsp
