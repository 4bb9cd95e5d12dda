// SPDX-License-Identifier: Apache-2.0
#include "baseline.hpp"

#include <fftw3.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>

namespace torsion::dsp::baseline {
namespace {

std::vector<std::complex<double>> fft(std::vector<std::complex<double>> x, int sign) {
  const int n = static_cast<int>(x.size());
  std::vector<std::complex<double>> out(x.size());
  fftw_plan p = fftw_plan_dft_1d(n, reinterpret_cast<fftw_complex*>(x.data()), reinterpret_cast<fftw_complex*>(out.data()),
                                 sign, FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);
  return out;
}

std::vector<double> centred(std::span<const float> x) {
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(x.size());
  std::vector<double> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) out[i] = x[i] - mu;
  return out;
}

double kurt(const std::vector<std::complex<double>>& c, std::size_t from, std::size_t to) {
  double m2 = 0, m4 = 0;
  for (std::size_t i = from; i < to; ++i) {
    m2 += std::norm(c[i]);
    m4 += std::norm(c[i]) * std::norm(c[i]);
  }
  const double n = static_cast<double>(to - from);
  return (m4 / n) / ((m2 / n) * (m2 / n)) - 2.0;
}

}  // namespace

std::vector<double> ar_fit(std::span<const float> xs, int order) {
  const auto x = centred(xs);
  const std::size_t p = static_cast<std::size_t>(order);
  std::vector<double> r(p + 1, 0.0);
  for (std::size_t k = 0; k <= p; ++k) {
    for (std::size_t i = 0; i + k < x.size(); ++i) r[k] += x[i] * x[i + k];
    r[k] /= static_cast<double>(x.size());
  }
  std::vector<double> a(p + 1, 0.0), prev(p + 1);
  a[0] = 1;
  double e = r[0];
  for (std::size_t m = 1; m <= p; ++m) {
    double acc = r[m];
    for (std::size_t i = 1; i < m; ++i) acc += a[i] * r[m - i];
    const double k = -acc / e;
    prev = a;
    for (std::size_t i = 1; i < m; ++i) a[i] = prev[i] + k * prev[m - i];
    a[m] = k;
    e *= 1 - k * k;
  }
  return a;
}

std::vector<float> ar_filter(std::span<const float> xs, const std::vector<double>& a) {
  const auto x = centred(xs);
  const std::size_t p = a.size() - 1;
  std::vector<float> e(x.size() - p);
  for (std::size_t n = p; n < x.size(); ++n) {
    double s = 0;
    for (std::size_t k = 0; k <= p; ++k) s += a[k] * x[n - k];
    e[n - p] = static_cast<float>(s);
  }
  return e;
}

std::vector<float> med(std::span<const float> xs, int length, int iterations) {
  const auto x = centred(xs);
  const std::size_t L = static_cast<std::size_t>(length);
  const std::size_t M = x.size() - L + 1;
  std::vector<std::vector<double>> R(L, std::vector<double>(L, 0.0));
  for (std::size_t j = 0; j < L; ++j) {
    for (std::size_t k = j; k < L; ++k) {
      double s = 0;
      for (std::size_t i = 0; i < M; ++i) s += x[i + j] * x[i + k];
      R[j][k] = R[k][j] = s;
    }
  }
  std::vector<double> f(L, 0.0), y(M);
  f[L / 2] = 1.0;
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < M; ++i) {
      double s = 0;
      for (std::size_t j = 0; j < L; ++j) s += f[j] * x[i + j];
      y[i] = s;
    }
    std::vector<double> b(L, 0.0);
    for (std::size_t j = 0; j < L; ++j) {
      for (std::size_t i = 0; i < M; ++i) b[j] += y[i] * y[i] * y[i] * x[i + j];
    }
    auto A = R;  // Gaussian elimination
    for (std::size_t c = 0; c < L; ++c) {
      for (std::size_t i = c + 1; i < L; ++i) {
        const double q = A[i][c] / A[c][c];
        for (std::size_t j = c; j < L; ++j) A[i][j] -= q * A[c][j];
        b[i] -= q * b[c];
      }
    }
    for (std::size_t i = L; i-- > 0;) {
      double s = b[i];
      for (std::size_t j = i + 1; j < L; ++j) s -= A[i][j] * f[j];
      f[i] = s / A[i][i];
    }
    double nrm = 0;
    for (double v : f) nrm += v * v;
    for (double& v : f) v /= std::sqrt(nrm);
  }
  std::vector<float> out(M);
  for (std::size_t i = 0; i < M; ++i) {
    double s = 0;
    for (std::size_t j = 0; j < L; ++j) s += f[j] * x[i + j];
    out[i] = static_cast<float>(s);
  }
  return out;
}

double kurtogram(std::span<const float> xs, int max_level) {
  const auto x = centred(xs);
  const std::size_t n = x.size();
  std::vector<std::complex<double>> xc(x.begin(), x.end());
  const auto X = fft(xc, FFTW_FORWARD);
  double best = -1e300;
  auto level_bands = [&](std::size_t bands) {
    for (std::size_t b = 0; b < bands; ++b) {
      const std::size_t k0 = b * (n / 2) / bands, k1 = (b + 1) * (n / 2) / bands;
      std::vector<std::complex<double>> Y(n, 0.0);
      for (std::size_t k = k0; k < k1; ++k) Y[k] = X[k];
      best = std::max(best, kurt(fft(Y, FFTW_BACKWARD), n / 32, n - n / 32));
    }
  };
  level_bands(1);
  for (int k = 1; k <= max_level; ++k) {
    level_bands(std::size_t{1} << k);
    if (k < max_level) level_bands(std::size_t{3} << (k - 1));
  }
  return best;
}

std::vector<float> squared_envelope_spectrum(std::span<const float> xs, double low, double high) {
  const auto x = centred(xs);
  const std::size_t n = x.size();
  std::vector<std::complex<double>> xc(x.begin(), x.end());
  auto X = fft(xc, FFTW_FORWARD);
  for (std::size_t k = 0; k < n; ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(n);
    X[k] *= (f >= low && f <= high) ? 2.0 / static_cast<double>(n) : 0.0;
  }
  const auto z = fft(X, FFTW_BACKWARD);
  std::vector<std::complex<double>> e(n);
  double mu = 0;
  for (std::size_t i = 0; i < n; ++i) mu += std::norm(z[i]);
  mu /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = std::norm(z[i]) - mu;
  const auto E = fft(e, FFTW_FORWARD);
  std::vector<float> out(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) out[k] = static_cast<float>(2.0 * std::abs(E[k]) / static_cast<double>(n));
  return out;
}

std::vector<float> amplitude_spectrum(std::span<const float> xs) {
  const auto x = centred(xs);
  const std::size_t n = x.size();
  std::vector<std::complex<double>> xc(n);
  double wsum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = 0.5 - 0.5 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n - 1));
    xc[i] = x[i] * w;
    wsum += w;
  }
  const auto X = fft(xc, FFTW_FORWARD);
  std::vector<float> out(n / 2 + 1);
  for (std::size_t k = 0; k <= n / 2; ++k) out[k] = static_cast<float>(2.0 * std::abs(X[k]) / wsum);
  return out;
}

}  // namespace torsion::dsp::baseline
