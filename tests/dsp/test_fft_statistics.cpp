// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <thread>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/statistics.hpp"
#include "dsp/status.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

// Oracle: direct DFT in long double.
std::vector<std::complex<double>> naive_dft(const std::vector<std::complex<double>>& x, int sign) {
  const std::size_t n = x.size();
  std::vector<std::complex<double>> out(n);
  for (std::size_t k = 0; k < n; ++k) {
    std::complex<long double> acc = 0;
    for (std::size_t t = 0; t < n; ++t) {
      const long double ang = sign * 2.0L * std::numbers::pi_v<long double> * static_cast<long double>((k * t) % n) /
                              static_cast<long double>(n);
      acc += std::complex<long double>(x[t].real(), x[t].imag()) * std::complex<long double>(std::cos(ang), std::sin(ang));
    }
    out[k] = {static_cast<double>(acc.real()), static_cast<double>(acc.imag())};
  }
  return out;
}

template <class T>
void check_real_fft(std::size_t n, double tol) {
  BasicRealFft<T> fft(n);
  const auto noise = testing::gaussian_noise(n, 1.0, 7);
  std::vector<T> x(noise.begin(), noise.end());
  std::vector<std::complex<T>> spec(fft.bins());
  ASSERT_TRUE(fft.forward(x, spec));
  std::vector<std::complex<double>> xc(x.begin(), x.end());
  const auto ref = naive_dft(xc, -1);
  for (std::size_t k = 0; k < fft.bins(); ++k) {
    EXPECT_NEAR(spec[k].real(), ref[k].real(), tol * std::sqrt(static_cast<double>(n))) << "n=" << n << " k=" << k;
    EXPECT_NEAR(spec[k].imag(), ref[k].imag(), tol * std::sqrt(static_cast<double>(n))) << "n=" << n << " k=" << k;
  }
  std::vector<T> back(n);
  ASSERT_TRUE(fft.inverse(spec, back));
  for (std::size_t i = 0; i < n; ++i) EXPECT_NEAR(back[i] / static_cast<T>(n), x[i], tol * 10) << i;
}

TEST(Fft, RealFloatMatchesDirectDft) {
  for (std::size_t n : {2u, 15u, 64u, 100u, 257u}) check_real_fft<float>(n, 2e-5);
}

TEST(Fft, RealDoubleMatchesDirectDft) {
  for (std::size_t n : {2u, 15u, 64u, 100u, 257u}) check_real_fft<double>(n, 1e-11);
}

TEST(Fft, ComplexMatchesDirectDftBothSignsAndInPlace) {
  const std::size_t n = 90;
  ComplexFft fft(n);
  const auto re = testing::gaussian_noise(n, 1.0, 1);
  const auto im = testing::gaussian_noise(n, 1.0, 2);
  std::vector<std::complex<float>> x(n);
  std::vector<std::complex<double>> xd(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = {re[i], im[i]};
    xd[i] = {re[i], im[i]};
  }
  for (int sign : {-1, +1}) {
    std::vector<std::complex<float>> out(n);
    ASSERT_TRUE(sign < 0 ? fft.forward(x, out) : fft.inverse(x, out));
    std::vector<std::complex<float>> inplace = x;
    ASSERT_TRUE(sign < 0 ? fft.forward(inplace, inplace) : fft.inverse(inplace, inplace));
    const auto ref = naive_dft(xd, sign);
    for (std::size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(std::abs(std::complex<double>(out[k]) - ref[k]), 0.0, 1e-4) << k;
      EXPECT_NEAR(std::abs(std::complex<double>(inplace[k]) - ref[k]), 0.0, 1e-4) << k;
    }
  }
}

TEST(Fft, MisalignedBuffersGiveTheSameResult) {
  const std::size_t n = 256;
  RealFft fft(n);
  const auto x0 = testing::gaussian_noise(n + 1, 1.0, 3);
  AlignedVector<float> aligned(x0.begin(), x0.begin() + static_cast<std::ptrdiff_t>(n));
  AlignedVector<std::complex<float>> a_out(fft.bins());
  ASSERT_TRUE(fft.forward(aligned, a_out));
  std::vector<float> shifted(n + 1);
  std::copy(aligned.begin(), aligned.end(), shifted.begin() + 1);  // offset by one float
  std::vector<std::complex<float>> b_out(fft.bins() + 1);
  ASSERT_TRUE(fft.forward(std::span<const float>(shifted.data() + 1, n),
                          std::span<std::complex<float>>(b_out.data(), fft.bins())));
  for (std::size_t k = 0; k < fft.bins(); ++k) EXPECT_EQ(a_out[k], b_out[k]) << k;
}

TEST(Fft, SharedPlanIsSafeAcrossThreadsWithAlignedBuffers) {
  const std::size_t n = 4096;
  const RealFft fft(n);
  const auto x0 = testing::gaussian_noise(n, 1.0, 4);
  AlignedVector<float> x(x0.begin(), x0.end());
  AlignedVector<std::complex<float>> ref(fft.bins());
  ASSERT_TRUE(fft.forward(x, ref));
  std::vector<int> mismatches(4, 0);
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&, t] {
      AlignedVector<std::complex<float>> out(fft.bins());
      for (int rep = 0; rep < 50; ++rep) {
        fft.forward(x, out);
        if (!std::equal(out.begin(), out.end(), ref.begin())) ++mismatches[static_cast<std::size_t>(t)];
      }
    });
  }
  for (auto& th : threads) th.join();
  for (int m : mismatches) EXPECT_EQ(m, 0);
}

TEST(Fft, WrongSizesAreRefusedAndSetUpThrows) {
  RealFft fft(64);
  std::vector<float> x(63);
  std::vector<std::complex<float>> out(33);
  EXPECT_FALSE(fft.forward(x, out));
  std::vector<float> x64(64);
  std::vector<std::complex<float>> small(32);
  EXPECT_FALSE(fft.forward(x64, small));
  EXPECT_THROW(RealFft(1), std::invalid_argument);
  EXPECT_THROW(ComplexFft(0), std::invalid_argument);
  EXPECT_THROW(import_fft_wisdom("/nonexistent/torsion-wisdom"), std::runtime_error);
}

TEST(Fft, GoodSizeIsSmoothAndMinimal) {
  const auto smooth = [](std::size_t v) {
    for (std::size_t p : {2u, 3u, 5u, 7u}) {
      while (v % p == 0) v /= p;
    }
    return v == 1;
  };
  for (std::size_t n = 1; n < 3000; ++n) {
    const std::size_t g = good_fft_size(n);
    ASSERT_GE(g, n);
    ASSERT_TRUE(smooth(g)) << g;
    for (std::size_t v = n; v < g; ++v) ASSERT_FALSE(smooth(v)) << n << " -> " << g << " skipped " << v;
  }
  EXPECT_EQ(good_fft_size(65536 + 29), 65610u);
}

// ---------------------------------------------------------------------------------------------
TEST(Statistics, MatchBruteForce) {
  auto x = testing::gaussian_noise(10001, 2.0, 11);
  for (std::size_t i = 0; i < x.size(); i += 97) x[i] += 9.0f;  // skew and heavy tail
  for (auto& v : x) v += 27.5f;                                   // an IAS-like DC
  long double s = 0;
  for (float v : x) s += v;
  const long double mu = s / x.size();
  long double m2 = 0, m3 = 0, m4 = 0, sq = 0, peak = 0;
  for (float v : x) {
    const long double d = v - mu;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
    sq += static_cast<long double>(v) * v;
    peak = std::max(peak, std::fabs(d));
  }
  const long double n = x.size();
  m2 /= n;
  m3 /= n;
  m4 /= n;
  const Moments m = moments(x);
  ASSERT_EQ(m.status, Status::kOk);
  EXPECT_NEAR(m.mean, static_cast<double>(mu), 1e-12);
  EXPECT_NEAR(m.rms, static_cast<double>(std::sqrt(sq / n)), 1e-12);
  EXPECT_NEAR(m.std_dev, static_cast<double>(std::sqrt(m2)), 1e-12);
  EXPECT_NEAR(m.kurtosis, static_cast<double>(m4 / (m2 * m2)), 1e-9);
  EXPECT_NEAR(m.skewness, static_cast<double>(m3 / (m2 * std::sqrt(m2))), 1e-9);
  EXPECT_NEAR(m.crest_factor, static_cast<double>(peak / std::sqrt(m2)), 1e-9);
  EXPECT_DOUBLE_EQ(kurtosis(x), m.kurtosis);
  EXPECT_DOUBLE_EQ(crest_factor(x), m.crest_factor);
  EXPECT_DOUBLE_EQ(rms(x), m.rms);
  EXPECT_DOUBLE_EQ(mean(x), m.mean);
}

TEST(Statistics, GaussianKurtosisIsThreeAndSineIsOnePointFive) {
  const auto x = testing::gaussian_noise(200000, 1.0, 5);
  EXPECT_NEAR(kurtosis(x), 3.0, 0.05);
  std::vector<double> s(100000);
  for (std::size_t i = 0; i < s.size(); ++i) s[i] = std::sin(2 * std::numbers::pi * 0.01 * static_cast<double>(i));
  EXPECT_NEAR(kurtosis(s), 1.5, 1e-3);
  EXPECT_NEAR(crest_factor(s), std::sqrt(2.0), 1e-3);
}

TEST(Statistics, BadInputIsFlaggedNotUndefined) {
  std::vector<float> empty;
  EXPECT_EQ(moments(empty).status, Status::kEmpty);
  EXPECT_TRUE(std::isnan(kurtosis(empty)));
  std::vector<float> constant(100, 3.0f);
  const Moments c = moments(constant);
  EXPECT_EQ(c.status, Status::kConstant);
  EXPECT_DOUBLE_EQ(c.mean, 3.0);
  EXPECT_TRUE(std::isnan(c.kurtosis));
  std::vector<float> nan(100, 1.0f);
  nan[50] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(moments(nan).status, Status::kNonFinite);
  std::vector<float> inf(100, 1.0f);
  inf[3] = std::numeric_limits<float>::infinity();
  EXPECT_EQ(moments(inf).status, Status::kNonFinite);
  EXPECT_EQ(check_signal(nan), Status::kNonFinite);
  EXPECT_EQ(check_signal(constant), Status::kConstant);
  EXPECT_EQ(check_signal(empty), Status::kEmpty);
  EXPECT_EQ(check_signal(std::vector<float>{1, 2}, 3), Status::kTooShort);
  EXPECT_STREQ(to_string(Status::kTooShort), "too_short");
}

}  // namespace
}  // namespace torsion::dsp
