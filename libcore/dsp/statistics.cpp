// SPDX-License-Identifier: Apache-2.0
#include "dsp/statistics.hpp"

#include <cmath>
#include <limits>

#include "dsp/kernels.hpp"

namespace torsion::dsp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <class T>
Moments moments_impl(std::span<const T> x) noexcept {
  Moments m;
  m.count = x.size();
  if (x.empty()) {
    m.status = Status::kEmpty;
    m.mean = m.rms = m.std_dev = m.peak_abs = m.crest_factor = m.skewness = m.kurtosis = kNaN;
    return m;
  }
  double s1 = 0.0;
  double s_sq = 0.0;
#pragma omp simd reduction(+ : s1, s_sq)
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double v = static_cast<double>(x[i]);
    s1 += v;
    s_sq += v * v;
  }
  const double n = static_cast<double>(x.size());
  if (!std::isfinite(s1) || !std::isfinite(s_sq)) {
    m.status = Status::kNonFinite;
    m.mean = m.rms = m.std_dev = m.peak_abs = m.crest_factor = m.skewness = m.kurtosis = kNaN;
    return m;
  }
  m.mean = s1 / n;
  m.rms = std::sqrt(s_sq / n);
  // Centred moments in a second pass: the one-pass formula cancels catastrophically when the
  // mean (the IAS speed) is much larger than the fluctuation.
  double c2 = 0.0;
  double c3 = 0.0;
  double c4 = 0.0;
  double peak = 0.0;
  const double mu = m.mean;
#pragma omp simd reduction(+ : c2, c3, c4) reduction(max : peak)
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double d = static_cast<double>(x[i]) - mu;
    const double d2 = d * d;
    c2 += d2;
    c3 += d2 * d;
    c4 += d2 * d2;
    peak = std::fabs(d) > peak ? std::fabs(d) : peak;
  }
  m.peak_abs = peak;
  c2 /= n;
  c3 /= n;
  c4 /= n;
  m.std_dev = std::sqrt(c2);
  // Zero spread (or spread lost below the resolution of the mean): the ratios are undefined.
  if (!(c2 > 0.0) || m.std_dev <= 1e-14 * std::fabs(mu)) {
    m.status = Status::kConstant;
    m.crest_factor = m.skewness = m.kurtosis = kNaN;
    return m;
  }
  m.crest_factor = peak / m.std_dev;
  m.skewness = c3 / (c2 * m.std_dev);
  m.kurtosis = c4 / (c2 * c2);
  m.status = Status::kOk;
  return m;
}

// The mean alone, one pass (the filters call it on every window). NaN for empty input.
template <class T>
double mean_impl(std::span<const T> x) noexcept {
  if (x.empty()) return kNaN;
  double s1 = 0.0;
#pragma omp simd reduction(+ : s1)
  for (std::size_t i = 0; i < x.size(); ++i) s1 += static_cast<double>(x[i]);
  return s1 / static_cast<double>(x.size());
}

}  // namespace

// The cloned entry points inline moments_impl, so each ISA gets its own vectorised body.
TORSION_DSP_CLONES Moments moments(std::span<const float> x) noexcept { return moments_impl(x); }
TORSION_DSP_CLONES Moments moments(std::span<const double> x) noexcept { return moments_impl(x); }

TORSION_DSP_CLONES double mean(std::span<const float> x) noexcept { return mean_impl(x); }
TORSION_DSP_CLONES double mean(std::span<const double> x) noexcept { return mean_impl(x); }
double rms(std::span<const float> x) noexcept { return moments(x).rms; }
double rms(std::span<const double> x) noexcept { return moments(x).rms; }
double crest_factor(std::span<const float> x) noexcept { return moments(x).crest_factor; }
double crest_factor(std::span<const double> x) noexcept { return moments(x).crest_factor; }
double kurtosis(std::span<const float> x) noexcept { return moments(x).kurtosis; }
double kurtosis(std::span<const double> x) noexcept { return moments(x).kurtosis; }

}  // namespace torsion::dsp
