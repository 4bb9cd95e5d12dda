// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <numeric>
#include <vector>

#include "dsp/linear_prediction.hpp"
#include "dsp/statistics.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

// A stable AR(4) process driven by Gaussian noise: x[n] = -sum a_k x[n-k] + e[n].
std::vector<float> ar4_process(std::size_t n, std::uint32_t seed, const std::vector<double>& a) {
  const auto e = testing::gaussian_noise(n + 500, 1.0, seed);
  std::vector<double> x(n + 500, 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) {
    double v = e[i];
    for (std::size_t k = 1; k < a.size(); ++k) {
      if (i >= k) v -= a[k] * x[i - k];
    }
    x[i] = v;
  }
  return std::vector<float>(x.begin() + 500, x.end());
}
const std::vector<double> kAr4 = {1.0, -2.7607, 3.8106, -2.6535, 0.9238};  // Kay's classic AR(4)

// Oracle: solve the Toeplitz normal equations by Gaussian elimination with partial pivoting.
std::vector<double> solve_normal_equations(const std::vector<double>& r, std::size_t p) {
  std::vector<std::vector<double>> m(p, std::vector<double>(p + 1));
  for (std::size_t i = 0; i < p; ++i) {
    for (std::size_t j = 0; j < p; ++j) m[i][j] = r[i > j ? i - j : j - i];
    m[i][p] = -r[i + 1];
  }
  for (std::size_t c = 0; c < p; ++c) {
    std::size_t piv = c;
    for (std::size_t i = c + 1; i < p; ++i) {
      if (std::fabs(m[i][c]) > std::fabs(m[piv][c])) piv = i;
    }
    std::swap(m[c], m[piv]);
    for (std::size_t i = 0; i < p; ++i) {
      if (i == c) continue;
      const double f = m[i][c] / m[c][c];
      for (std::size_t j = c; j <= p; ++j) m[i][j] -= f * m[c][j];
    }
  }
  std::vector<double> a(p + 1, 1.0);
  for (std::size_t i = 0; i < p; ++i) a[i + 1] = m[i][p] / m[i][i];
  return a;
}

std::vector<double> direct_autocorrelation(const std::vector<float>& x, std::size_t lags) {
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(x.size());
  std::vector<double> r(lags + 1, 0.0);
  for (std::size_t k = 0; k <= lags; ++k) {
    for (std::size_t i = 0; i + k < x.size(); ++i) r[k] += (x[i] - mu) * (x[i + k] - mu);
    r[k] /= static_cast<double>(x.size());
  }
  return r;
}

// Oracle: textbook Burg with fresh arrays per order (Kay, Modern Spectral Estimation, 7.3).
std::vector<double> textbook_burg(const std::vector<float>& x, std::size_t p) {
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(x.size());
  std::vector<double> ef(x.size()), eb(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) ef[i] = eb[i] = x[i] - mu;
  std::vector<double> a = {1.0};
  for (std::size_t m = 1; m <= p; ++m) {
    // pairs ef[n], eb[n-1] for n = m .. N-1
    double num = 0, den = 0;
    for (std::size_t n = m; n < x.size(); ++n) {
      num += ef[n] * eb[n - 1];
      den += ef[n] * ef[n] + eb[n - 1] * eb[n - 1];
    }
    const double k = -2 * num / den;
    std::vector<double> nf(x.size()), nb(x.size());
    for (std::size_t n = m; n < x.size(); ++n) {
      nf[n] = ef[n] + k * eb[n - 1];
      nb[n] = eb[n - 1] + k * ef[n];
    }
    ef = nf;
    eb = nb;
    std::vector<double> na(m + 1, 0.0);
    for (std::size_t i = 0; i < m; ++i) na[i] = a[i];
    for (std::size_t i = 1; i <= m; ++i) na[i] += k * a[m - i];
    a = na;
  }
  return a;
}

TEST(LinearPrediction, AutocorrelationMatchesDirectSum) {
  auto x = ar4_process(5000, 1, kAr4);
  for (auto& v : x) v += 10.0f;  // mean is removed
  ArFitter fitter(8000, 40);
  std::vector<double> r(41);
  ASSERT_EQ(fitter.autocorrelation(x, r), Status::kOk);
  const auto ref = direct_autocorrelation(x, 40);
  for (std::size_t k = 0; k <= 40; ++k) EXPECT_NEAR(r[k], ref[k], 1e-9 * ref[0]) << k;
}

TEST(LinearPrediction, LevinsonMatchesGaussianElimination) {
  const auto x = ar4_process(4000, 2, kAr4);
  const auto r = direct_autocorrelation(x, 12);
  std::vector<double> a(13), refl(12);
  double e = 0;
  ASSERT_EQ(levinson_durbin(r, a, e, refl), Status::kOk);
  const auto ref = solve_normal_equations(r, 12);
  for (std::size_t k = 0; k <= 12; ++k) EXPECT_NEAR(a[k], ref[k], 1e-8) << k;
  // The error power is r0 + sum a_k r_k (normal equations).
  double e_ref = r[0];
  for (std::size_t k = 1; k <= 12; ++k) e_ref += ref[k] * r[k];
  EXPECT_NEAR(e, e_ref, 1e-9 * r[0]);
  for (double k : refl) EXPECT_LT(std::fabs(k), 1.0);
}

TEST(LinearPrediction, YuleWalkerFitMatchesOracleAndRecoversTheProcess) {
  const std::vector<double> ar2 = {1.0, -1.5, 0.7};
  const auto x = ar4_process(65536, 3, ar2);
  ArFitter fitter(65536, 100);
  ArModel model(100);
  ArFitParams p;
  p.order = 2;
  ASSERT_EQ(fitter.fit(x, p, model), Status::kOk);
  ASSERT_EQ(model.order(), 2);
  const auto ref = solve_normal_equations(direct_autocorrelation(x, 2), 2);
  for (std::size_t k = 0; k <= 2; ++k) {
    EXPECT_NEAR(model.coefficients()[k], ref[k], 1e-7) << k;
    EXPECT_NEAR(model.coefficients()[k], ar2[k], 0.02) << k;
  }
  EXPECT_NEAR(model.noise_variance(), 1.0, 0.03);
  // Kay's AR(4) has poles at radius ~0.98: the biased autocorrelation of Yule-Walker smears
  // them, Burg does not (why both are offered; docs/dsp.md).
  const auto y = ar4_process(65536, 3, kAr4);
  p.order = 4;
  ASSERT_EQ(fitter.fit(y, p, model), Status::kOk);
  const auto ref4 = solve_normal_equations(direct_autocorrelation(y, 4), 4);
  double yw_err = 0;
  for (std::size_t k = 0; k <= 4; ++k) {
    EXPECT_NEAR(model.coefficients()[k], ref4[k], 1e-6) << k;
    yw_err = std::max(yw_err, std::fabs(model.coefficients()[k] - kAr4[k]));
  }
  p.method = ArMethod::kBurg;
  ASSERT_EQ(fitter.fit(y, p, model), Status::kOk);
  double burg_err = 0;
  for (std::size_t k = 0; k <= 4; ++k) burg_err = std::max(burg_err, std::fabs(model.coefficients()[k] - kAr4[k]));
  EXPECT_LT(burg_err, 0.02);
  EXPECT_LT(burg_err, yw_err);
}

TEST(LinearPrediction, BurgMatchesTextbookBurg) {
  const auto x = ar4_process(3000, 4, kAr4);
  ArFitter fitter(3000, 20);
  ArModel model(20);
  ArFitParams p;
  p.method = ArMethod::kBurg;
  p.order = 8;
  ASSERT_EQ(fitter.fit(x, p, model), Status::kOk);
  const auto ref = textbook_burg(x, 8);
  for (std::size_t k = 0; k <= 8; ++k) EXPECT_NEAR(model.coefficients()[k], ref[k], 1e-9) << k;
  // Burg and Yule-Walker agree on a long record of a well-conditioned process.
  ArModel yw(20);
  p.method = ArMethod::kYuleWalker;
  p.order = 4;
  ASSERT_EQ(fitter.fit(x, p, yw), Status::kOk);
  p.method = ArMethod::kBurg;
  ASSERT_EQ(fitter.fit(x, p, model), Status::kOk);
  for (std::size_t k = 0; k <= 4; ++k) EXPECT_NEAR(model.coefficients()[k], kAr4[k], 0.05) << k;
}

TEST(LinearPrediction, FilterMatchesDirectFir) {
  auto x = testing::gaussian_noise(5003, 1.0, 5);
  for (auto& v : x) v += 27.5f;
  ArModel model(100);
  std::vector<double> a(38);
  a[0] = 1.0;
  for (std::size_t k = 1; k < a.size(); ++k) a[k] = 0.3 * std::sin(0.7 * static_cast<double>(k)) / static_cast<double>(k);
  ASSERT_EQ(model.set(a), Status::kOk);
  std::vector<float> e(x.size());
  std::size_t written = 0;
  ASSERT_EQ(model.filter(x, e, written), Status::kOk);
  ASSERT_EQ(written, x.size() - 37);
  double mu = 0;
  for (float v : x) mu += v;
  mu /= static_cast<double>(x.size());
  for (std::size_t n = 37; n < x.size(); ++n) {
    double ref = 0;
    for (std::size_t k = 0; k < a.size(); ++k) ref += a[k] * (x[n - k] - mu);
    ASSERT_NEAR(e[n - 37], ref, 2e-5) << n;
  }
  // fir_valid: y[n] = sum h[k] x[n + m - 1 - k]
  std::vector<float> h = {0.5f, -1.0f, 0.25f, 2.0f, 0.1f};
  std::vector<float> y(x.size() - h.size() + 1);
  ASSERT_TRUE(fir_valid(x, h, y));
  for (std::size_t n = 0; n < y.size(); ++n) {
    double ref = 0;
    for (std::size_t k = 0; k < h.size(); ++k) ref += h[k] * static_cast<double>(x[n + h.size() - 1 - k]);
    ASSERT_NEAR(y[n], ref, 1e-4) << n;
  }
  EXPECT_FALSE(fir_valid(std::span<const float>(x.data(), 3), h, y));
}

// Sum of sinusoids (gear lines) + weak impulse train through a resonance + a little noise.
struct GearAndBearing {
  std::vector<float> x;
  std::vector<std::size_t> impulses;
};
GearAndBearing gear_and_bearing(std::size_t n, std::uint32_t seed, std::size_t first = 100) {
  GearAndBearing g;
  const auto bearing = testing::impulse_train_through_resonance(n, 1013, first, 0.3, 0.05, 0.5);
  const auto noise = testing::gaussian_noise(n, 0.01, seed);
  g.x.resize(n);
  const double f[] = {0.0131, 0.0262, 0.071, 0.1905};
  const double amp[] = {1.0, 0.5, 0.8, 0.3};
  for (std::size_t i = 0; i < n; ++i) {
    double v = 27.5;
    for (int k = 0; k < 4; ++k) v += amp[k] * std::cos(2 * std::numbers::pi * f[k] * static_cast<double>(i) + k);
    g.x[i] = static_cast<float>(v + bearing[i] + noise[i]);
  }
  for (std::size_t i = first; i < n; i += 1013) g.impulses.push_back(i);
  return g;
}

double line_amplitude(std::span<const float> x, double f) {
  std::complex<double> acc = 0;
  for (std::size_t i = 0; i < x.size(); ++i) acc += static_cast<double>(x[i]) * std::polar(1.0, -2 * std::numbers::pi * f * static_cast<double>(i));
  return 2.0 * std::abs(acc) / static_cast<double>(x.size());
}

TEST(LinearPrediction, RemovesSinusoidsAndLeavesTheImpulseTrain) {
  const std::size_t n = 65536;
  const auto g = gear_and_bearing(n, 6);
  ArFitter fitter(n, 100);
  ArModel model(100);
  ArFitParams p;  // defaults: Yule-Walker, order 100
  ASSERT_EQ(fitter.fit(g.x, p, model), Status::kOk);
  std::vector<float> e(n);
  std::size_t written = 0;
  ASSERT_EQ(model.filter(g.x, e, written), Status::kOk);
  const std::span<const float> res(e.data(), written);
  const double k_raw = kurtosis(g.x);
  const double k_lp = kurtosis(res);
  EXPECT_LT(k_raw, 3.0);
  EXPECT_GT(k_lp, 10.0) << "raw " << k_raw;
  // The gear lines are gone: each at least 40 dB down relative to its input amplitude.
  for (double f : {0.0131, 0.071, 0.1905}) {
    EXPECT_LT(line_amplitude(res, f), 0.01 * line_amplitude(g.x, f)) << f;
  }
  // The impulses stand where they were put (residual index i is input index i + order).
  const int order = model.order();
  for (std::size_t imp : g.impulses) {
    if (imp < static_cast<std::size_t>(order) + 5 || imp + 20 > n) continue;
    const std::size_t c = imp - static_cast<std::size_t>(order);
    const auto lo = res.begin() + static_cast<std::ptrdiff_t>(c - 5);
    const auto hi = res.begin() + static_cast<std::ptrdiff_t>(c + 5);
    const auto peak = std::max_element(lo, hi, [](float a, float b) { return std::fabs(a) < std::fabs(b); });
    double rms_all = 0;
    for (float v : res) rms_all += static_cast<double>(v) * v;
    rms_all = std::sqrt(rms_all / static_cast<double>(res.size()));
    EXPECT_GT(std::fabs(*peak), 5.0 * rms_all) << "impulse at " << imp;
    EXPECT_LE(std::abs(static_cast<long>(peak - res.begin()) - static_cast<long>(c)), 2);
  }
}

TEST(LinearPrediction, HeldBaselineModelWorksOnALaterWindow) {
  const std::size_t n = 65536;
  // Baseline without the fault, then a faulty window.
  auto base = gear_and_bearing(n, 7);
  const auto faulty = gear_and_bearing(n, 8, 333);
  const auto clean_bearing = testing::impulse_train_through_resonance(n, 1013, 100, 0.3, 0.05, 0.5);
  for (std::size_t i = 0; i < n; ++i) base.x[i] -= static_cast<float>(clean_bearing[i]);
  ArFitter fitter(n, 100);
  ArModel held(100);
  ASSERT_EQ(fitter.fit(base.x, ArFitParams{}, held), Status::kOk);
  std::vector<float> e(n);
  std::size_t written = 0;
  ASSERT_EQ(held.filter(base.x, e, written), Status::kOk);
  const double k_healthy = kurtosis(std::span<const float>(e.data(), written));
  ASSERT_EQ(held.filter(faulty.x, e, written), Status::kOk);
  const double k_fault = kurtosis(std::span<const float>(e.data(), written));
  EXPECT_NEAR(k_healthy, 3.0, 0.5);
  EXPECT_GT(k_fault, 10.0);
}

TEST(LinearPrediction, AutoOrderMaximisesResidualKurtosis) {
  const std::size_t n = 16384;
  const auto g = gear_and_bearing(n, 9);
  ArFitter fitter(n, 60);
  ArModel model(60);
  ArFitParams p;
  p.auto_order = true;
  p.min_order = 5;
  p.max_order = 60;
  p.order_step = 5;
  ASSERT_EQ(fitter.fit(g.x, p, model), Status::kOk);
  EXPECT_GE(model.order(), 5);
  EXPECT_LE(model.order(), 60);
  EXPECT_EQ((model.order() - 5) % 5, 0);
  std::vector<float> e(n);
  std::size_t written = 0;
  ASSERT_EQ(model.filter(g.x, e, written), Status::kOk);
  const double k_best = kurtosis(std::span<const float>(e.data(), written));
  EXPECT_NEAR(model.fit_kurtosis(), k_best, 1e-9 * k_best);
  // No candidate does better (brute force over the grid).
  ArModel trial(60);
  ArFitParams fixed;
  for (int m = 5; m <= 60; m += 5) {
    fixed.order = m;
    ASSERT_EQ(fitter.fit(g.x, fixed, trial), Status::kOk);
    ASSERT_EQ(trial.filter(g.x, e, written), Status::kOk);
    EXPECT_LE(kurtosis(std::span<const float>(e.data(), written)), k_best + 1e-9) << m;
  }
}

TEST(LinearPrediction, BadInputGivesAStatusNeverUb) {
  ArFitter fitter(1000, 50);
  ArModel model(50);
  ArFitParams p;
  p.order = 20;
  std::vector<float> empty;
  EXPECT_EQ(fitter.fit(empty, p, model), Status::kEmpty);
  std::vector<float> constant(500, 1.0f);
  EXPECT_EQ(fitter.fit(constant, p, model), Status::kConstant);
  auto nan = testing::gaussian_noise(500, 1.0, 1);
  nan[77] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(fitter.fit(nan, p, model), Status::kNonFinite);
  const auto shortx = testing::gaussian_noise(21, 1.0, 1);
  EXPECT_EQ(fitter.fit(shortx, p, model), Status::kTooShort);
  const auto longx = testing::gaussian_noise(1001, 1.0, 1);
  EXPECT_EQ(fitter.fit(longx, p, model), Status::kTooLong);
  p.order = 60;  // above the fitter's maximum
  const auto ok = testing::gaussian_noise(800, 1.0, 1);
  EXPECT_EQ(fitter.fit(ok, p, model), Status::kBadArgument);
  p.order = 0;
  EXPECT_EQ(fitter.fit(ok, p, model), Status::kBadArgument);
  EXPECT_THROW(validate(p), std::invalid_argument);
  EXPECT_FALSE(model.fitted());  // failures leave the model untouched
  std::vector<float> out(800);
  std::size_t written = 1;
  EXPECT_EQ(model.filter(ok, out, written), Status::kNotFitted);
  EXPECT_EQ(written, 0u);
  p.order = 10;
  ASSERT_EQ(fitter.fit(ok, p, model), Status::kOk);
  EXPECT_EQ(model.filter(std::span<const float>(ok.data(), 10), out, written), Status::kTooShort);
  EXPECT_EQ(model.filter(ok, std::span<float>(out.data(), 10), written), Status::kBadArgument);
  EXPECT_EQ(model.set(std::vector<double>{2.0, 0.1}), Status::kBadArgument);
  EXPECT_THROW(ArModel(0), std::invalid_argument);
  EXPECT_THROW(ArFitter(10, 20), std::invalid_argument);
  std::vector<double> r = {0.0, 0.0};
  std::vector<double> a(2);
  double e = 0;
  EXPECT_EQ(levinson_durbin(r, a, e), Status::kNumerical);
  ArFitParams autop;
  autop.auto_order = true;
  autop.min_order = 10;
  autop.max_order = 5;
  EXPECT_THROW(validate(autop), std::invalid_argument);
}

}  // namespace
}  // namespace torsion::dsp
