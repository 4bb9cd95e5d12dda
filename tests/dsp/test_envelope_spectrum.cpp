// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "dsp/envelope.hpp"
#include "dsp/spectrum.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::dft;

// Oracle: the textbook analytic signal (Marple 1999): DFT, one-sided weights, band mask, IDFT.
std::vector<std::complex<double>> naive_analytic(const std::vector<float>& x, Band band) {
  const std::size_t n = x.size();
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(n);
  std::vector<std::complex<double>> xc(n);
  for (std::size_t i = 0; i < n; ++i) xc[i] = x[i] - mu;
  auto X = dft(xc, -1);
  for (std::size_t k = 0; k < n; ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(n);
    double w = 0.0;
    if (k == 0 || (n % 2 == 0 && k == n / 2)) w = 1.0;
    else if (k < (n + 1) / 2) w = 2.0;
    if (f < band.low - 1e-12 || f > band.high + 1e-12) w = 0.0;
    X[k] *= w;
  }
  auto z = dft(X, +1);
  for (auto& v : z) v /= static_cast<double>(n);
  return z;
}

TEST(Envelope, AnalyticSignalMatchesTextbookDft) {
  for (std::size_t n : {200u, 201u}) {
    auto x = testing::gaussian_noise(n, 1.0, 3);
    for (auto& v : x) v += 5.0f;
    Envelope env(n);
    for (Band band : {kFullBand, Band{0.1, 0.3}}) {
      std::vector<std::complex<float>> z(n);
      ASSERT_EQ(env.analytic(x, z, band), Status::kOk);
      const auto ref = naive_analytic(x, band);
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_NEAR(z[i].real(), ref[i].real(), 1e-5) << n << " " << i;
        ASSERT_NEAR(z[i].imag(), ref[i].imag(), 1e-5) << n << " " << i;
      }
      if (band.low == 0.0) {
        // Full band: the real part gives back the mean-removed signal.
        double mu = 0;
        for (float v : x) mu += v;
        mu /= static_cast<double>(n);
        for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(z[i].real(), x[i] - mu, 1e-5);
      }
    }
  }
}

TEST(Envelope, AmSignalEnvelopeRecoversTheModulation) {
  const std::size_t n = 65536;
  const double fc = 13107.0 / 65536.0, fm = 328.0 / 65536.0, m = 0.5;  // on bin centres
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i);
    x[i] = static_cast<float>((1.0 + m * std::cos(2 * kPi * fm * t)) * std::cos(2 * kPi * fc * t) +
                              3.0 * std::cos(2 * kPi * 3277.0 / 65536.0 * t));  // an interfering line outside the band
  }
  Envelope env(n);
  std::vector<float> e(n);
  ASSERT_EQ(env.envelope(x, e, Band{0.15, 0.25}), Status::kOk);
  for (std::size_t i = 200; i < n - 200; ++i) {
    ASSERT_NEAR(e[i], 1.0 + m * std::cos(2 * kPi * fm * static_cast<double>(i)), 2e-3) << i;
  }
  // Squared envelope (1 + m cos)^2 = 1 + m^2/2 + 2m cos + (m^2/2) cos 2: lines of 2m and m^2/2.
  std::vector<float> ses(env.bins());
  std::vector<float> sq(n);
  ASSERT_EQ(env.squared_envelope_spectrum(x, ses, Band{0.15, 0.25}, sq), Status::kOk);
  EXPECT_NEAR(ses[328], 2 * m, 5e-3);
  EXPECT_NEAR(ses[656], m * m / 2, 5e-3);
  EXPECT_LT(ses[1000], 1e-3);
  EXPECT_NEAR(sq[1000], e[1000] * e[1000], 1e-4);
  // Squared envelope agrees with the envelope.
  std::vector<float> sq2(n);
  ASSERT_EQ(env.squared_envelope(x, sq2, Band{0.15, 0.25}), Status::kOk);
  for (std::size_t i = 0; i < n; i += 101) ASSERT_NEAR(sq2[i], e[i] * e[i], 1e-4);
}

TEST(Envelope, ShorterInputIsZeroPadded) {
  Envelope env(4096);
  const std::size_t n = 3000;
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(2.0 * std::cos(2 * kPi * 0.25 * static_cast<double>(i)));
  std::vector<float> e(n);
  ASSERT_EQ(env.envelope(x, e), Status::kOk);
  for (std::size_t i = 300; i < n - 300; ++i) ASSERT_NEAR(e[i], 2.0, 0.02) << i;
}

TEST(Envelope, BadInputGivesAStatus) {
  Envelope env(256);
  std::vector<float> out(512);
  EXPECT_EQ(env.envelope(std::vector<float>{}, out), Status::kEmpty);
  EXPECT_EQ(env.envelope(std::vector<float>(100, 1.0f), out), Status::kConstant);
  auto nan = testing::gaussian_noise(100, 1, 1);
  nan[5] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(env.envelope(nan, out), Status::kNonFinite);
  EXPECT_EQ(env.envelope(testing::gaussian_noise(3, 1, 1), out), Status::kTooShort);
  EXPECT_EQ(env.envelope(testing::gaussian_noise(257, 1, 1), out), Status::kTooLong);
  const auto ok = testing::gaussian_noise(200, 1, 1);
  EXPECT_EQ(env.envelope(ok, out, Band{0.3, 0.2}), Status::kBadArgument);
  EXPECT_EQ(env.envelope(ok, out, Band{0.1, 0.6}), Status::kBadArgument);
  EXPECT_EQ(env.envelope(ok, std::span<float>(out.data(), 10)), Status::kBadArgument);
  std::vector<float> small(10);
  EXPECT_EQ(env.squared_envelope_spectrum(ok, small), Status::kBadArgument);
  EXPECT_THROW(Envelope(3), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
TEST(Spectrum, AmplitudeMatchesDirectDftOfTheTaperedWindow) {
  const std::size_t n = 300;
  auto x = testing::gaussian_noise(n, 1.0, 4);
  for (WindowType w : {WindowType::kRectangular, WindowType::kHann, WindowType::kHamming, WindowType::kBlackmanHarris,
                       WindowType::kFlatTop}) {
    Spectrum s(n, w);
    std::vector<float> amp(s.bins()), pw(s.bins());
    ASSERT_EQ(s.amplitude(x, amp), Status::kOk);
    ASSERT_EQ(s.power(x, pw), Status::kOk);
    std::vector<float> win(n);
    make_window(w, win);
    double mu = 0, wsum = 0;
    for (float v : x) mu += v;
    mu /= static_cast<double>(n);
    for (float v : win) wsum += v;
    std::vector<std::complex<double>> xc(n);
    for (std::size_t i = 0; i < n; ++i) xc[i] = (x[i] - mu) * win[i];
    const auto X = dft(xc, -1);
    for (std::size_t k = 1; k + 1 < s.bins(); ++k) {
      ASSERT_NEAR(amp[k], 2 * std::abs(X[k]) / wsum, 1e-5) << k;
      ASSERT_NEAR(pw[k], 2 * std::norm(X[k]) / (wsum * wsum), 1e-5) << k;
    }
  }
  // Hann, symmetric: the textbook formula.
  std::vector<float> hann(11);
  make_window(WindowType::kHann, hann);
  for (std::size_t i = 0; i < 11; ++i) EXPECT_NEAR(hann[i], 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / 10.0), 1e-7);
}

TEST(Spectrum, SinusoidReadsItsAmplitudeAndOrdersMapToBins) {
  const std::size_t n = 4096;
  const double spr = 512.0;  // samples per revolution: order k*512/4096 = k/8
  const double order = 39.0;  // on bin 39 * 4096 / 512 = 312
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<float>(27.5 + 0.2 * std::cos(2 * kPi * order / spr * static_cast<double>(i)));
  }
  Spectrum hann(n, WindowType::kHann);
  std::vector<float> amp(hann.bins()), pw(hann.bins());
  ASSERT_EQ(hann.amplitude(x, amp), Status::kOk);
  ASSERT_EQ(hann.power(x, pw), Status::kOk);
  const std::size_t k = order_bin(order, n, spr);
  EXPECT_EQ(k, 312u);
  EXPECT_NEAR(bin_order(k, n, spr), order, 1e-12);
  EXPECT_NEAR(amp[k], 0.2, 1e-4);
  EXPECT_NEAR(pw[k], 0.02, 1e-5);
  EXPECT_LT(amp[0], 1e-4);  // mean removed
  // Flat top reads an off-bin line within 0.1 %.
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(std::cos(2 * kPi * 312.37 / 4096.0 * static_cast<double>(i)));
  Spectrum flat(n, WindowType::kFlatTop);
  ASSERT_EQ(flat.amplitude(x, amp), Status::kOk);
  EXPECT_NEAR(*std::max_element(amp.begin(), amp.end()), 1.0, 1e-3);
}

TEST(Spectrum, BadInputGivesAStatus) {
  Spectrum s(128);
  std::vector<float> out(65);
  EXPECT_EQ(s.amplitude(std::vector<float>{}, out), Status::kEmpty);
  EXPECT_EQ(s.amplitude(std::vector<float>(100, 1.0f), out), Status::kConstant);
  EXPECT_EQ(s.amplitude(testing::gaussian_noise(129, 1, 1), out), Status::kTooLong);
  auto nan = testing::gaussian_noise(100, 1, 1);
  nan[0] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(s.power(nan, out), Status::kNonFinite);
  EXPECT_EQ(s.power(testing::gaussian_noise(100, 1, 1), std::span<float>(out.data(), 64)), Status::kBadArgument);
  Spectrum keep_dc(128, WindowType::kRectangular, false);
  ASSERT_EQ(keep_dc.amplitude(std::vector<float>(128, 2.0f), out), Status::kOk);
  EXPECT_NEAR(out[0], 2.0, 1e-6);
  EXPECT_THROW(Spectrum(2), std::invalid_argument);
}

}  // namespace
}  // namespace torsion::dsp
