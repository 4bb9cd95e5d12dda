// SPDX-License-Identifier: Apache-2.0
#include "dsp/conditioning.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace torsion::dsp {
namespace {

// Per-sample mask: what the later stages may read and what a repair may touch.
enum : std::uint8_t { kGood = 0, kNonFiniteSample = 1, kDropout = 2, kLongDropout = 3, kCandidate = 4 };

constexpr std::size_t kMinOutlierWindow = 64;  // good samples the order statistics need (4 x the minimum k)
constexpr std::size_t kLevelCache = 8;         // levels whose run statistics are kept per call
constexpr double kClipGap = 0.1;  // of the window's range: a run at an extreme closer to the rest is clipping
constexpr std::size_t kBuckets = 2048;  // radix selection: 11-bit digits

// Order-preserving map of a float onto an unsigned key (negative: all bits flipped; positive:
// the sign bit set), and back. -0 is keyed as +0, so equal floats share a key. Branch-free: the
// signs of a zero-mean window are a coin toss.
std::uint32_t key_of(float v) noexcept {
  std::uint32_t u = std::bit_cast<std::uint32_t>(v);
  u = u == 0x80000000u ? 0u : u;
  const auto flip = static_cast<std::uint32_t>(static_cast<std::int32_t>(u) >> 31) | 0x80000000u;
  return u ^ flip;
}
float float_of(std::uint32_t key) noexcept {
  return std::bit_cast<float>((key & 0x80000000u) != 0 ? (key & 0x7FFFFFFFu) : ~key);
}

// The digit whose bucket holds the element of rank `rank` (0-based, counted over the histogram);
// rank becomes the rank inside that bucket.
std::uint32_t digit_of_rank(const std::size_t* hist, std::size_t buckets, std::size_t& rank) noexcept {
  std::size_t b = 0;
  while (b + 1 < buckets && rank >= hist[b]) rank -= hist[b++];
  return static_cast<std::uint32_t>(b);
}

bool subnormal(float v) noexcept {
  return std::fabs(v) < FLT_MIN && v != 0.0f;
}

bool finite_at_least(double v, double lo) noexcept {
  return std::isfinite(v) && v >= lo;
}

bool params_ok(const ConditioningParams& p) noexcept {
  return finite_at_least(p.outlier_factor, 1.0) && p.outlier_factor > 1.0 && p.max_outlier_run >= 1 &&
         p.outlier_min_rank > p.max_outlier_run && p.outlier_rank_divisor >= 1 &&
         finite_at_least(p.outlier_isolation, 1.0) && p.outlier_guard >= 1 &&
         p.repair_margin <= p.outlier_guard && p.min_dropout_run >= 2 &&
         p.max_dropout_run >= p.min_dropout_run && std::isfinite(p.dropout_false_alarm) &&
         p.dropout_false_alarm > 0.0 && p.dropout_false_alarm < 1.0;
}

// Run statistics of one level v: the runs at v and their samples, by run length in octaves
// (bucket b: lengths 2^b .. 2^(b+1) - 1). A candidate of length L (octave t, L' = 2^t):
// - vouched for: if kVouchers other runs at v are at least L' / 4 long, the level holds that long
//   as a matter of course (a quiet quantised signal's zero between bursts) - not a dropout. Fewer
//   may be other dropouts at the same value (two lost packets both read as zeros), so they are
//   neither vouchers nor evidence;
// - else judged against the tail below them: the runs of L' / 16 .. L' / 4 - 1 at v (else every
//   shorter run). Run lengths taken as geometric, hence memoryless: the excess of those N runs
//   over a (the shortest length taken) is a geometric cut at `span` (the number of lengths
//   taken), whose stay probability q follows from its mean (truncated_stay), and
//   ~ N q^(L - a) / (1 - q^span) runs of L or more are expected; a dropout if that is <=
//   dropout_false_alarm. The tail, not all runs: a level is a mixture (zero crossings inside a
//   burst are short, the quiet between bursts holds long).
constexpr std::size_t kVouchers = 4;
constexpr std::size_t kOctaves = 40;
struct Level {
  float value = 0;
  std::array<std::size_t, kOctaves> runs{};
  std::array<std::size_t, kOctaves> samples{};
};

// Stay probability q of geometric run lengths seen only from a to a + span - 1 (excess e =
// length - a in 0 .. span - 1, P(e) ~ q^e): the truncated geometric's maximum-likelihood estimate,
// whose mean equals the sample's mean excess (bisection; the mean rises with q). Lengths that do
// not fall off (mean excess near (span - 1) / 2, a flat tail) give q ~ 1 - 1e-6: nothing is
// improbable there.
double truncated_stay(double mean_excess, double span) noexcept {
  constexpr double kTop = 1.0 - 1e-6;
  const auto mean_of = [span](double q) noexcept {
    const double qs = std::pow(q, span);
    return q / (1.0 - q) - span * qs / (1.0 - qs);
  };
  if (!(mean_excess > 0.0)) return 0.0;
  if (mean_excess >= mean_of(kTop)) return kTop;
  double lo = 0.0, hi = kTop;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mean_of(mid) < mean_excess ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

void validate(const ConditioningParams& p) {
  const auto bad = [](const std::string& what) {
    throw std::invalid_argument("ConditioningParams: " + what);
  };
  if (!(p.outlier_factor > 1.0) || !std::isfinite(p.outlier_factor))
    bad("outlier_factor " + std::to_string(p.outlier_factor) + " must be finite and > 1");
  if (p.max_outlier_run < 1) bad("max_outlier_run must be >= 1");
  if (p.outlier_min_rank <= p.max_outlier_run)
    bad("outlier_min_rank " + std::to_string(p.outlier_min_rank) + " must exceed max_outlier_run " +
        std::to_string(p.max_outlier_run));
  if (p.outlier_rank_divisor < 1) bad("outlier_rank_divisor must be >= 1");
  if (!(p.outlier_isolation >= 1.0) || !std::isfinite(p.outlier_isolation))
    bad("outlier_isolation " + std::to_string(p.outlier_isolation) + " must be finite and >= 1");
  if (p.outlier_guard < 1) bad("outlier_guard must be >= 1");
  if (p.repair_margin > p.outlier_guard)
    bad("repair_margin " + std::to_string(p.repair_margin) + " > outlier_guard " +
        std::to_string(p.outlier_guard));
  if (p.min_dropout_run < 2) bad("min_dropout_run " + std::to_string(p.min_dropout_run) + " < 2");
  if (p.max_dropout_run < p.min_dropout_run)
    bad("max_dropout_run " + std::to_string(p.max_dropout_run) + " < min_dropout_run " +
        std::to_string(p.min_dropout_run));
  if (!(p.dropout_false_alarm > 0.0 && p.dropout_false_alarm < 1.0))
    bad("dropout_false_alarm " + std::to_string(p.dropout_false_alarm) + " must be in (0, 1)");
}

Conditioner::Conditioner(std::size_t max_window) : work_(max_window), mask_(max_window), hist_(kBuckets) {
  if (max_window == 0) throw std::invalid_argument("Conditioner: max_window must be > 0");
}

void Conditioner::note_span(std::size_t begin, std::size_t end) noexcept {
  if (span_count_ < spans_.size()) {
    spans_[span_count_++] = RepairedSpan{begin, end};
  } else {
    spans_truncated_ = true;
  }
}

ConditioningReport Conditioner::condition(std::span<const float> in, std::span<float> out,
                                          const ConditioningParams& p) noexcept {
  span_count_ = 0;
  spans_truncated_ = false;
  ConditioningReport r;
  const std::size_t n = in.size();
  r.samples = n;
  if (n == 0) return r;  // kEmpty
  if (n > work_.size()) {
    r.status = Status::kTooLong;
    return r;
  }
  const std::less<const float*> before;
  const bool overlap = before(in.data(), out.data() + out.size()) && before(out.data(), in.data() + n);
  if (out.size() != n || overlap || !params_ok(p)) {
    r.status = Status::kBadArgument;
    return r;
  }
  std::uint8_t* const mask = mask_.data();
  std::size_t* const hist = hist_.data();

  // 1. Sanitise: NaN/inf -> 0 (masked out of everything), denormals -> 0. On the way: equal
  //    adjacent pairs, the extremes, the top-digit histogram of the median's radix selection, and
  //    every run of >= min_dropout_run equal samples marked as a dropout candidate.
  std::fill(hist, hist + kBuckets, std::size_t{0});
  std::size_t good = 0, pairs = 0, equal_pairs = 0, run = 0;
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  bool prev_good = false;
  float prev = 0.0f;
  const auto close_run = [&](std::size_t end) noexcept {
    if (run >= p.min_dropout_run) std::fill(mask + (end - run), mask + end, kCandidate);
  };
  for (std::size_t i = 0; i < n; ++i) {
    float v = in[i];
    if (!std::isfinite(v)) {
      ++r.non_finite;
      out[i] = p.enabled ? 0.0f : v;
      mask[i] = kNonFiniteSample;
      close_run(i);
      run = 0;
      prev_good = false;
      continue;
    }
    if (subnormal(v)) {
      ++r.denormals;
      if (p.enabled) v = 0.0f;
    }
    out[i] = v;
    mask[i] = kGood;
    ++good;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
    ++hist[key_of(v) >> 21];
    if (prev_good && v == prev) {
      ++equal_pairs;
      ++run;
    } else {
      close_run(i);
      run = 1;
    }
    pairs += prev_good ? 1 : 0;
    prev = v;
    prev_good = true;
  }
  close_run(n);
  const Status final_status = r.non_finite > 0 ? Status::kNonFinite : Status::kOk;
  if (good == 0 || !(hi > lo)) {  // nothing varies: nothing to measure against
    r.status = r.non_finite > 0 ? Status::kNonFinite : Status::kConstant;
    r.centre = good > 0 ? static_cast<double>(lo) : 0.0;
    return r;
  }
  if (!p.enabled) {
    r.status = final_status;
    return r;
  }

  // 2. Dropouts. Pooled rule: runs of L or more equal samples occur ~ good * q^(L-1) times.
  std::size_t min_run = p.min_dropout_run;
  if (equal_pairs > 0) {
    const double q = static_cast<double>(equal_pairs) / static_cast<double>(pairs);
    const double need =
        q >= 1.0 ? std::numeric_limits<double>::infinity()
                 : 1.0 + std::ceil(std::log(p.dropout_false_alarm / static_cast<double>(good)) / std::log(q));
    if (need >= static_cast<double>(n)) {
      min_run = n + 1;  // the signal holds its values: no run can tell a dropout
    } else if (need > static_cast<double>(min_run)) {
      min_run = static_cast<std::size_t>(need);
    }
  }
  r.min_dropout_run = min_run;

  std::array<Level, kLevelCache> levels{};
  std::size_t cached = 0;
  bool extremes_known = false;
  float hi2 = lo, lo2 = hi;  // the largest value below hi, the smallest above lo
  const double range = static_cast<double>(hi) - static_cast<double>(lo);

  // The run statistics of level v (one pass over the window, the first time v is asked for).
  const auto level_of = [&](float v) noexcept -> const Level* {
    for (std::size_t c = 0; c < cached; ++c)
      if (levels[c].value == v) return &levels[c];
    if (cached == kLevelCache) return nullptr;
    Level& l = levels[cached++];
    l = Level{};
    l.value = v;
    for (std::size_t i = 0; i < n;) {
      if (mask[i] == kNonFiniteSample || out[i] != v) {
        ++i;
        continue;
      }
      std::size_t j = i + 1;
      while (j < n && mask[j] != kNonFiniteSample && out[j] == v) ++j;
      const std::size_t b =
          std::min<std::size_t>(static_cast<std::size_t>(std::bit_width(j - i)) - 1, kOctaves - 1);
      ++l.runs[b];
      l.samples[b] += j - i;
      i = j;
    }
    return &l;
  };

  const auto is_dropout = [&](float v, std::size_t len) noexcept -> bool {
    if (v == hi || v == lo) {  // at an extreme: clipping if the rest runs up to it, else standing apart
      if (!extremes_known) {
        for (std::size_t i = 0; i < n; ++i) {
          if (mask[i] == kNonFiniteSample) continue;
          const float x = out[i];
          if (x < hi && x > hi2) hi2 = x;
          if (x > lo && x < lo2) lo2 = x;
        }
        extremes_known = true;
      }
      const double gap = v == hi ? static_cast<double>(hi) - static_cast<double>(hi2)
                                 : static_cast<double>(lo2) - static_cast<double>(lo);
      return gap > kClipGap * range;
    }
    const Level* l = level_of(v);
    if (l == nullptr) return true;  // more than kLevelCache stuck levels: the pooled rule alone
    const std::size_t t =
        std::min<std::size_t>(static_cast<std::size_t>(std::bit_width(len)) - 1, kOctaves - 1);
    const std::size_t near = t >= 2 ? t - 2 : 0;  // octaves from here on: at least L' / 4 long
    std::size_t vouchers = 0;
    for (std::size_t b = near; b < kOctaves; ++b) vouchers += l->runs[b];
    if (vouchers - 1 >= kVouchers) return false;  // the level holds that long, often
    std::size_t runs = 0, samples = 0, top = near, from = near >= 2 ? near - 2 : 0;
    const auto tally = [&]() noexcept {
      runs = samples = 0;
      for (std::size_t b = from; b < top; ++b) {
        runs += l->runs[b];
        samples += l->samples[b];
      }
    };
    tally();
    if (runs == 0 && from > 0) {
      from = 0;
      tally();
    }
    if (runs == 0) return true;  // a level seen nowhere else (exact zeros in a float signal)
    const double a = static_cast<double>(std::size_t{1} << from);
    const double span = static_cast<double>((std::size_t{1} << top) - (std::size_t{1} << from));
    const double mean_excess = static_cast<double>(samples) / static_cast<double>(runs) - a;
    const double stay = truncated_stay(mean_excess, span);
    // Runs at v reaching a (the seen ones are those that stopped below a + span), then L.
    const double expected = static_cast<double>(runs) * std::pow(stay, static_cast<double>(len) - a) /
                            (1.0 - std::pow(stay, span));
    return expected <= p.dropout_false_alarm;
  };

  // The candidates (rare): a dropout leaves the median's histogram and the good samples.
  for (std::size_t i = 0; i < n;) {
    i = static_cast<std::size_t>(std::find(mask + i, mask + n, kCandidate) - mask);
    if (i == n) break;
    const float v = out[i];
    std::size_t j = i + 1;
    while (j < n && mask[j] == kCandidate && out[j] == v) ++j;  // two candidate runs may touch
    const std::size_t len = j - i;
    std::uint8_t verdict = kGood;
    if (len >= min_run && is_dropout(v, len)) {
      hist[key_of(v) >> 21] -= len;
      good -= len;
      if (len <= p.max_dropout_run) {
        verdict = kDropout;
        ++r.dropout_runs;
        r.dropout_samples += len;
      } else {
        verdict = kLongDropout;
        ++r.long_dropout_runs;
        r.long_dropout_samples += len;
      }
    }
    std::fill(mask + i, mask + j, verdict);
    i = j;
  }
  const std::size_t m = good;  // good samples: finite, not in a dropout

  // 3. Outliers. The median of the good samples by radix selection on their order-preserving
  //    keys (11 + 11 + 10 bits; the top digit's histogram came with step 1), R by a streaming
  //    top-k (a min-heap of the k largest deviations): both exact and O(n); two nth_element
  //    passes over a copy of a 65,536-sample window would cost 4x this whole call.
  float* const w = work_.data();
  float centre = 0.0f;
  if (m > 0) {
    std::size_t rank = m / 2;  // the element nth_element(m / 2) would give
    const std::uint32_t b1 = digit_of_rank(hist, kBuckets, rank);
    std::fill(hist, hist + kBuckets, std::size_t{0});
    std::size_t kept = 0;  // the good samples in b1, compacted into w
    for (std::size_t i = 0; i < n; ++i) {
      if (mask[i] != kGood) continue;
      const std::uint32_t key = key_of(out[i]);
      if ((key >> 21) != b1) continue;
      w[kept++] = out[i];
      ++hist[(key >> 10) & 0x7FFu];
    }
    const std::uint32_t b2 = digit_of_rank(hist, kBuckets, rank);
    std::fill(hist, hist + 1024, std::size_t{0});
    for (std::size_t t = 0; t < kept; ++t) {
      const std::uint32_t key = key_of(w[t]);
      if (((key >> 10) & 0x7FFu) == b2) ++hist[key & 0x3FFu];
    }
    const std::uint32_t b3 = digit_of_rank(hist, 1024, rank);
    centre = float_of((b1 << 21) | (b2 << 10) | b3);
  }
  r.centre = centre;
  if (m >= kMinOutlierWindow) {
    const std::size_t k = std::min(std::max(p.outlier_min_rank, m / p.outlier_rank_divisor), m / 4);
    const std::greater<float> heap_order;  // min-heap: w[0] is the smallest of the k kept
    std::size_t held = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mask[i] != kGood) continue;
      const float d = std::fabs(out[i] - centre);
      if (held < k) {
        w[held++] = d;
        if (held == k) std::make_heap(w, w + k, heap_order);
      } else if (d > w[0]) {
        std::pop_heap(w, w + k, heap_order);
        w[k - 1] = d;
        std::push_heap(w, w + k, heap_order);
      }
    }
    const double level = w[0];  // the k-th largest deviation
    r.reference_level = level;
    if (level > 0.0 && std::isfinite(level)) {
      const double thr = p.outlier_factor * level;
      r.outlier_threshold = thr;
      const double c = centre;
      // Deviation of the input: verdicts never see a repair. (A denormal's deviation differs
      // from its flushed zero's by less than FLT_MIN: no verdict turns on that.)
      const auto dev = [&](std::size_t i) noexcept { return std::fabs(static_cast<double>(in[i]) - c); };
      const std::size_t margin = p.repair_margin, guard = p.outlier_guard;
      for (std::size_t i = 0; i < n;) {
        if (mask[i] != kGood || !(dev(i) > thr)) {
          ++i;
          continue;
        }
        double peak = dev(i);
        std::size_t j = i + 1;
        while (j < n && mask[j] == kGood && dev(j) > thr) peak = std::max(peak, dev(j++));
        const std::size_t len = j - i;
        bool isolated = len <= p.max_outlier_run;
        if (isolated) {
          double g = 0.0;
          if (i > margin) {
            const std::size_t e = i - margin;
            for (std::size_t t = e > guard ? e - guard : 0; t < e; ++t)
              if (mask[t] == kGood) g = std::max(g, dev(t));
          }
          for (std::size_t t = j + margin; t < std::min(n, j + margin + guard); ++t)
            if (mask[t] == kGood) g = std::max(g, dev(t));
          isolated = peak >= p.outlier_isolation * g;
        }
        if (!isolated) {
          ++r.excursions;
          i = j;
          continue;
        }
        ++r.outlier_runs;
        r.outliers += len;
        // Replace [s, e): the run and up to `margin` good neighbours each side.
        std::size_t s = i, e = j;
        for (std::size_t t = 0; t < margin && s > 0 && mask[s - 1] == kGood; ++t) --s;
        for (std::size_t t = 0; t < margin && e < n && mask[e] == kGood; ++t) ++e;
        const bool has_l = s > 0 && mask[s - 1] == kGood;
        const bool has_r = e < n && mask[e] == kGood;
        double yl = has_l ? static_cast<double>(out[s - 1]) : c;
        double yr = has_r ? static_cast<double>(out[e]) : c;
        if (!has_l && has_r) yl = yr;
        if (!has_r && has_l) yr = yl;
        const double steps = static_cast<double>(e - s + 1);
        for (std::size_t t = s; t < e; ++t)
          out[t] = static_cast<float>(yl + (yr - yl) * static_cast<double>(t - s + 1) / steps);
        r.repaired += e - s;
        note_span(s, e);
        i = j;
      }
    }
  }

  // 4. Dropout fill: the mean of the good samples (after the outlier repair).
  if (r.dropout_runs > 0) {
    double sum = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (mask[i] == kGood) {
        sum += static_cast<double>(out[i]);
        ++count;
      }
    }
    const double fill = count > 0 ? sum / static_cast<double>(count) : static_cast<double>(centre);
    r.dropout_fill = fill;
    const float f = static_cast<float>(fill);
    for (std::size_t i = 0; i < n;) {
      if (mask[i] != kDropout) {
        ++i;
        continue;
      }
      const std::size_t s = i;
      while (i < n && mask[i] == kDropout) out[i++] = f;
      note_span(s, i);
    }
    r.repaired += r.dropout_samples;
  }
  r.status = final_status;
  return r;
}

}  // namespace torsion::dsp
