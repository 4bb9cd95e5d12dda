// SPDX-License-Identifier: Apache-2.0
#include "dsp/kurtogram.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/kernels.hpp"  // TORSION_DSP_CLONES
#include "dsp/statistics.hpp"

namespace torsion::dsp {
namespace {

constexpr double kLog2Of3Minus1 = 0.5849625007211562;  // log2(3) - 1

struct Row {
  double level = 0;
  std::size_t bands = 1;
  std::vector<std::size_t> edges;  // bands + 1 bin edges, [edges[i], edges[i+1]) is band i
  std::size_t m = 0;               // inverse FFT size of the row (>= widest band)
  std::unique_ptr<ComplexFft> fft;
  std::unique_ptr<RealFft> ses_fft;  // m-point r2c of the band's squared envelope (infogram criteria)
  std::vector<double> sk;
  std::vector<double> value;  // the criterion's value (row_value())
};

bool criterion_ok(BandCriterion c) noexcept {
  switch (c) {
    case BandCriterion::kSpectralKurtosis:
    case BandCriterion::kSpectralNegentropy:
    case BandCriterion::kTimeNegentropy:
    case BandCriterion::kAverageNegentropy: return true;
  }
  return false;
}

// Natural log of a positive, normal double, branch-free and in 64-bit integer/double operations
// that SSE2, AVX2 and AVX-512 all have, so that the negentropy loop vectorises in every clone
// (std::log does not vectorise and took 60 % of the infogram's time). r = 2^k m with m in
// [sqrt(1/2), sqrt(2)) (the exponent split of musl's log, biased so that a logical shift gives k),
// ln m = 2 atanh(s) = 2 (s + s^3/3 + ... + s^11/11), s = (m - 1)/(m + 1), |s| <= 0.172: error
// below 2e-11 relative to max(1, |ln r|) against std::log over 1e-300 .. 1e300 - far inside what a
// band criterion needs (test_dsp_kurtogram compares every band with a std::log oracle).
inline double log_positive(double r) noexcept {
  constexpr std::uint64_t kSqrtHalf = 0x3fe6a09e667f3bcdULL;    // bits of sqrt(1/2)
  constexpr std::uint64_t kBias = std::uint64_t{1024} << 52;    // keeps tmp's top 12 bits k + 1024 >= 0
  constexpr std::uint64_t kTwo52 = 0x4330000000000000ULL;       // bits of 2^52
  const std::uint64_t ix = std::bit_cast<std::uint64_t>(r);
  const std::uint64_t tmp = ix - kSqrtHalf + kBias;
  const double m = std::bit_cast<double>(ix - ((tmp & 0xfff0000000000000ULL) - kBias));
  // (k + 1024) into the low mantissa bits of 2^52: an int -> double conversion AVX2 lacks.
  const double k = std::bit_cast<double>((tmp >> 52) | kTwo52) - (4503599627370496.0 + 1024.0);
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  const double series = 1.0 + s2 * (1.0 / 3 + s2 * (1.0 / 5 + s2 * (1.0 / 7 + s2 * (1.0 / 9 + s2 * (1.0 / 11)))));
  return k * std::numbers::ln2 + 2.0 * s * series;
}

// Antoni's (2016) negentropy of a non-negative sequence, N(v) = <(v/<v>) ln(v/<v>)>, given its sum.
// Two passes (the sum is the caller's first): normalising before the log keeps the result exact
// for any scale of v, where <v ln v>/<v> - ln<v> would cancel. 0 ln 0 = 0: the 1e-300 offset makes
// the log's argument positive and normal without a branch (a branch stops the vectoriser) and
// changes nothing else, since every r here is a float over a float-sized mean (|r| >> 1e-280).
TORSION_DSP_CLONES
double negentropy(const float* v, std::size_t count, double sum) noexcept {
  if (!(sum > 0.0) || count == 0) return std::numeric_limits<double>::quiet_NaN();
  const double inv_mean = static_cast<double>(count) / sum;
  double acc = 0.0;
#pragma omp simd reduction(+ : acc)
  for (std::size_t i = 0; i < count; ++i) {
    const double r = static_cast<double>(v[i]) * inv_mean;
    acc += r * log_positive(r + 1e-300);
  }
  return acc / static_cast<double>(count);
}

// SK of a complex envelope: <|c|^4> / <|c|^2>^2 - 2 (0 for circular Gaussian noise).
double complex_sk(const std::complex<float>* c, std::size_t count) noexcept {
  double s2 = 0.0;
  double s4 = 0.0;
#pragma omp simd reduction(+ : s2, s4)
  for (std::size_t i = 0; i < count; ++i) {
    const double p = static_cast<double>(c[i].real()) * c[i].real() + static_cast<double>(c[i].imag()) * c[i].imag();
    s2 += p;
    s4 += p * p;
  }
  if (!(s2 > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double n = static_cast<double>(count);
  return (s4 / n) / ((s2 / n) * (s2 / n)) - 2.0;
}

}  // namespace

const char* to_string(BandCriterion c) noexcept {
  switch (c) {
    case BandCriterion::kSpectralKurtosis: return "spectral_kurtosis";
    case BandCriterion::kSpectralNegentropy: return "spectral_negentropy";
    case BandCriterion::kTimeNegentropy: return "time_negentropy";
    case BandCriterion::kAverageNegentropy: return "average_negentropy";
  }
  return "unknown";
}

struct Kurtogram::Impl {
  std::size_t n;
  int max_level;
  double taper;  // fraction of the input tapered at each end
  RealFft rfft;
  ComplexFft full;  // for fixed bands of any width
  AlignedVector<float> real;
  AlignedVector<std::complex<float>> half;
  AlignedVector<std::complex<float>> work;  // n complex
  std::vector<Row> rows;
  BandCriterion last_criterion = BandCriterion::kSpectralKurtosis;

  Impl(std::size_t size, int levels, double edge_taper) : n(size), max_level(levels), taper(edge_taper), rfft(size), full(size), real(size), half(size / 2 + 1), work(size) {
    const std::size_t half_bins = n / 2;  // bins 0 .. n/2 - 1 are shared out; Nyquist is left out
    auto add_row = [&](double level, std::size_t bands) {
      Row r;
      r.level = level;
      r.bands = bands;
      r.edges.resize(bands + 1);
      std::size_t widest = 0;
      for (std::size_t i = 0; i <= bands; ++i) {
        r.edges[i] = static_cast<std::size_t>(std::llround(static_cast<double>(i) * static_cast<double>(half_bins) /
                                                           static_cast<double>(bands)));
      }
      for (std::size_t i = 0; i < bands; ++i) widest = std::max(widest, r.edges[i + 1] - r.edges[i]);
      r.m = good_fft_size(widest);
      r.fft = std::make_unique<ComplexFft>(r.m);
      r.ses_fft = std::make_unique<RealFft>(r.m);
      r.sk.assign(bands, 0.0);
      r.value.assign(bands, 0.0);
      rows.push_back(std::move(r));
    };
    add_row(0.0, 1);
    for (int k = 1; k <= max_level; ++k) {
      add_row(static_cast<double>(k), static_cast<std::size_t>(1) << k);
      if (k < max_level) add_row(static_cast<double>(k) + kLog2Of3Minus1, static_cast<std::size_t>(3) << (k - 1));
    }
  }

  Status spectrum(std::span<const float> x) noexcept {
    const Status st = check_signal(x, 16);
    if (st != Status::kOk) return st;
    if (x.size() > n) return Status::kTooLong;
    const float mu = static_cast<float>(mean(x));
    for (std::size_t i = 0; i < x.size(); ++i) real[i] = x[i] - mu;
    std::fill(real.begin() + static_cast<std::ptrdiff_t>(x.size()), real.end(), 0.0f);
    // Cosine taper over the edge stretches (half a Hann window each side).
    const std::size_t t = taper_samples(x.size());
    for (std::size_t i = 0; i < t; ++i) {
      const float w = static_cast<float>(0.5 - 0.5 * std::cos(std::numbers::pi * (static_cast<double>(i) + 0.5) / static_cast<double>(t)));
      real[i] *= w;
      real[x.size() - 1 - i] *= w;
    }
    rfft.forward(real, half);
    return Status::kOk;
  }

  std::size_t taper_samples(std::size_t len) const noexcept {
    return static_cast<std::size_t>(taper * static_cast<double>(len));
  }

  // SK of bins [k0, k1) through an inverse FFT of size m (decimated complex envelope); only the
  // samples that cover the untapered part of the input (not the tapers, not the zero padding) count.
  // The envelope is left in work[first, end).
  double band_sk(std::size_t k0, std::size_t k1, const ComplexFft& fft, std::size_t len, std::size_t& first,
                 std::size_t& end) noexcept {
    const std::size_t m = fft.size();
    std::fill(work.begin(), work.begin() + static_cast<std::ptrdiff_t>(m), std::complex<float>{});
    std::copy(half.begin() + static_cast<std::ptrdiff_t>(k0), half.begin() + static_cast<std::ptrdiff_t>(k1), work.begin());
    fft.inverse(std::span<const std::complex<float>>(work.data(), m), std::span<std::complex<float>>(work.data(), m));
    const double per_sample = static_cast<double>(m) / static_cast<double>(n);
    const std::size_t t = taper_samples(len);
    first = std::min(m - 1, static_cast<std::size_t>(std::ceil(per_sample * static_cast<double>(t))));
    end = static_cast<std::size_t>(std::floor(per_sample * static_cast<double>(len - t)));
    end = std::clamp<std::size_t>(end, first + 1, m);
    return complex_sk(work.data() + first, end - first);
  }
  double band_sk(std::size_t k0, std::size_t k1, const ComplexFft& fft, std::size_t len) noexcept {
    std::size_t first = 0, end = 0;
    return band_sk(k0, k1, fft, len, first, end);
  }

  // Infogram value of the band whose complex envelope band_sk() left in work[first, end), the
  // same untapered stretch as SK. The squared envelope goes to real[0, L); for the spectral
  // negentropy it is mean-removed, zero-padded to the row's m and transformed by ses (into work:
  // the envelope is no longer needed), and E_k = |.|^2 for k = 1 .. m/2 (DC is the removed mean;
  // the other half of the spectrum mirrors this one).
  double band_negentropy(BandCriterion criterion, std::size_t first, std::size_t end, const RealFft& ses) noexcept {
    const std::size_t len = end - first;
    const std::complex<float>* c = work.data() + first;
    float* e = real.data();
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t i = 0; i < len; ++i) {
      const float p = c[i].real() * c[i].real() + c[i].imag() * c[i].imag();
      e[i] = p;
      sum += p;
    }
    double time_ni = 0.0;
    if (criterion != BandCriterion::kSpectralNegentropy) {
      time_ni = negentropy(e, len, sum);
      if (criterion == BandCriterion::kTimeNegentropy) return time_ni;
    }
    const std::size_t m = ses.size();
    const float mu = static_cast<float>(sum / static_cast<double>(len));
#pragma omp simd
    for (std::size_t i = 0; i < len; ++i) e[i] -= mu;
    std::fill(e + len, e + m, 0.0f);
    ses.forward(std::span<const float>(e, m), std::span<std::complex<float>>(work.data(), m / 2 + 1));
    // E_k = |X_k|^2, k = 1 .. m/2, overwrite the (spent) squared envelope.
    const std::size_t bins = m / 2;
    const std::complex<float>* x = work.data() + 1;
    double sum_e = 0.0;
#pragma omp simd reduction(+ : sum_e)
    for (std::size_t k = 0; k < bins; ++k) {
      const float p = x[k].real() * x[k].real() + x[k].imag() * x[k].imag();
      e[k] = p;
      sum_e += p;
    }
    const double spec_ni = negentropy(e, bins, sum_e);
    if (criterion == BandCriterion::kSpectralNegentropy) return spec_ni;
    return 0.5 * (time_ni + spec_ni);
  }
};

Kurtogram::Kurtogram(std::size_t fft_size, int max_level, double edge_taper) {
  if (!(edge_taper >= 0.0 && edge_taper <= 0.25)) {
    throw std::invalid_argument("Kurtogram: edge_taper " + std::to_string(edge_taper) + " outside 0..0.25");
  }
  if (max_level < 0 || max_level > 12) {
    throw std::invalid_argument("Kurtogram: max_level " + std::to_string(max_level) + " outside 0..12");
  }
  const std::size_t need = static_cast<std::size_t>(1) << (max_level + 3);
  if (fft_size < need) {
    throw std::invalid_argument("Kurtogram: fft_size " + std::to_string(fft_size) + " < 2^(max_level + 3) = " +
                                std::to_string(need) + " (each finest band needs 4 bins)");
  }
  impl_ = std::make_unique<Impl>(fft_size, max_level, edge_taper);
}
Kurtogram::~Kurtogram() = default;
Kurtogram::Kurtogram(Kurtogram&&) noexcept = default;
Kurtogram& Kurtogram::operator=(Kurtogram&&) noexcept = default;
std::size_t Kurtogram::fft_size() const noexcept { return impl_->n; }
int Kurtogram::max_level() const noexcept { return impl_->max_level; }
int Kurtogram::rows() const noexcept { return static_cast<int>(impl_->rows.size()); }
double Kurtogram::row_level(int row) const noexcept {
  if (row < 0 || row >= rows()) return std::numeric_limits<double>::quiet_NaN();
  return impl_->rows[static_cast<std::size_t>(row)].level;
}
std::span<const double> Kurtogram::row_sk(int row) const noexcept {
  if (row < 0 || row >= rows()) return {};
  return impl_->rows[static_cast<std::size_t>(row)].sk;
}
std::span<const double> Kurtogram::row_value(int row) const noexcept {
  if (row < 0 || row >= rows()) return {};
  return impl_->rows[static_cast<std::size_t>(row)].value;
}
BandCriterion Kurtogram::last_criterion() const noexcept { return impl_->last_criterion; }

BandChoice Kurtogram::compute(std::span<const float> x, const KurtogramParams& params) noexcept {
  Impl& s = *impl_;
  BandChoice best;
  const int levels = params.max_level < 0 ? s.max_level : params.max_level;
  const BandCriterion criterion = params.criterion;
  best.criterion = criterion;
  if (params.max_level < -1 || levels > s.max_level || !(params.min_low >= 0.0) ||
      !(params.max_high <= 0.5) || !(params.min_low < params.max_high) || !criterion_ok(criterion)) {
    best.status = Status::kBadArgument;
    return best;
  }
  best.status = s.spectrum(x);
  if (best.status != Status::kOk) return best;
  s.last_criterion = criterion;
  const bool by_sk = criterion == BandCriterion::kSpectralKurtosis;
  const double nd = static_cast<double>(s.n);
  const int last_row = levels == 0 ? 0 : 2 * levels - 1;
  bool found = false;
  for (int ri = 0; ri < rows(); ++ri) {
    Row& row = s.rows[static_cast<std::size_t>(ri)];
    std::fill(row.sk.begin(), row.sk.end(), std::numeric_limits<double>::quiet_NaN());
    std::fill(row.value.begin(), row.value.end(), std::numeric_limits<double>::quiet_NaN());
    if (ri > last_row) continue;
    for (std::size_t b = 0; b < row.bands; ++b) {
      std::size_t first = 0, end = 0;
      const double sk = s.band_sk(row.edges[b], row.edges[b + 1], *row.fft, x.size(), first, end);
      row.sk[b] = sk;
      // The SK path is the kurtogram as it always was; the infogram criteria reuse the envelope.
      const double v = by_sk ? sk : s.band_negentropy(criterion, first, end, *row.ses_fft);
      row.value[b] = v;
      const double lo = static_cast<double>(row.edges[b]) / nd;
      const double hi = static_cast<double>(row.edges[b + 1]) / nd;
      if (!std::isfinite(v) || lo < params.min_low - 1e-12 || hi > params.max_high + 1e-12) continue;
      if (!found || v > best.value) {
        found = true;
        best.value = v;
        best.spectral_kurtosis = sk;
        best.band = Band{lo, hi};
        best.level = row.level;
      }
    }
  }
  if (!found) {
    best.status = Status::kBadArgument;  // no band inside [min_low, max_high] at these levels
    return best;
  }
  best.centre = best.band.centre();
  best.bandwidth = best.band.width();
  return best;
}

BandChoice Kurtogram::band_kurtosis(std::span<const float> x, Band band) noexcept {
  Impl& s = *impl_;
  BandChoice out;
  if (!(band.low >= 0.0 && band.high <= 0.5 && band.low < band.high)) {
    out.status = Status::kBadArgument;
    return out;
  }
  out.status = s.spectrum(x);
  if (out.status != Status::kOk) return out;
  const double nd = static_cast<double>(s.n);
  const std::size_t k0 = static_cast<std::size_t>(std::ceil(band.low * nd - 1e-9));
  const std::size_t k1 = std::min(s.n / 2, static_cast<std::size_t>(std::floor(band.high * nd + 1e-9)) + 1);
  if (k1 <= k0) {
    out.status = Status::kBadArgument;  // narrower than one bin
    return out;
  }
  out.spectral_kurtosis = s.band_sk(k0, k1, s.full, x.size());
  out.value = out.spectral_kurtosis;
  out.band = band;
  out.centre = band.centre();
  out.bandwidth = band.width();
  out.level = std::log2(0.5 / band.width());
  return out;
}

}  // namespace torsion::dsp
