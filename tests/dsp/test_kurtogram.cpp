// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/kurtogram.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

constexpr double kPi = std::numbers::pi;

std::vector<std::complex<double>> dft(const std::vector<std::complex<double>>& x, int sign) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<double> acc = 0;
    for (std::size_t t = 0; t < n; ++t) acc += x[t] * std::polar(1.0, sign * 2 * kPi * static_cast<double>((k * t) % n) / static_cast<double>(n));
    out[k] = acc;
  }
  return out;
}

double naive_sk(const std::vector<std::complex<double>>& c) {
  double m2 = 0, m4 = 0;
  for (const auto& v : c) {
    m2 += std::norm(v);
    m4 += std::norm(v) * std::norm(v);
  }
  m2 /= static_cast<double>(c.size());
  m4 /= static_cast<double>(c.size());
  return m4 / (m2 * m2) - 2.0;
}

std::vector<std::complex<double>> naive_spectrum(const std::vector<float>& x) {
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(x.size());
  std::vector<std::complex<double>> xc(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) xc[i] = x[i] - mu;
  return dft(xc, -1);
}

// Impulses through a resonance at f_res, buried in white noise.
std::vector<float> impulsive_band(std::size_t n, double f_res, std::uint32_t seed, double noise = 0.5) {
  const auto s = testing::impulse_train_through_resonance(n, 811, 30, f_res, 0.02, 1.0);
  const auto e = testing::gaussian_noise(n, noise, seed);
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(s[i]) + e[i];
  return x;
}

TEST(Kurtogram, EveryBandMatchesANaiveDecimatedEnvelope) {
  const std::size_t n = 512;
  const int levels = 3;
  const auto x = impulsive_band(n, 0.3, 1);
  Kurtogram kg(n, levels, 0.0);  // no edge taper: the oracle is the bare definition
  const BandChoice best = kg.compute(x, KurtogramParams{levels, 0.0, 0.5});
  ASSERT_EQ(best.status, Status::kOk);
  ASSERT_EQ(kg.rows(), 2 * levels);
  const auto X = naive_spectrum(x);
  const double expect_levels[] = {0, 1, 1.5849625, 2, 2.5849625, 3};
  double max_sk = -1e9;
  for (int r = 0; r < kg.rows(); ++r) {
    EXPECT_NEAR(kg.row_level(r), expect_levels[r], 1e-6);
    const auto sk = kg.row_sk(r);
    const std::size_t bands = sk.size();
    EXPECT_NEAR(std::pow(2.0, kg.row_level(r)), static_cast<double>(bands), 1e-6);
    std::size_t widest = 0;
    std::vector<std::size_t> edges(bands + 1);
    for (std::size_t b = 0; b <= bands; ++b) edges[b] = static_cast<std::size_t>(std::llround(static_cast<double>(b) * (n / 2) / static_cast<double>(bands)));
    for (std::size_t b = 0; b < bands; ++b) widest = std::max(widest, edges[b + 1] - edges[b]);
    const std::size_t m = good_fft_size(widest);
    for (std::size_t b = 0; b < bands; ++b) {
      std::vector<std::complex<double>> band(m, 0.0);
      for (std::size_t k = edges[b]; k < edges[b + 1]; ++k) band[k - edges[b]] = X[k];
      const double ref = naive_sk(dft(band, +1));
      EXPECT_NEAR(sk[b], ref, 1e-4 * (1 + std::fabs(ref))) << "row " << r << " band " << b;
      max_sk = std::max(max_sk, ref);
    }
  }
  EXPECT_NEAR(best.spectral_kurtosis, max_sk, 1e-4 * (1 + max_sk));
}

TEST(Kurtogram, FixedBandMatchesANaiveFullLengthEnvelope) {
  const std::size_t n = 400;
  const auto x = impulsive_band(n, 0.2, 2);
  Kurtogram kg(n, 2, 0.0);
  const Band band{0.15, 0.27};
  const BandChoice r = kg.band_kurtosis(x, band);
  ASSERT_EQ(r.status, Status::kOk);
  auto X = naive_spectrum(x);
  for (std::size_t k = 0; k < n; ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(n);
    if (f < band.low - 1e-12 || f > band.high + 1e-12) X[k] = 0.0;
  }
  const double ref = naive_sk(dft(X, +1));
  EXPECT_NEAR(r.spectral_kurtosis, ref, 1e-4 * (1 + std::fabs(ref)));
  EXPECT_DOUBLE_EQ(r.centre, 0.21);
  EXPECT_NEAR(r.bandwidth, 0.12, 1e-12);
}

TEST(Kurtogram, PicksTheBandWhereTheImpulsesWere) {
  const std::size_t n = 65536;
  for (double f_res : {0.07, 0.21, 0.38}) {
    // A strong low-frequency line (a gear line) must not attract the choice.
    auto x = impulsive_band(n, f_res, 3);
    for (std::size_t i = 0; i < n; ++i) x[i] += static_cast<float>(3.0 * std::cos(2 * kPi * 0.011 * static_cast<double>(i)));
    Kurtogram kg(n, 7);
    const BandChoice b = kg.compute(x);
    ASSERT_EQ(b.status, Status::kOk);
    EXPECT_LE(b.band.low, f_res) << f_res;
    EXPECT_GE(b.band.high, f_res) << f_res;
    EXPECT_GT(b.spectral_kurtosis, 1.0);
    EXPECT_GT(b.level, 0.5);  // narrower than the whole band
    // The fixed band around the resonance is impulsive; a band elsewhere is not.
    EXPECT_GT(kg.band_kurtosis(x, b.band).spectral_kurtosis, 1.0);
    const double off = f_res > 0.25 ? 0.1 : 0.45;
    EXPECT_LT(std::fabs(kg.band_kurtosis(x, Band{off - 0.02, off + 0.02}).spectral_kurtosis), 0.2) << f_res;
  }
}

TEST(Kurtogram, GaussianNoiseHasNearZeroSkAndLimitsAreHonoured) {
  const std::size_t n = 65536;
  const auto x = testing::gaussian_noise(n, 1.0, 9);
  Kurtogram kg(n, 7);
  const BandChoice b = kg.compute(x);
  ASSERT_EQ(b.status, Status::kOk);
  EXPECT_NEAR(kg.row_sk(0)[0], 0.0, 0.05);
  EXPECT_LT(b.spectral_kurtosis, 0.5);
  // Restrict the search: the answer stays inside the limits.
  const auto y = impulsive_band(n, 0.38, 4);
  KurtogramParams p;
  p.min_low = 0.0;
  p.max_high = 0.25;
  const BandChoice limited = kg.compute(y, p);
  ASSERT_EQ(limited.status, Status::kOk);
  EXPECT_LE(limited.band.high, 0.25 + 1e-12);
  p.max_level = 3;
  const BandChoice shallow = kg.compute(y, p);
  EXPECT_LE(shallow.level, 3.0);
}

TEST(Kurtogram, BadInputGivesAStatus) {
  Kurtogram kg(1024, 4);
  EXPECT_EQ(kg.compute(std::vector<float>{}).status, Status::kEmpty);
  EXPECT_EQ(kg.compute(std::vector<float>(1000, 1.0f)).status, Status::kConstant);
  auto nan = testing::gaussian_noise(1000, 1, 1);
  nan[999] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(kg.compute(nan).status, Status::kNonFinite);
  EXPECT_EQ(kg.compute(testing::gaussian_noise(10, 1, 1)).status, Status::kTooShort);
  EXPECT_EQ(kg.compute(testing::gaussian_noise(1025, 1, 1)).status, Status::kTooLong);
  const auto ok = testing::gaussian_noise(1000, 1, 1);
  EXPECT_EQ(kg.compute(ok, KurtogramParams{5, 0.0, 0.5}).status, Status::kBadArgument);  // above built max
  EXPECT_EQ(kg.compute(ok, KurtogramParams{4, 0.3, 0.2}).status, Status::kBadArgument);
  EXPECT_EQ(kg.compute(ok, KurtogramParams{0, 0.1, 0.5}).status, Status::kBadArgument);  // no band fits
  EXPECT_EQ(kg.band_kurtosis(ok, Band{0.2, 0.1}).status, Status::kBadArgument);
  EXPECT_EQ(kg.band_kurtosis(ok, Band{0.2, 0.2001}).status, Status::kBadArgument);  // under one bin
  EXPECT_THROW(Kurtogram(64, 4), std::invalid_argument);
  EXPECT_THROW(Kurtogram(1 << 20, 13), std::invalid_argument);
  EXPECT_TRUE(kg.row_sk(99).empty());
}

}  // namespace
}  // namespace torsion::dsp
