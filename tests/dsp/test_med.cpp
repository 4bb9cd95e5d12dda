// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "dsp/med.hpp"
#include "dsp/statistics.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

std::vector<double> solve(std::vector<std::vector<double>> m, std::vector<double> b) {
  const std::size_t n = b.size();
  for (std::size_t c = 0; c < n; ++c) {
    std::size_t piv = c;
    for (std::size_t i = c + 1; i < n; ++i) {
      if (std::fabs(m[i][c]) > std::fabs(m[piv][c])) piv = i;
    }
    std::swap(m[c], m[piv]);
    std::swap(b[c], b[piv]);
    for (std::size_t i = c + 1; i < n; ++i) {
      const double f = m[i][c] / m[c][c];
      for (std::size_t j = c; j < n; ++j) m[i][j] -= f * m[c][j];
      b[i] -= f * b[c];
    }
  }
  std::vector<double> x(n);
  for (std::size_t i = n; i-- > 0;) {
    double s = b[i];
    for (std::size_t j = i + 1; j < n; ++j) s -= m[i][j] * x[j];
    x[i] = s / m[i][i];
  }
  return x;
}

// Oracle: Endo & Randall's iteration written out in double with explicit sums and a dense solve.
// Returns the taps in convolution form (y = h * x).
std::vector<double> naive_med(const std::vector<float>& xf, std::size_t L, int iterations) {
  double mu = 0;
  for (float v : xf) mu += v;
  mu /= static_cast<double>(xf.size());
  std::vector<double> x(xf.size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = xf[i] - mu;
  const std::size_t M = x.size() - L + 1;
  std::vector<std::vector<double>> R(L, std::vector<double>(L, 0.0));
  for (std::size_t j = 0; j < L; ++j) {
    for (std::size_t k = 0; k < L; ++k) {
      for (std::size_t i = 0; i < M; ++i) R[j][k] += x[i + j] * x[i + k];
    }
  }
  std::vector<double> g(L, 0.0);
  g[L / 2] = 1.0;
  std::vector<double> y(M);
  for (int it = 0; it < iterations; ++it) {
    for (std::size_t i = 0; i < M; ++i) {
      double s = 0;
      for (std::size_t j = 0; j < L; ++j) s += g[j] * x[i + j];
      y[i] = s;
    }
    std::vector<double> b(L, 0.0);
    for (std::size_t j = 0; j < L; ++j) {
      for (std::size_t i = 0; i < M; ++i) b[j] += y[i] * y[i] * y[i] * x[i + j];
    }
    g = solve(R, b);
    double nrm = 0;
    for (double v : g) nrm += v * v;
    nrm = std::sqrt(nrm);
    for (double& v : g) v /= nrm;
  }
  return std::vector<double>(g.rbegin(), g.rend());
}

// Impulse train through a resonance, plus noise: what MED should undo.
std::vector<float> faulty(std::size_t n, std::uint32_t seed, std::size_t period = 397, double noise = 0.05) {
  const auto s = testing::impulse_train_through_resonance(n, period, 50, 0.23, 0.03);
  const auto e = testing::gaussian_noise(n, noise, seed);
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(s[i]) + e[i];
  return x;
}

TEST(Med, DirectAndFftMatchTheNaiveIteration) {
  const auto x = faulty(3000, 1);
  const std::size_t L = 16;
  const int iters = 8;
  const auto ref = naive_med(x, L, iters);
  for (MedCorrelation mode : {MedCorrelation::kDirect, MedCorrelation::kFft}) {
    Med med(4096, 32);
    MedParams p;
    p.filter_length = static_cast<int>(L);
    p.max_iterations = iters;
    p.tolerance = 0.0;  // run every iteration
    p.correlation = mode;
    const MedResult r = med.design(x, p);
    ASSERT_EQ(r.status, Status::kOk);
    EXPECT_EQ(r.iterations, iters);
    EXPECT_FALSE(r.converged);
    const auto h = med.filter();
    ASSERT_EQ(h.size(), L);
    for (std::size_t j = 0; j < L; ++j) EXPECT_NEAR(h[j], ref[j], 2e-4) << "mode " << static_cast<int>(mode) << " tap " << j;
  }
}

TEST(Med, RecoversAnImpulseTrainThroughAResonance) {
  const std::size_t n = 65536;
  const std::size_t period = 397;
  const auto x = faulty(n, 2, period, 0.2);
  Med med(n, 30);
  MedParams p;  // 30 taps, 30 iterations
  std::vector<float> y(n);
  const MedResult r = med.design(x, p, y);
  ASSERT_EQ(r.status, Status::kOk);
  const std::size_t count = n - 30 + 1;
  EXPECT_NEAR(r.kurtosis_in, kurtosis(x), 1e-9);
  EXPECT_NEAR(r.kurtosis_out, kurtosis(std::span<const float>(y.data(), count)), 1e-6);
  EXPECT_GT(r.kurtosis_out, 3.0 * r.kurtosis_in) << "in " << r.kurtosis_in << " out " << r.kurtosis_out;
  // Impulses located: the largest output samples fall on one residue modulo the period (within
  // the +-2-sample side lobes of the deconvolved wavelet).
  std::vector<std::size_t> idx(count);
  std::iota(idx.begin(), idx.end(), 0);
  const std::size_t top = count / period - 2;
  std::partial_sort(idx.begin(), idx.begin() + static_cast<std::ptrdiff_t>(top), idx.end(),
                    [&](std::size_t a, std::size_t b) { return std::fabs(y[a]) > std::fabs(y[b]); });
  const std::size_t residue = idx[0] % period;
  std::size_t on_train = 0;
  for (std::size_t t = 0; t < top; ++t) {
    const long d = static_cast<long>(idx[t] % period) - static_cast<long>(residue);
    if (std::abs(d) <= 3 || std::abs(d) >= static_cast<long>(period) - 3) ++on_train;
  }
  EXPECT_GE(on_train, top * 95 / 100) << on_train << " of " << top;
  // The impulses were put at 50 + k*period: the output delay is within the filter length.
  const long delay = static_cast<long>(50 % period) - static_cast<long>(residue);
  EXPECT_LE(std::abs(delay), 30);
}

TEST(Med, IsDeterministicAndApplyReproducesTheDesignOutput) {
  const std::size_t n = 20000;
  const auto x = faulty(n, 3);
  Med a(n, 30), b(n, 30);
  std::vector<float> ya(n), yb(n), yc(n);
  ASSERT_EQ(a.design(x, MedParams{}, ya).status, Status::kOk);
  ASSERT_EQ(b.design(x, MedParams{}, yb).status, Status::kOk);
  ASSERT_TRUE(std::equal(a.filter().begin(), a.filter().end(), b.filter().begin()));
  std::size_t written = 0;
  ASSERT_EQ(a.apply(x, yc, written), Status::kOk);
  ASSERT_EQ(written, n - 29);
  for (std::size_t i = 0; i < written; ++i) ASSERT_NEAR(yc[i], ya[i], 1e-4f * (1.0f + std::fabs(ya[i]))) << i;
  // A held filter carries over: set it on a fresh object.
  Med c(n, 30);
  ASSERT_EQ(c.set_filter(a.filter()), Status::kOk);
  ASSERT_EQ(c.apply(x, yb, written), Status::kOk);
  for (std::size_t i = 0; i < written; ++i) ASSERT_EQ(yb[i], yc[i]) << i;
}

TEST(Med, ConvergesOnAStrongTrain) {
  const auto x = faulty(30000, 4, 397, 0.01);
  Med med(30000, 30);
  MedParams p;
  p.max_iterations = 200;
  p.tolerance = 1e-6;
  const MedResult r = med.design(x, p);
  ASSERT_EQ(r.status, Status::kOk);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(r.iterations, 200);
}

TEST(Med, BadInputGivesAStatusNeverUb) {
  Med med(1000, 30);
  std::vector<float> y(1000);
  std::size_t written = 0;
  EXPECT_EQ(med.apply(testing::gaussian_noise(100, 1, 1), y, written), Status::kNotFitted);
  EXPECT_FALSE(med.designed());
  EXPECT_EQ(med.design(std::vector<float>{}, MedParams{}).status, Status::kEmpty);
  EXPECT_EQ(med.design(std::vector<float>(500, 2.0f), MedParams{}).status, Status::kConstant);
  auto nan = testing::gaussian_noise(500, 1, 1);
  nan[10] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(med.design(nan, MedParams{}).status, Status::kNonFinite);
  EXPECT_EQ(med.design(testing::gaussian_noise(59, 1, 1), MedParams{}).status, Status::kTooShort);
  EXPECT_EQ(med.design(testing::gaussian_noise(1001, 1, 1), MedParams{}).status, Status::kTooLong);
  MedParams bad;
  bad.filter_length = 31;  // above the built maximum
  EXPECT_EQ(med.design(testing::gaussian_noise(500, 1, 1), bad).status, Status::kBadArgument);
  bad.filter_length = 1;
  EXPECT_THROW(validate(bad), std::invalid_argument);
  bad = MedParams{};
  bad.tolerance = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(validate(bad), std::invalid_argument);
  EXPECT_EQ(med.design(testing::gaussian_noise(500, 1, 1), bad).status, Status::kBadArgument);
  EXPECT_EQ(med.design(testing::gaussian_noise(500, 1, 1), MedParams{}, std::span<float>(y.data(), 10)).status,
            Status::kBadArgument);
  EXPECT_FALSE(med.designed());  // failures leave no filter behind
  EXPECT_EQ(med.set_filter(std::vector<float>{1.0f}), Status::kBadArgument);
  EXPECT_THROW(Med(10, 30), std::invalid_argument);
  EXPECT_THROW(Med(1000, 1), std::invalid_argument);
}

}  // namespace
}  // namespace torsion::dsp
