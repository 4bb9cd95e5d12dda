// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include "dsp/cepstrum_whitening.hpp"
#include "dsp/fft.hpp"
#include "dsp/spectrum.hpp"
#include "dsp/statistics.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::dft;

// The textbook construction in double: mean removal, cosine edge taper, zero padding to fft_size,
// X / (|X| + eps max|X|) (or, liftered, X / exp(low-quefrency part of the real cepstrum), bin 0
// taking bin 1's log magnitude), X_0 = 0, inverse DFT, the first n samples, mean removal and unit
// RMS over the untapered stretch.
std::vector<double> naive_cpw(const std::vector<float>& x, std::size_t fft_size, const CepstrumWhiteningParams& p) {
  const double eps = p.eps;
  const std::size_t lifter = p.lifter;
  const std::size_t n = x.size();
  const auto t = static_cast<std::size_t>(p.edge_taper * static_cast<double>(n));
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(n);
  std::vector<std::complex<double>> frame(fft_size, 0.0);
  for (std::size_t i = 0; i < n; ++i) frame[i] = x[i] - mu;
  for (std::size_t i = 0; i < t; ++i) {
    const double w = 0.5 - 0.5 * std::cos(kPi * (static_cast<double>(i) + 0.5) / static_cast<double>(t));
    frame[i] *= w;
    frame[n - 1 - i] *= w;
  }
  auto X = dft(frame, -1);
  double max_mag = 0;
  for (const auto& v : X) max_mag = std::max(max_mag, std::abs(v));
  const double floor = eps * max_mag;
  if (lifter == 0) {
    for (auto& v : X) v /= std::abs(v) + floor;
  } else {
    std::vector<std::complex<double>> logmag(fft_size);
    for (std::size_t k = 0; k < fft_size; ++k) logmag[k] = std::log(std::abs(X[k]) + floor);
    logmag[0] = logmag[1];
    auto c = dft(logmag, +1);
    for (std::size_t q = 0; q < fft_size; ++q) {
      const bool low = q <= lifter || q >= fft_size - lifter;
      c[q] = low ? c[q] / static_cast<double>(fft_size) : 0.0;
    }
    const auto s = dft(c, -1);
    for (std::size_t k = 0; k < fft_size; ++k) X[k] *= std::exp(-s[k].real());
  }
  X[0] = 0.0;
  const auto y = dft(X, +1);
  std::vector<double> out(n);
  for (std::size_t i = 0; i < n; ++i) out[i] = y[i].real();
  double m = 0;
  for (std::size_t i = t; i < n - t; ++i) m += out[i];
  m /= static_cast<double>(n - 2 * t);
  double ss = 0;
  for (std::size_t i = t; i < n - t; ++i) ss += (out[i] - m) * (out[i] - m);
  const double rms = std::sqrt(ss / static_cast<double>(n - 2 * t));
  for (auto& v : out) v = (v - m) / rms;
  return out;
}

// Share of the (Hann-windowed) power within +-half_width bins of each frequency.
double line_share(const std::vector<float>& y, const std::vector<double>& freqs, std::size_t half_width) {
  Spectrum spec(y.size(), WindowType::kHann);
  std::vector<float> p(spec.bins());
  EXPECT_EQ(spec.power(y, p), Status::kOk);
  double total = 0, lines = 0;
  for (float v : p) total += v;
  for (double f : freqs) {
    const auto k = static_cast<std::size_t>(std::llround(f * static_cast<double>(y.size())));
    for (std::size_t j = k - half_width; j <= k + half_width; ++j) lines += p[j];
  }
  return lines / total;
}

// Power of y in `bands` equal bands of (0, 1/2) (rectangular window, bin 0 left out).
std::vector<double> band_powers(const std::vector<float>& y, std::size_t bands) {
  RealFft fft(y.size());
  std::vector<std::complex<float>> Y(fft.bins());
  EXPECT_TRUE(fft.forward(y, Y));
  std::vector<double> out(bands, 0.0);
  const std::size_t per = (fft.bins() - 1) / bands;
  for (std::size_t b = 0; b < bands; ++b)
    for (std::size_t k = 1 + b * per; k < 1 + (b + 1) * per; ++k) out[b] += std::norm(std::complex<double>(Y[k]));
  return out;
}

TEST(CepstrumWhitening, MatchesTheTextbookConstruction) {
  // 200 samples into a 256-point frame: the zero padding and the take-back are exercised.
  auto x = testing::gaussian_noise(200, 1.0, 11);
  const auto train = testing::impulse_train_through_resonance(200, 37, 5, 0.31, 0.05, 3.0);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] += static_cast<float>(train[i] + 2.0 * std::cos(0.2 * static_cast<double>(i))) + 5.0f;
  for (std::size_t lifter : {std::size_t{0}, std::size_t{10}}) {
    for (double taper : {0.0, 1.0 / 32.0, 0.25}) {
      CepstrumWhiteningParams p;
      p.lifter = lifter;
      p.edge_taper = taper;
      CepstrumWhitening cpw(255, p);
      ASSERT_EQ(cpw.fft_size(), 256u);
      std::vector<float> y(x.size());
      ASSERT_EQ(cpw.apply(x, y), Status::kOk);
      const auto ref = naive_cpw(x, 256, p);
      for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(y[i], ref[i], 2e-4) << "lifter " << lifter << " taper " << taper << " i " << i;
    }
  }
}

// Impulses at times that slip by up to +-jitter of the period (a bearing's random slip), each ringing
// through a resonance at f_res. Without slip the train would be a set of discrete lines itself,
// and CPW would flatten it with the gear lines: the slip is what makes it survive (Borghesani et
// al., MSSP 2013 rely on the same).
std::vector<double> slipping_train(std::size_t n, double period, double jitter, double f_res, double damping, double amplitude,
                                   std::vector<std::size_t>& times) {
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> slip(-jitter, jitter);
  times.clear();
  std::vector<double> e(n, 0.0);
  for (double t = 100; t < static_cast<double>(n); t += period * (1 + slip(gen))) {
    times.push_back(static_cast<std::size_t>(t));
    e[times.back()] = amplitude;
  }
  std::vector<double> x(n);
  const double r = std::exp(-damping), w = 2 * kPi * f_res;
  double y1 = 0, y2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double y = e[i] + 2 * r * std::cos(w) * y1 - r * r * y2;
    y2 = y1;
    y1 = y;
    x[i] = y;
  }
  return x;
}

// Strong gear-like lines (not periodic in the window) over an IAS-like DC.
std::vector<float> lines_plus(const std::vector<double>& s, double noise_sigma, const std::vector<double>& freqs) {
  const double amps[] = {4.0, 2.5, 1.5};
  const auto noise = testing::gaussian_noise(s.size(), noise_sigma, 5);
  std::vector<float> x(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    double v = s[i] + noise[i] + 27.5;
    for (std::size_t j = 0; j < freqs.size(); ++j) v += amps[j] * std::cos(2 * kPi * freqs[j] * static_cast<double>(i) + static_cast<double>(j));
    x[i] = static_cast<float>(v);
  }
  return x;
}

TEST(CepstrumWhitening, RemovesStrongLinesAndBringsOutTheImpulses) {
  const std::size_t n = 65536;
  const std::vector<double> freqs{0.0123, 0.0456, 0.1011};
  std::vector<std::size_t> times;
  // Impulse peaks 0.3 against lines of 4, 2.5 and 1.5: the train holds ~0.1 % of the energy.
  const auto train = slipping_train(n, 397.0, 0.02, 0.3, 0.1, 0.3, times);
  const auto x = lines_plus(train, 0.02, freqs);
  CepstrumWhitening cpw(n);
  std::vector<float> y(n);
  ASSERT_EQ(cpw.apply(x, y), Status::kOk);

  const double share_in = line_share(x, freqs, 4);
  const double share_out = line_share(y, freqs, 4);
  EXPECT_GT(share_in, 0.99);
  EXPECT_LT(share_out, 0.005);  // 27 of 32,769 bins: ~0.1 % once every bin has the same weight
  const double k_in = kurtosis(x);
  const double k_out = kurtosis(y);
  EXPECT_LT(k_in, 3.0);   // 2.25 (lines)
  EXPECT_GT(k_out, 8.0);  // 12.7

  // Unit RMS, zero mean over the untapered stretch.
  const std::size_t t = n / 32;
  const Moments m = moments(std::span<const float>(y.data() + t, n - 2 * t));
  EXPECT_NEAR(m.mean, 0.0, 1e-5);
  EXPECT_NEAR(m.std_dev, 1.0, 1e-4);

  // The largest outputs sit on the impulses: every |y| above 5 (RMS 1) within 3 samples of one.
  std::size_t big = 0, on_train = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::fabs(y[i]) < 5.0f) continue;
    ++big;
    const auto it = std::lower_bound(times.begin(), times.end(), i > 3 ? i - 3 : 0);
    if (it != times.end() && *it <= i + 3) ++on_train;
  }
  EXPECT_GT(big, times.size() / 2);  // 197 for 165 impulses
  EXPECT_GT(static_cast<double>(on_train), 0.95 * static_cast<double>(big));
}

TEST(CepstrumWhitening, EdgeTaperKeepsTheFrameBoundaryQuiet) {
  // Lines that are not periodic in the window jump at the frame boundary; whitened, the jump is a
  // burst at both ends unless the edges are tapered.
  const std::size_t n = 65536;
  const auto x = lines_plus(std::vector<double>(n, 0.0), 0.02, {0.0123, 0.0456, 0.1011});
  auto edge_peak = [&](double taper) {
    CepstrumWhiteningParams p;
    p.edge_taper = taper;
    CepstrumWhitening cpw(n, p);
    std::vector<float> y(n);
    EXPECT_EQ(cpw.apply(x, y), Status::kOk);
    float peak = 0;
    for (std::size_t i = 0; i < 128; ++i) peak = std::max({peak, std::fabs(y[i]), std::fabs(y[n - 1 - i])});
    return std::pair{peak, kurtosis(y)};
  };
  const auto [bare_peak, bare_kurtosis] = edge_peak(0.0);
  const auto [tapered_peak, tapered_kurtosis] = edge_peak(1.0 / 32.0);
  EXPECT_GT(bare_peak, 15.0);      // 67
  EXPECT_GT(bare_kurtosis, 20.0);  // 480
  EXPECT_LT(tapered_peak, 5.0);    // 2.5
  EXPECT_NEAR(tapered_kurtosis, 3.0, 0.3);
}

TEST(CepstrumWhitening, WhiteNoiseStaysWhite) {
  const std::size_t n = 65536;
  const auto x = testing::gaussian_noise(n, 2.0, 21);
  CepstrumWhiteningParams bare;
  bare.edge_taper = 0.0;
  CepstrumWhitening cpw(n, bare);
  ASSERT_EQ(cpw.fft_size(), n);
  std::vector<float> y(n);
  ASSERT_EQ(cpw.apply(x, y), Status::kOk);
  EXPECT_NEAR(kurtosis(y), 3.0, 0.1);
  // Unpadded, no taper: every bin of the output has the same magnitude.
  RealFft fft(n);
  std::vector<std::complex<float>> Y(fft.bins());
  ASSERT_TRUE(fft.forward(y, Y));
  double lo = 1e300, hi = 0;
  for (std::size_t k = 1; k < n / 2; ++k) {
    lo = std::min(lo, static_cast<double>(std::abs(Y[k])));
    hi = std::max(hi, static_cast<double>(std::abs(Y[k])));
  }
  // |X| / (|X| + eps max|X|): the weakest of 32,768 Rayleigh-distributed bins sits ~1/600 of the
  // strongest, so the 1e-6 floor costs it ~0.1 %; float round-off another ~0.1 %.
  EXPECT_LT(hi / lo, 1.01);
  // Padded (60,000 samples in the 65,536 frame): flat band powers, kurtosis still Gaussian.
  const std::vector<float> xs(x.begin(), x.begin() + 60000);
  std::vector<float> ys(xs.size());
  ASSERT_EQ(cpw.apply(xs, ys), Status::kOk);
  EXPECT_NEAR(kurtosis(ys), 3.0, 0.1);
  const auto bp = band_powers(ys, 16);
  const auto [mn, mx] = std::minmax_element(bp.begin(), bp.end());
  EXPECT_LT(*mx / *mn, 1.15);
}

TEST(CepstrumWhitening, LifteredVariantFlattensTheResonanceButKeepsTheLine) {
  const std::size_t n = 65536;
  // Noise coloured by a sharp resonance at 0.2 plus a line at 0.0731.
  const auto white = testing::gaussian_noise(n, 1.0, 8);
  const double r = std::exp(-0.01), w = 2 * kPi * 0.2;
  std::vector<float> x(n);
  double y1 = 0, y2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double v = white[i] + 2 * r * std::cos(w) * y1 - r * r * y2;
    y2 = y1;
    y1 = v;
    x[i] = static_cast<float>(v + 20.0 * std::cos(2 * kPi * 0.0731 * static_cast<double>(i)));
  }
  auto spread = [](const std::vector<float>& s) {
    auto bp = band_powers(s, 16);
    bp.erase(bp.begin() + 2);  // the band holding the line (0.0625 .. 0.094)
    const auto [mn, mx] = std::minmax_element(bp.begin(), bp.end());
    return *mx / *mn;
  };
  CepstrumWhiteningParams lp;
  lp.lifter = 64;
  CepstrumWhitening liftered(n, lp);
  CepstrumWhitening full(n);
  std::vector<float> yl(n), yf(n);
  ASSERT_EQ(liftered.apply(x, yl), Status::kOk);
  ASSERT_EQ(full.apply(x, yf), Status::kOk);
  EXPECT_GT(spread(x), 100.0);
  EXPECT_LT(spread(yl), 2.0);
  EXPECT_LT(spread(yf), 1.2);
  EXPECT_GT(line_share(yl, {0.0731}, 4), 0.3);   // the line survives liftering ...
  EXPECT_LT(line_share(yf, {0.0731}, 4), 0.001);  // ... and not full CPW
}

TEST(CepstrumWhitening, InPlaceEqualsOutOfPlace) {
  auto x = testing::gaussian_noise(5000, 1.0, 3);
  CepstrumWhitening cpw(8192);
  std::vector<float> y(x.size());
  ASSERT_EQ(cpw.apply(x, y), Status::kOk);
  ASSERT_EQ(cpw.apply(x, x), Status::kOk);
  EXPECT_EQ(x, y);
}

TEST(CepstrumWhitening, BadInputGivesAStatus) {
  CepstrumWhitening cpw(1024);
  std::vector<float> out(2048);
  EXPECT_EQ(cpw.apply(std::vector<float>{}, out), Status::kEmpty);
  EXPECT_EQ(cpw.apply(std::vector<float>{1, 2, 3}, out), Status::kTooShort);
  EXPECT_EQ(cpw.apply(testing::gaussian_noise(1025, 1, 1), out), Status::kTooLong);
  auto nan = testing::gaussian_noise(1000, 1, 1);
  nan[500] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(cpw.apply(nan, out), Status::kNonFinite);
  nan[500] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(cpw.apply(nan, out), Status::kNonFinite);
  EXPECT_EQ(cpw.apply(std::vector<float>(1000, 27.5f), out), Status::kConstant);
  const auto ok = testing::gaussian_noise(1000, 1, 1);
  EXPECT_EQ(cpw.apply(ok, std::span<float>(out.data(), 999)), Status::kBadArgument);
  EXPECT_EQ(cpw.apply(ok, out), Status::kOk);

  EXPECT_THROW(CepstrumWhitening(3), std::invalid_argument);
  CepstrumWhiteningParams p;
  p.eps = 0.0;
  EXPECT_THROW(CepstrumWhitening(1024, p), std::invalid_argument);
  p.eps = 1.0;
  EXPECT_THROW(CepstrumWhitening(1024, p), std::invalid_argument);
  p.eps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(CepstrumWhitening(1024, p), std::invalid_argument);
  p = {};
  p.lifter = 512;  // fft_size / 2
  EXPECT_THROW(CepstrumWhitening(1024, p), std::invalid_argument);
  p.lifter = 511;
  EXPECT_NO_THROW(CepstrumWhitening(1024, p));
}

}  // namespace
}  // namespace torsion::dsp
