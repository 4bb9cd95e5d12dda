// SPDX-License-Identifier: Apache-2.0
#pragma once
// Deterministic test signals for the dsp suites.

#include <cmath>
#include <complex>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

namespace torsion::dsp::testing {

// The textbook DFT, O(n^2), as the reference FFT-based code is checked against:
// X_k = sum_t x_t e^(sign 2 pi i k t / n).
inline std::vector<std::complex<double>> dft(const std::vector<std::complex<double>>& x, int sign) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<double> acc = 0;
    for (std::size_t t = 0; t < n; ++t)
      acc += x[t] * std::polar(1.0, sign * 2 * std::numbers::pi * static_cast<double>((k * t) % n) /
                                        static_cast<double>(n));
    out[k] = acc;
  }
  return out;
}

inline std::vector<float> gaussian_noise(std::size_t n, double sigma, std::uint32_t seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> d(0.0, sigma);
  std::vector<float> x(n);
  for (auto& v : x) v = static_cast<float>(d(gen));
  return x;
}

// Impulses every `period` samples (first at `first`), each ringing through a lightly damped
// resonance at `f_res` cycles/sample with decay `damping` per sample: a bearing-fault model.
inline std::vector<double> impulse_train_through_resonance(std::size_t n, std::size_t period, std::size_t first,
                                                           double f_res, double damping, double amplitude = 1.0) {
  std::vector<double> x(n, 0.0);
  // Two-pole resonator y[n] = e + 2 r cos(w) y[n-1] - r^2 y[n-2].
  const double r = std::exp(-damping);
  const double w = 2.0 * std::numbers::pi * f_res;
  const double a1 = 2.0 * r * std::cos(w);
  const double a2 = -r * r;
  double y1 = 0.0, y2 = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double e = (i >= first && (i - first) % period == 0) ? amplitude : 0.0;
    const double y = e + a1 * y1 + a2 * y2;
    x[i] = y;
    y2 = y1;
    y1 = y;
  }
  return x;
}

}  // namespace torsion::dsp::testing
