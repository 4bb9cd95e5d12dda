// SPDX-License-Identifier: Apache-2.0
#include "encoder/resample.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace torsion::encoder {
namespace {

// Modified Bessel function of the first kind, order 0 (power series; converges fast for β <= 20).
double bessel_i0(double x) noexcept {
  double sum = 1.0, term = 1.0;
  const double q = 0.25 * x * x;
  for (int k = 1; k < 60; ++k) {
    term *= q / (static_cast<double>(k) * static_cast<double>(k));
    sum += term;
    if (term < sum * 1e-17) break;
  }
  return sum;
}

constexpr double kMaxRatio = 64.0;  // widest decimation the kernel adapts to

}  // namespace

constexpr std::size_t kWindowTable = 4096;

Resampler::Resampler(ResampleOptions options) : opt_(options) {
  if (opt_.half_width < 1) throw std::invalid_argument("Resampler: half_width must be >= 1");
  if (!(opt_.cutoff > 0.0 && opt_.cutoff <= 0.5)) throw std::invalid_argument("Resampler: cutoff must be in (0, 0.5]");
  if (!(opt_.kaiser_beta >= 0.0)) throw std::invalid_argument("Resampler: kaiser_beta must be >= 0");
  const double i0_beta = bessel_i0(opt_.kaiser_beta);
  window_table_.resize(kWindowTable + 2);
  for (std::size_t i = 0; i <= kWindowTable; ++i) {
    const double x = static_cast<double>(i) / kWindowTable;
    window_table_[i] = bessel_i0(opt_.kaiser_beta * std::sqrt(std::max(0.0, 1.0 - x * x))) / i0_beta;
  }
  window_table_[kWindowTable + 1] = 0.0;
}

double Resampler::kaiser(double x) const noexcept {
  const double a = std::abs(x) * kWindowTable;
  if (!(a < static_cast<double>(kWindowTable))) return a == static_cast<double>(kWindowTable) ? window_table_[kWindowTable] : 0.0;
  const auto i = static_cast<std::size_t>(a);
  const double f = a - static_cast<double>(i);
  return window_table_[i] + f * (window_table_[i + 1] - window_table_[i]);
}

double Resampler::sinc_at(std::span<const double> y, double u, double ratio) const noexcept {
  const double stretch = std::clamp(ratio, 1.0, kMaxRatio);
  const double fc = opt_.cutoff / stretch;  // cycles per source sample
  const double half = static_cast<double>(opt_.half_width) * stretch;
  const auto n = static_cast<std::ptrdiff_t>(y.size());
  const auto lo = std::max<std::ptrdiff_t>(0, static_cast<std::ptrdiff_t>(std::floor(u - half)) + 1);
  const auto hi = std::min<std::ptrdiff_t>(n - 1, static_cast<std::ptrdiff_t>(std::floor(u + half)));
  double acc = 0.0, norm = 0.0;
  for (std::ptrdiff_t i = lo; i <= hi; ++i) {
    const double x = u - static_cast<double>(i);
    const double z = 2.0 * fc * x;
    const double sinc = std::abs(z) < 1e-12 ? 1.0 : std::sin(std::numbers::pi * z) / (std::numbers::pi * z);
    const double h = sinc * kaiser(x / half);
    acc += h * y[static_cast<std::size_t>(i)];
    norm += h;
  }
  return norm != 0.0 ? acc / norm : 0.0;
}

std::size_t Resampler::resample(std::span<const double> coord, std::span<const double> y, double c0, double dc,
                                std::span<double> out) const noexcept {
  const std::size_t n = coord.size();
  if (n < 2 || y.size() != n || !(dc > 0.0) || !(c0 >= coord.front())) return 0;
  std::size_t j = 0;
  std::size_t written = 0;
  for (; written < out.size(); ++written) {
    const double c = c0 + static_cast<double>(written) * dc;
    if (c > coord[n - 1]) break;
    while (j + 2 < n && coord[j + 1] < c) ++j;
    const double step = coord[j + 1] - coord[j];
    const double frac = step > 0.0 ? std::clamp((c - coord[j]) / step, 0.0, 1.0) : 0.0;
    if (opt_.method == ResampleMethod::linear) {
      out[written] = y[j] + frac * (y[j + 1] - y[j]);
    } else {
      const double ratio = step > 0.0 ? dc / step : 1.0;  // output step in source samples
      out[written] = sinc_at(y, static_cast<double>(j) + frac, ratio);
    }
  }
  return written;
}

void integrate_angle(std::span<const double> speed_rad_s, double sample_rate_hz, double angle0_rad,
                     std::span<double> out) noexcept {
  const std::size_t n = std::min(speed_rad_s.size(), out.size());
  if (n == 0) return;
  const double half_dt = 0.5 / sample_rate_hz;
  double a = angle0_rad;
  out[0] = a;
  for (std::size_t i = 1; i < n; ++i) {
    a += half_dt * (speed_rad_s[i - 1] + speed_rad_s[i]);  // trapezoid
    out[i] = a;
  }
}

}  // namespace torsion::encoder
