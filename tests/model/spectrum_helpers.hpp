// SPDX-License-Identifier: Apache-2.0
#pragma once
// Small spectral helpers for the model tests, on FFTW directly (the dsp library is tested on its
// own; these tests must not depend on it). Amplitude spectra with a Hann window, the squared
// envelope of a band (FFT-domain Hilbert transform), and peak/floor readings.

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

namespace torsion::model::testing {

struct Spectrum {
  std::vector<double> amp;  // one-sided amplitude, bin k at k * df
  double df = 0;
  [[nodiscard]] std::size_t bin(double f) const { return static_cast<std::size_t>(std::lround(f / df)); }
  // Largest amplitude within ±tol_hz of f.
  [[nodiscard]] double peak(double f, double tol_hz) const {
    const auto lo = bin(std::max(f - tol_hz, 0.0)), hi = std::min(bin(f + tol_hz), amp.size() - 1);
    double m = 0;
    for (auto k = lo; k <= hi; ++k) m = std::max(m, amp[k]);
    return m;
  }
  // Median amplitude over [f - span, f + span] leaving out ±gap around f.
  [[nodiscard]] double floor(double f, double span_hz, double gap_hz) const {
    std::vector<double> v;
    const auto lo = bin(std::max(f - span_hz, df)), hi = std::min(bin(f + span_hz), amp.size() - 1);
    for (auto k = lo; k <= hi; ++k) {
      if (std::abs(static_cast<double>(k) * df - f) > gap_hz) v.push_back(amp[k]);
    }
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  }
};

inline Spectrum amplitude_spectrum(std::vector<double> x, double fs) {
  const std::size_t n = x.size();
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  double wsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n));
    x[i] = (x[i] - mean) * w;
    wsum += w;
  }
  std::vector<std::complex<double>> out(n / 2 + 1);
  fftw_plan p = fftw_plan_dft_r2c_1d(static_cast<int>(n), x.data(), reinterpret_cast<fftw_complex*>(out.data()),
                                     FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);
  Spectrum s;
  s.df = fs / static_cast<double>(n);
  s.amp.resize(out.size());
  for (std::size_t k = 0; k < out.size(); ++k) s.amp[k] = 2.0 * std::abs(out[k]) / wsum;
  return s;
}

// Squared envelope of x band-passed to [f_lo, f_hi] (ideal FFT filter + analytic signal).
inline std::vector<double> squared_envelope(const std::vector<double>& x, double fs, double f_lo, double f_hi) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> a(n), b(n);
  for (std::size_t i = 0; i < n; ++i) a[i] = x[i];
  fftw_plan fwd = fftw_plan_dft_1d(static_cast<int>(n), reinterpret_cast<fftw_complex*>(a.data()),
                                   reinterpret_cast<fftw_complex*>(b.data()), FFTW_FORWARD, FFTW_ESTIMATE);
  fftw_execute(fwd);
  fftw_destroy_plan(fwd);
  for (std::size_t k = 0; k < n; ++k) {
    const double f = static_cast<double>(k) * fs / static_cast<double>(n);
    const bool keep = k <= n / 2 && f >= f_lo && f <= f_hi;
    b[k] = keep ? 2.0 * b[k] / static_cast<double>(n) : 0.0;  // one-sided: analytic signal
  }
  fftw_plan inv = fftw_plan_dft_1d(static_cast<int>(n), reinterpret_cast<fftw_complex*>(b.data()),
                                   reinterpret_cast<fftw_complex*>(a.data()), FFTW_BACKWARD, FFTW_ESTIMATE);
  fftw_execute(inv);
  fftw_destroy_plan(inv);
  std::vector<double> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::norm(a[i]);
  return e;
}

inline double kurtosis(const std::vector<double>& x) {
  double m = 0;
  for (double v : x) m += v;
  m /= static_cast<double>(x.size());
  double m2 = 0, m4 = 0;
  for (double v : x) {
    const double d = (v - m) * (v - m);
    m2 += d;
    m4 += d * d;
  }
  m2 /= static_cast<double>(x.size());
  m4 /= static_cast<double>(x.size());
  return m4 / (m2 * m2);
}

}  // namespace torsion::model::testing
