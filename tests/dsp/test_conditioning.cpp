// SPDX-License-Identifier: Apache-2.0
// Input conditioning: no false outliers on Gaussian noise and on impulsive bearing-fault signals,
// spikes of one and three samples found and repaired, dropouts found and filled (and long ones
// only reported), quantised and clipped signals left alone, denormals flushed, NaN/inf counted,
// degenerate inputs handled, and the per-window call allocation-free.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dsp/conditioning.hpp"
#include "dsp/statistics.hpp"
#include "test_signals.hpp"

#include "../support/allocation_counter.hpp"

using torsion::testing::allocations;

namespace torsion::dsp {
namespace {

constexpr std::size_t kWindow = 65536;
constexpr std::size_t kLarge = std::size_t{1} << 20;

// Impulses every `period` samples ringing through a resonance at 0.23 cycles/sample, plus noise:
// the bearing-fault model (kurtosis ~15 at the defaults).
std::vector<float> faulty(std::size_t n, std::uint32_t seed, std::size_t period = 397, double damping = 0.03,
                          double noise = 0.05) {
  const auto s = testing::impulse_train_through_resonance(n, period, 50, 0.23, damping);
  const auto e = testing::gaussian_noise(n, noise, seed);
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(s[i]) + e[i];
  return x;
}

float peak_abs(const std::vector<float>& x) {
  float p = 0.0f;
  for (float v : x) p = std::max(p, std::fabs(v));
  return p;
}

double kurt(const std::vector<float>& x) {
  return kurtosis(std::span<const float>(x));
}

// Indices where a and b differ (bitwise for finite values).
std::vector<std::size_t> differing(const std::vector<float>& a, const std::vector<float>& b) {
  std::vector<std::size_t> d;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) d.push_back(i);
  return d;
}

struct Conditioned {
  std::vector<float> out;
  ConditioningReport report;
};

Conditioned condition(Conditioner& c, const std::vector<float>& x, const ConditioningParams& p = {}) {
  Conditioned r;
  r.out.assign(x.size(), -12345.0f);
  r.report = c.condition(x, r.out, p);
  return r;
}

TEST(Conditioning, FaultModelIsImpulsive) {
  const auto x = faulty(kWindow, 1);
  const double k = kurt(x);
  EXPECT_GT(k, 10.0);
  EXPECT_LT(k, 30.0);
}

TEST(Conditioning, NoOutliersOnGaussianNoise) {
  Conditioner c(kLarge);
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    const auto x = testing::gaussian_noise(kLarge, 1.0, seed);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kOk);
    EXPECT_GT(r.report.outlier_threshold, 0.0);  // the stage ran
    EXPECT_EQ(r.report.outliers, 0u) << "seed " << seed;
    EXPECT_EQ(r.report.outlier_runs, 0u);
    EXPECT_EQ(r.report.excursions, 0u);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u);
    EXPECT_EQ(r.report.repaired, 0u);
    EXPECT_TRUE(differing(x, r.out).empty());
    EXPECT_TRUE(r.report.usable());
    // R near the 2.4e-4 tail quantile of |N(0,1)| (3.67 sigma).
    EXPECT_NEAR(r.report.reference_level, 3.67, 0.15);
  }
}

TEST(Conditioning, NoOutliersOnImpulsiveFaultSignals) {
  Conditioner c(kWindow);
  struct Case {
    const char* name;
    std::vector<float> x;
  };
  std::vector<Case> cases;
  cases.push_back({"period 397", faulty(kWindow, 2)});
  cases.push_back({"period 277, less noise", faulty(kWindow, 3, 277, 0.03, 0.02)});
  cases.push_back({"sparse: period 8000", faulty(kWindow, 4, 8000)});
  {  // load-zone modulation: burst amplitudes 0.2 .. 1.8 at the shaft period
    auto s = testing::impulse_train_through_resonance(kWindow, 397, 50, 0.23, 0.03);
    const auto e = testing::gaussian_noise(kWindow, 0.05, 5);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i)
      x[i] = static_cast<float>(
                 s[i] * (1.0 + 0.8 * std::cos(2 * std::numbers::pi * static_cast<double>(i) / 5000.0))) +
             e[i];
    cases.push_back({"modulated", x});
  }
  for (const auto& cs : cases) {
    const Conditioned r = condition(c, cs.x);
    EXPECT_GT(kurt(cs.x), 10.0) << cs.name;
    EXPECT_EQ(r.report.status, Status::kOk) << cs.name;
    EXPECT_GT(r.report.outlier_threshold, 0.0) << cs.name;
    EXPECT_EQ(r.report.outliers, 0u) << cs.name;
    EXPECT_EQ(r.report.outlier_runs, 0u) << cs.name;
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u) << cs.name;
    EXPECT_TRUE(differing(cs.x, r.out).empty()) << cs.name;
  }
}

// One sample, then a run of three, at 5x the peak: found, repaired, kurtosis restored.
void expect_spikes_repaired(Conditioner& c, const std::vector<float>& clean, std::size_t at, std::size_t run,
                            float sign, const char* what) {
  SCOPED_TRACE(what);
  const float spike = sign * 5.0f * peak_abs(clean);
  auto x = clean;
  for (std::size_t i = at; i < at + run; ++i) x[i] = spike;
  const double k_clean = kurt(clean);
  const double k_spiked = kurt(x);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.status, Status::kOk);
  EXPECT_EQ(r.report.outliers, run);
  EXPECT_EQ(r.report.outlier_runs, 1u);
  EXPECT_EQ(r.report.excursions, 0u);
  EXPECT_EQ(r.report.repaired, run + 2);  // + one margin sample each side
  const auto d = differing(x, r.out);
  ASSERT_FALSE(d.empty());
  EXPECT_GE(d.front(), at - 1);
  EXPECT_LT(d.back(), at + run + 1);
  // Linear interpolation between the good neighbours at - 2 and at + run + 1.
  const float yl = x[at - 2], yr = x[at + run + 1];
  for (std::size_t i = at - 1; i < at + run + 1; ++i) {
    EXPECT_GE(r.out[i], std::min(yl, yr) - 1e-6f) << i;
    EXPECT_LE(r.out[i], std::max(yl, yr) + 1e-6f) << i;
  }
  EXPECT_NEAR(kurt(r.out), k_clean, 0.1 * k_clean);
  // ... and at least 90 % of the spike's effect on it undone (one sample in 2^20 moves the
  // kurtosis of Gaussian noise by less than 10 %).
  EXPECT_LT(std::fabs(kurt(r.out) - k_clean), 0.1 * std::fabs(k_spiked - k_clean));
}

TEST(Conditioning, SpikesInGaussianNoiseFoundAndRepaired) {
  Conditioner c(kLarge);
  const auto clean = testing::gaussian_noise(kLarge, 1.0, 7);
  expect_spikes_repaired(c, clean, 500000, 1, 1.0f, "one sample");
  expect_spikes_repaired(c, clean, 700001, 3, -1.0f, "three samples");
}

TEST(Conditioning, SpikesInFaultSignalFoundAndRepaired) {
  Conditioner c(kWindow);
  const auto clean = faulty(kWindow, 8);
  // In the quiet between bursts, and on the largest swing of a burst (impulses at 50 + j 397).
  expect_spikes_repaired(c, clean, 50 + 397 * 80 + 300, 1, 1.0f, "one sample, between bursts");
  expect_spikes_repaired(c, clean, 50 + 397 * 100 + 1, 1, -1.0f, "one sample, on a burst");
  expect_spikes_repaired(c, clean, 50 + 397 * 120 + 200, 3, 1.0f, "three samples, between bursts");
  expect_spikes_repaired(c, clean, 50 + 397 * 30 + 2, 3, 1.0f, "three samples, on a burst");
}

TEST(Conditioning, SpikeAtTheWindowEdgeIsHeld) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 9);
  const float clean0 = x[1];
  x[0] = 5.0f * peak_abs(x);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.outliers, 1u);
  EXPECT_EQ(r.report.repaired, 2u);  // the spike and its one right neighbour
  EXPECT_FLOAT_EQ(r.out[0], x[2]);   // no left neighbour: the right one held
  EXPECT_FLOAT_EQ(r.out[1], x[2]);
  EXPECT_FLOAT_EQ(x[1], clean0);
}

// The chain blanks its whitened residual over what was rewritten: the spans name exactly that.
TEST(Conditioning, RepairedSpansNameWhatWasRewritten) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 10);
  const std::size_t spike = 50 + 397 * 80 + 300;
  x[spike] = 5.0f * peak_abs(x);
  std::fill(x.begin() + 40000, x.begin() + 40200, 0.0f);
  const Conditioned r = condition(c, x);
  const auto spans = c.repaired_spans();
  ASSERT_EQ(spans.size(), 2u);
  EXPECT_EQ(spans[0].begin, spike - 1);  // the spike with one neighbour each side
  EXPECT_EQ(spans[0].end, spike + 2);
  EXPECT_EQ(spans[1].begin, 40000u);
  EXPECT_EQ(spans[1].end, 40200u);
  EXPECT_FALSE(c.spans_truncated());
  std::size_t rewritten = 0;
  for (const auto& sp : spans) rewritten += sp.end - sp.begin;
  EXPECT_EQ(rewritten, r.report.repaired);
  const Conditioned again = condition(c, faulty(kWindow, 10));  // a clean window clears them
  EXPECT_TRUE(c.repaired_spans().empty());
  EXPECT_EQ(again.report.repaired, 0u);
}

// A single large impact rings: it stands above the threshold but is not isolated.
TEST(Conditioning, LoneImpactAndLongExcursionsAreLeftAlone) {
  Conditioner c(kWindow);
  {
    const auto s = testing::impulse_train_through_resonance(kWindow, kWindow, 30000, 0.23, 0.1, 1.0);
    const auto e = testing::gaussian_noise(kWindow, 0.01, 10);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) x[i] = static_cast<float>(s[i]) + e[i];
    const Conditioned r = condition(c, x);
    EXPECT_GT(r.report.excursions, 0u);  // above the threshold ...
    EXPECT_EQ(r.report.outliers, 0u);    // ... and still not a spike
    EXPECT_TRUE(differing(x, r.out).empty());
  }
  {
    auto x = faulty(kWindow, 11);
    const float big = 5.0f * peak_abs(x);
    for (std::size_t i = 20000; i < 20010; ++i) x[i] = big;  // 10 samples > max_outlier_run
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.excursions, 1u);
    EXPECT_EQ(r.report.outliers, 0u);
    EXPECT_TRUE(differing(x, r.out).empty());
  }
}

TEST(Conditioning, DropoutOfZerosFoundAndFilledWithTheMean) {
  Conditioner c(kWindow);
  const auto clean = faulty(kWindow, 12);
  auto x = clean;
  std::fill(x.begin() + 30000, x.begin() + 30200, 0.0f);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.status, Status::kOk);
  EXPECT_EQ(r.report.dropout_runs, 1u);
  EXPECT_EQ(r.report.dropout_samples, 200u);
  EXPECT_EQ(r.report.long_dropout_runs, 0u);
  EXPECT_EQ(r.report.outliers, 0u);
  EXPECT_EQ(r.report.repaired, 200u);
  double sum = 0;
  for (std::size_t i = 0; i < kWindow; ++i)
    if (i < 30000 || i >= 30200) sum += x[i];
  const double mean = sum / static_cast<double>(kWindow - 200);
  EXPECT_NEAR(r.report.dropout_fill, mean, 1e-9);
  const auto d = differing(x, r.out);
  ASSERT_EQ(d.size(), 200u);
  EXPECT_EQ(d.front(), 30000u);
  EXPECT_EQ(d.back(), 30199u);
  EXPECT_FLOAT_EQ(r.out[30100], static_cast<float>(mean));
  EXPECT_TRUE(r.report.usable());
  // Three lost packets, all zeros: they do not vouch for each other.
  std::fill(x.begin() + 5000, x.begin() + 5100, 0.0f);
  std::fill(x.begin() + 50000, x.begin() + 50300, 0.0f);
  const Conditioned r3 = condition(c, x);
  EXPECT_EQ(r3.report.dropout_runs, 3u);
  EXPECT_EQ(r3.report.dropout_samples, 600u);
}

// IAS: a large mean, small fluctuations; the zeros are the window's minimum yet no clipping.
TEST(Conditioning, DropoutInIasFilledNearTheSpeed) {
  Conditioner c(kWindow);
  const auto f = faulty(kWindow, 13);
  std::vector<float> x(kWindow);
  for (std::size_t i = 0; i < kWindow; ++i) x[i] = 27.0f + 0.1f * f[i];
  const double k_clean = kurt(x);
  std::fill(x.begin() + 10000, x.begin() + 10200, 0.0f);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.dropout_runs, 1u);
  EXPECT_EQ(r.report.dropout_samples, 200u);
  EXPECT_EQ(r.report.outliers, 0u);  // the zeros are not read as spikes
  EXPECT_NEAR(r.report.dropout_fill, 27.0, 0.01);
  EXPECT_NEAR(kurt(r.out), k_clean, 0.1 * k_clean);
}

TEST(Conditioning, LongStuckRunReportedNotRepaired) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 14);
  std::fill(x.begin() + 40000, x.begin() + 45000, 0.123f);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.long_dropout_runs, 1u);
  EXPECT_EQ(r.report.long_dropout_samples, 5000u);
  EXPECT_EQ(r.report.dropout_runs, 0u);
  EXPECT_EQ(r.report.repaired, 0u);
  EXPECT_TRUE(differing(x, r.out).empty());
  EXPECT_FALSE(r.report.usable());
  // Just inside the limit: repaired.
  auto y = faulty(kWindow, 14);
  std::fill(y.begin() + 40000, y.begin() + 40000 + 2048, 0.123f);
  const Conditioned ry = condition(c, y);
  EXPECT_EQ(ry.report.dropout_runs, 1u);
  EXPECT_EQ(ry.report.dropout_samples, 2048u);
  EXPECT_EQ(ry.report.long_dropout_runs, 0u);
}

TEST(Conditioning, ShortEqualRunsAreNotDropouts) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 15);
  std::fill(x.begin() + 1000, x.begin() + 1023, 0.0f);  // 23 < min_dropout_run
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.dropout_runs, 0u);
  std::fill(x.begin() + 1000, x.begin() + 1024, 0.0f);  // 24
  EXPECT_EQ(condition(c, x).report.dropout_runs, 1u);
}

// 16-bit PCM of a quiet sensor: equal neighbours (and runs of them) are normal.
TEST(Conditioning, QuantisedPcmIsNotADropout) {
  Conditioner c(kWindow);
  const auto q16 = [](double v) { return static_cast<float>(std::round(v * 32768.0) / 32768.0); };
  for (double lsb : {0.3, 0.5, 1.0, 3.0, 30.0}) {
    const auto e = testing::gaussian_noise(kWindow, lsb / 32768.0, 16);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) x[i] = q16(e[i]);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u) << lsb << " LSB";
    EXPECT_EQ(r.report.outliers, 0u) << lsb << " LSB";
    EXPECT_TRUE(differing(x, r.out).empty()) << lsb << " LSB";
  }
  {  // a slow sine of 3 LSB: values held for hundreds of samples
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i)
      x[i] = q16(3.0 / 32768.0 * std::sin(2 * std::numbers::pi * static_cast<double>(i) / 4096.0));
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u);
    EXPECT_TRUE(differing(x, r.out).empty());
  }
  {  // a quiet fault signal (peak ~20 LSB) in 16 bits: no dropout, no outlier
    const auto f = faulty(kWindow, 17);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) x[i] = q16(f[i] * 20.0 / 32768.0);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u);
    EXPECT_EQ(r.report.outliers, 0u);
  }
  {  // a fault signal whose quiet between bursts is below 1 LSB: the zero level holds for
     // tens to hundreds of samples while the pooled statistic (the bursts vary) says runs are short
    const auto s = testing::impulse_train_through_resonance(kWindow, 397, 50, 0.23, 0.03);
    const auto e = testing::gaussian_noise(kWindow, 0.25, 27);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) x[i] = q16((30.0 * s[i] + e[i]) / 32768.0);
    std::size_t longest = 0;
    for (std::size_t i = 0, run = 0; i < kWindow; ++i) {
      run = (i > 0 && x[i] == x[i - 1]) ? run + 1 : 1;
      longest = std::max(longest, run);
    }
    ASSERT_GT(longest, 100u);  // runs far beyond min_dropout_run are normal here
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u);
    EXPECT_TRUE(differing(x, r.out).empty());
  }
  {  // ... but a real dropout in 3-LSB PCM is found
    const auto e = testing::gaussian_noise(kWindow, 3.0 / 32768.0, 18);
    std::vector<float> x(kWindow);
    for (std::size_t i = 0; i < kWindow; ++i) x[i] = q16(e[i]);
    std::fill(x.begin() + 5000, x.begin() + 5200, 0.0f);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.dropout_runs, 1u);
    EXPECT_EQ(r.report.dropout_samples, 200u);
  }
}

// Flat tops at the rails are clipping - the chain's business - not dropouts.
TEST(Conditioning, ClippedRunsAreLeftForTheChain) {
  Conditioner c(kWindow);
  const auto e = testing::gaussian_noise(kWindow, 0.01, 19);
  std::vector<float> x(kWindow);
  for (std::size_t i = 0; i < kWindow; ++i) {
    const double v = std::sin(2 * std::numbers::pi * static_cast<double>(i) / 1000.0) + e[i];
    x[i] = static_cast<float>(std::clamp(v, -0.7, 0.7));
  }
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs, 0u);
  EXPECT_EQ(r.report.outliers, 0u);
  EXPECT_TRUE(differing(x, r.out).empty());
  // One saturation event: a slow shock of 10 sigma through noise, the converter's rail at 4 sigma
  // (which the noise touches too) - a single long run at the rail, the only one at that value.
  const auto g = testing::gaussian_noise(kWindow, 1.0, 28);
  std::vector<float> y(kWindow);
  for (std::size_t i = 0; i < kWindow; ++i) {
    const double bump = (i >= 30000 && i < 30400)
                            ? 10.0 * std::sin(std::numbers::pi * static_cast<double>(i - 30000) / 400.0)
                            : 0.0;
    y[i] = static_cast<float>(std::min(g[i] + bump, 4.0));
  }
  const Conditioned ry = condition(c, y);
  EXPECT_EQ(ry.report.dropout_runs + ry.report.long_dropout_runs, 0u);
  EXPECT_TRUE(differing(y, ry.out).empty());
}

TEST(Conditioning, DenormalsCountedAndFlushed) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 20);
  const float tiny[] = {1e-40f, -3e-42f, FLT_MIN / 2, -FLT_TRUE_MIN};
  std::size_t placed = 0;
  for (std::size_t i = 100; i < 110; ++i, ++placed) x[i] = tiny[i % 4];
  x[200] = FLT_MIN;  // the smallest normal: kept
  ASSERT_EQ(std::fpclassify(x[100]), FP_SUBNORMAL);
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.status, Status::kOk);
  EXPECT_EQ(r.report.denormals, placed);
  for (std::size_t i = 100; i < 110; ++i) EXPECT_EQ(r.out[i], 0.0f) << i;
  EXPECT_EQ(r.out[200], FLT_MIN);
  for (float v : r.out) ASSERT_NE(std::fpclassify(v), FP_SUBNORMAL);
  const auto d = differing(x, r.out);
  EXPECT_EQ(d.size(), placed);
}

TEST(Conditioning, NonFiniteCountedZeroedAndLeftOutOfTheStatistics) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 21);
  const float spike = 5.0f * peak_abs(x);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  x[10] = nan;
  x[11] = nan;
  x[5000] = inf;
  x[6000] = -inf;
  x[7000] = nan;
  x[30000] = spike;
  const Conditioned r = condition(c, x);
  EXPECT_EQ(r.report.status, Status::kNonFinite);
  EXPECT_EQ(r.report.non_finite, 5u);
  for (std::size_t i : {10u, 11u, 5000u, 6000u, 7000u}) EXPECT_EQ(r.out[i], 0.0f) << i;
  EXPECT_EQ(r.report.outliers, 1u);  // the rest still conditioned
  EXPECT_LT(std::fabs(r.out[30000]), spike / 5.0f);
  EXPECT_FALSE(r.report.usable());
}

TEST(Conditioning, ConstantAllZeroAndDenormalOnlyInputs) {
  Conditioner c(4096);
  {
    const std::vector<float> x(4096, 0.0f);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kConstant);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs + r.report.outliers + r.report.denormals,
              0u);
    EXPECT_TRUE(differing(x, r.out).empty());
    EXPECT_FALSE(r.report.usable());
  }
  {
    std::vector<float> x(4096);
    for (std::size_t i = 0; i < x.size(); ++i)
      x[i] = (i % 2 ? -1.0f : 1.0f) * 1e-39f * static_cast<float>(1 + i % 7);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kConstant);
    EXPECT_EQ(r.report.denormals, 4096u);
    EXPECT_EQ(r.report.dropout_runs + r.report.long_dropout_runs + r.report.outliers, 0u);
    for (float v : r.out) ASSERT_EQ(v, 0.0f);
    EXPECT_TRUE(std::isfinite(r.report.centre));
    EXPECT_TRUE(std::isfinite(r.report.dropout_fill));
  }
  {
    const std::vector<float> x(4096, 27.5f);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kConstant);
    EXPECT_EQ(r.report.centre, 27.5);
    EXPECT_TRUE(differing(x, r.out).empty());
  }
  {
    const std::vector<float> x(100, std::numeric_limits<float>::quiet_NaN());
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kNonFinite);
    EXPECT_EQ(r.report.non_finite, 100u);
    for (std::size_t i = 0; i < x.size(); ++i) ASSERT_EQ(r.out[i], 0.0f);
  }
}

TEST(Conditioning, EmptyTinyAndBadArguments) {
  Conditioner c(1024);
  {
    std::vector<float> none;
    const ConditioningReport r = c.condition(none, std::span<float>{});
    EXPECT_EQ(r.status, Status::kEmpty);
    EXPECT_EQ(r.samples, 0u);
  }
  {
    const Conditioned r = condition(c, {3.0f});
    EXPECT_EQ(r.report.status, Status::kConstant);
    EXPECT_EQ(r.out[0], 3.0f);
  }
  {
    const std::vector<float> x = {1.0f, 2.0f};
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.status, Status::kOk);
    EXPECT_EQ(r.report.outlier_threshold, 0.0);  // too few samples for the order statistics
    EXPECT_EQ(r.out, x);
  }
  {  // 63 good samples: no outlier stage; 64: it runs
    auto x = testing::gaussian_noise(64, 1.0, 22);
    x[30] = 100.0f;
    EXPECT_EQ(condition(c, std::vector<float>(x.begin(), x.begin() + 63)).report.outliers, 0u);
    const Conditioned r = condition(c, x);
    EXPECT_EQ(r.report.outliers, 1u);
    EXPECT_LT(std::fabs(r.out[30]), 5.0f);
  }
  std::vector<float> x = testing::gaussian_noise(1025, 1.0, 23);
  std::vector<float> out(1025);
  EXPECT_EQ(c.condition(x, out).status, Status::kTooLong);
  x.resize(1000);
  EXPECT_EQ(c.condition(x, std::span<float>(out.data(), 999)).status, Status::kBadArgument);
  EXPECT_EQ(c.condition(x, std::span<float>(x.data(), x.size())).status, Status::kBadArgument);  // in place
  EXPECT_EQ(
      c.condition(std::span<const float>(x.data() + 1, 500), std::span<float>(x.data() + 100, 500)).status,
      Status::kBadArgument);  // overlapping
  ConditioningParams bad;
  bad.outlier_factor = 0.5;
  EXPECT_EQ(c.condition(x, std::span<float>(out.data(), 1000), bad).status, Status::kBadArgument);
  EXPECT_EQ(c.condition(x, std::span<float>(out.data(), 1000)).status, Status::kOk);
  EXPECT_THROW(Conditioner(0), std::invalid_argument);
}

TEST(Conditioning, ValidateNamesTheField) {
  EXPECT_NO_THROW(validate(ConditioningParams{}));
  const auto throws_naming = [](ConditioningParams p, const char* field) {
    try {
      validate(p);
      ADD_FAILURE() << "no throw for " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  ConditioningParams p;
  p.outlier_factor = 1.0;
  throws_naming(p, "outlier_factor");
  p = {};
  p.outlier_factor = std::numeric_limits<double>::infinity();
  throws_naming(p, "outlier_factor");
  p = {};
  p.max_outlier_run = 0;
  throws_naming(p, "max_outlier_run");
  p = {};
  p.outlier_min_rank = 4;
  throws_naming(p, "outlier_min_rank");
  p = {};
  p.outlier_rank_divisor = 0;
  throws_naming(p, "outlier_rank_divisor");
  p = {};
  p.outlier_isolation = 0.5;
  throws_naming(p, "outlier_isolation");
  p = {};
  p.outlier_guard = 0;
  throws_naming(p, "outlier_guard");
  p = {};
  p.repair_margin = 9;
  throws_naming(p, "repair_margin");
  p = {};
  p.min_dropout_run = 1;
  throws_naming(p, "min_dropout_run");
  p = {};
  p.max_dropout_run = 10;
  throws_naming(p, "max_dropout_run");
  p = {};
  p.dropout_false_alarm = 1.0;
  throws_naming(p, "dropout_false_alarm");
}

TEST(Conditioning, DisabledIsAVerbatimCopy) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 24);
  x[100] = 1e-40f;
  x[30000] = 5.0f * peak_abs(x);
  std::fill(x.begin() + 1000, x.begin() + 1200, 0.0f);
  ConditioningParams p;
  p.enabled = false;
  const Conditioned r = condition(c, x, p);
  EXPECT_EQ(r.report.status, Status::kOk);
  EXPECT_EQ(r.report.denormals, 1u);
  EXPECT_EQ(r.report.outliers + r.report.dropout_runs + r.report.repaired, 0u);
  EXPECT_TRUE(differing(x, r.out).empty());
  // Enabled, the same window: all three found.
  const Conditioned on = condition(c, x);
  EXPECT_EQ(on.report.denormals, 1u);
  EXPECT_EQ(on.report.outliers, 1u);
  EXPECT_EQ(on.report.dropout_runs, 1u);
}

TEST(Conditioning, ConditionAllocatesNothing) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 25);
  x[100] = 1e-40f;
  x[200] = std::numeric_limits<float>::quiet_NaN();
  x[30000] = 5.0f * peak_abs(x);
  std::fill(x.begin() + 1000, x.begin() + 1200, 0.0f);
  std::vector<float> out(kWindow);
  const long before = allocations();
  const ConditioningReport r = c.condition(x, out);
  EXPECT_EQ(allocations() - before, 0);
  EXPECT_EQ(r.outliers, 1u);  // every stage ran
  EXPECT_EQ(r.dropout_runs, 1u);
  std::vector<float> probe(10);  // the counter counts
  EXPECT_GT(allocations() - before, 0);
}

// Time of one call on a daemon window (printed, not asserted).
TEST(Conditioning, TimeOfOneDaemonWindow) {
  Conditioner c(kWindow);
  auto x = faulty(kWindow, 26);
  x[30000] = 5.0f * peak_abs(x);
  std::vector<float> out(kWindow);
  constexpr int kCalls = 200;
  std::vector<double> us(kCalls);
  std::size_t found = 0;
  for (int i = 0; i < kCalls; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    found += c.condition(x, out).outliers;
    us[static_cast<std::size_t>(i)] =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  }
  EXPECT_EQ(found, static_cast<std::size_t>(kCalls));
  std::sort(us.begin(), us.end());
  const double median = us[kCalls / 2];
  std::printf("[ timing   ] condition(), 65536 samples: median %.1f us, min %.1f us (%d calls)\n", median,
              us.front(), kCalls);
  RecordProperty("condition_median_us", static_cast<int>(std::lround(median)));
}

}  // namespace
}  // namespace torsion::dsp
