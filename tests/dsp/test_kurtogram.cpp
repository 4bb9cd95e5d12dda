// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <complex>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/kurtogram.hpp"
#include "test_signals.hpp"

namespace torsion::dsp {
namespace {

constexpr double kPi = std::numbers::pi;

using testing::dft;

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

// Antoni's (2016) negentropy <(v/<v>) ln(v/<v>)> in double with std::log.
double naive_negentropy(const std::vector<double>& v) {
  double mu = 0;
  for (double x : v) mu += x;
  mu /= static_cast<double>(v.size());
  double acc = 0;
  for (double x : v) acc += x > 0 ? (x / mu) * std::log(x / mu) : 0.0;
  return acc / static_cast<double>(v.size());
}

TEST(Infogram, EveryBandMatchesANaiveNegentropy) {
  const std::size_t n = 512;
  const int levels = 3;
  // Bare definition (no taper, full frame), then the edge taper rule on a zero-padded input: only
  // the envelope samples over the untapered input count, the SES is of those, zero-padded to m.
  for (const auto& [taper, len] : {std::pair{0.0, std::size_t{512}}, std::pair{1.0 / 32.0, std::size_t{480}}}) {
    const auto full = impulsive_band(n, 0.3, 1);
    const std::vector<float> x(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(len));
    Kurtogram kg(n, levels, taper);
    // The oracle's window spectrum: mean removed, cosine-tapered, zero-padded to n.
    double mu = 0;
    for (float v : x) mu += v;
    mu /= static_cast<double>(len);
    const auto t = static_cast<std::size_t>(taper * static_cast<double>(len));
    std::vector<std::complex<double>> frame(n, 0.0);
    for (std::size_t i = 0; i < len; ++i) frame[i] = x[i] - mu;
    for (std::size_t i = 0; i < t; ++i) {
      const double w = 0.5 - 0.5 * std::cos(kPi * (static_cast<double>(i) + 0.5) / static_cast<double>(t));
      frame[i] *= w;
      frame[len - 1 - i] *= w;
    }
    const auto X = dft(frame, -1);
    std::vector<std::vector<double>> sk_rows;
    ASSERT_EQ(kg.compute(x).status, Status::kOk);
    for (int r = 0; r < kg.rows(); ++r) sk_rows.emplace_back(kg.row_sk(r).begin(), kg.row_sk(r).end());
    for (BandCriterion c : {BandCriterion::kSpectralNegentropy, BandCriterion::kTimeNegentropy, BandCriterion::kAverageNegentropy}) {
      KurtogramParams p{levels, 0.0, 0.5, c};
      const BandChoice best = kg.compute(x, p);
      ASSERT_EQ(best.status, Status::kOk);
      EXPECT_EQ(best.criterion, c);
      EXPECT_EQ(kg.last_criterion(), c);
      double max_ref = -1e9;
      for (int r = 0; r < kg.rows(); ++r) {
        // SK is computed (and identical) whatever the criterion.
        EXPECT_EQ(std::vector<double>(kg.row_sk(r).begin(), kg.row_sk(r).end()), sk_rows[static_cast<std::size_t>(r)]);
        const auto value = kg.row_value(r);
        const std::size_t bands = value.size();
        std::vector<std::size_t> edges(bands + 1);
        std::size_t widest = 0;
        for (std::size_t b = 0; b <= bands; ++b) edges[b] = static_cast<std::size_t>(std::llround(static_cast<double>(b) * (n / 2) / static_cast<double>(bands)));
        for (std::size_t b = 0; b < bands; ++b) widest = std::max(widest, edges[b + 1] - edges[b]);
        const std::size_t m = good_fft_size(widest);
        const double per_sample = static_cast<double>(m) / static_cast<double>(n);
        const std::size_t first = std::min(m - 1, static_cast<std::size_t>(std::ceil(per_sample * static_cast<double>(t))));
        const std::size_t end = std::clamp<std::size_t>(static_cast<std::size_t>(std::floor(per_sample * static_cast<double>(len - t))), first + 1, m);
        for (std::size_t b = 0; b < bands; ++b) {
          std::vector<std::complex<double>> band(m, 0.0);
          for (std::size_t k = edges[b]; k < edges[b + 1]; ++k) band[k - edges[b]] = X[k];
          const auto env = dft(band, +1);
          std::vector<double> e(end - first);
          double e_mean = 0;
          for (std::size_t i = first; i < end; ++i) e_mean += e[i - first] = std::norm(env[i]);
          e_mean /= static_cast<double>(e.size());
          std::vector<std::complex<double>> centred(m, 0.0);
          for (std::size_t i = 0; i < e.size(); ++i) centred[i] = e[i] - e_mean;
          const auto ses = dft(centred, -1);
          std::vector<double> E(m / 2);
          for (std::size_t k = 1; k <= m / 2; ++k) E[k - 1] = std::norm(ses[k]);
          const double time_ni = naive_negentropy(e);
          const double spec_ni = naive_negentropy(E);
          const double ref = c == BandCriterion::kTimeNegentropy ? time_ni
                             : c == BandCriterion::kSpectralNegentropy ? spec_ni
                                                                        : 0.5 * (time_ni + spec_ni);
          EXPECT_NEAR(value[b], ref, 1e-4 * (1 + std::fabs(ref))) << to_string(c) << " taper " << taper << " row " << r << " band " << b;
          max_ref = std::max(max_ref, ref);
        }
      }
      EXPECT_NEAR(best.value, max_ref, 1e-4 * (1 + max_ref)) << to_string(c);
    }
  }
}

// The motivating failure: a fault's impulse train (repetition ~99 Hz at 12 kHz) rings a resonance
// at fs/4; ONE much larger impulse (an EMI spike, a knock) rings another at fs/8. The kurtogram
// picks the spike's band - the single event is the most impulsive thing in the window - and
// demodulating there would hide the fault. The envelope-spectrum negentropy asks for REPETITIVE
// transients (lines in the squared-envelope spectrum) and picks the train's band.
TEST(Infogram, SpectralNegentropyIgnoresAnIsolatedSpikeThatWinsTheKurtogram) {
  const double fs = 12000.0;
  const std::size_t n = std::size_t{1} << 17;
  const std::size_t period = 121;  // 99.2 Hz
  const auto train = testing::impulse_train_through_resonance(n, period, 50, 0.25, 0.02, 1.0);
  const auto spike = testing::impulse_train_through_resonance(n, n, 40000, 0.125, 0.02, 1.0);  // one impulse
  double train_peak = 0, spike_peak = 0;
  for (double v : train) train_peak = std::max(train_peak, std::fabs(v));
  for (double v : spike) spike_peak = std::max(spike_peak, std::fabs(v));
  const double gain = 10.0 * train_peak / spike_peak;  // the spike peaks at 10x the train
  const auto noise = testing::gaussian_noise(n, 0.3, 7);
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(train[i] + gain * spike[i]) + noise[i];
  EXPECT_NEAR(fs / static_cast<double>(period), 99.2, 0.05);

  Kurtogram kg(n, 7);
  const BandChoice sk = kg.compute(x);
  ASSERT_EQ(sk.status, Status::kOk);
  EXPECT_LE(sk.band.low, 0.125);  // the spike's band (observed [0.1146, 0.1250], SK 429) ...
  EXPECT_GE(sk.band.high, 0.125);
  EXPECT_LT(sk.band.high, 0.25);  // ... not the train's
  EXPECT_GT(sk.spectral_kurtosis, 50.0);

  KurtogramParams p;
  p.criterion = BandCriterion::kSpectralNegentropy;
  const BandChoice ne = kg.compute(x, p);
  ASSERT_EQ(ne.status, Status::kOk);
  EXPECT_LE(ne.band.low, 0.25);  // the train's band (observed [0.2396, 0.2500], dI_E 4.09) ...
  EXPECT_GE(ne.band.high, 0.25);
  EXPECT_GT(ne.band.low, 0.125);  // ... not the spike's
  EXPECT_GT(ne.value, 2.0);
  EXPECT_LT(ne.spectral_kurtosis, 1.0);  // where SK sees nothing (-0.77: a dense train is sub-Gaussian)
  // The spike's band, on the same map: one transient's envelope spectrum is smooth and spread, so
  // its dI_E is lower than noise's.
  for (int r = 0; r < kg.rows(); ++r) {
    if (std::fabs(kg.row_level(r) - sk.level) > 1e-9) continue;
    const auto v = kg.row_value(r);
    const auto b = static_cast<std::size_t>(std::llround(sk.band.low / (0.5 / static_cast<double>(v.size()))));
    EXPECT_LT(v[b], 0.25) << "dI_E of the spike's band";  // 0.018: below even Gaussian noise's 0.42
  }
  // The time-domain negentropy of the squared envelope is, like SK, a measure of impulsiveness:
  // it is fooled too. (The average of the two picks the train's band here - [1/6, 1/3] - but the
  // spike's once it is 20x the train: only the spectral criterion is robust to it.)
  p.criterion = BandCriterion::kTimeNegentropy;
  const BandChoice te = kg.compute(x, p);
  ASSERT_EQ(te.status, Status::kOk);
  EXPECT_LE(te.band.low, 0.125);
  EXPECT_GE(te.band.high, 0.125);
}

TEST(Infogram, GaussianNoiseNegentropiesSitAtTheirGaussianValue) {
  // For Gaussian noise SE/<SE> and E_k/<E> are unit-exponential: E[x ln x] = 1 - gamma.
  constexpr double kGaussian = 1.0 - 0.5772156649015329;
  const std::size_t n = 65536;
  const auto x = testing::gaussian_noise(n, 1.0, 9);
  Kurtogram kg(n, 7);
  for (BandCriterion c : {BandCriterion::kSpectralNegentropy, BandCriterion::kTimeNegentropy, BandCriterion::kAverageNegentropy}) {
    KurtogramParams p;
    p.criterion = c;
    const BandChoice b = kg.compute(x, p);
    ASSERT_EQ(b.status, Status::kOk);
    EXPECT_NEAR(kg.row_value(0)[0], kGaussian, 0.03) << to_string(c);  // observed 0.425 .. 0.438
    // The largest over the 444 bands (finest levels: fewest samples, widest scatter): observed
    // 0.48 .. 0.56 over seeds 9..13, against 1.6 .. 4.1 for the fault train above.
    EXPECT_LT(b.value, 0.7) << to_string(c);
    for (int r = 0; r < kg.rows(); ++r)
      for (double v : kg.row_value(r)) EXPECT_GT(v, 0.2) << to_string(c);  // observed >= 0.27
  }
}

TEST(Infogram, DefaultCriterionIsTheKurtogram) {
  const std::size_t n = 4096;
  const auto x = impulsive_band(n, 0.3, 5);
  Kurtogram kg(n, 5);
  EXPECT_EQ(KurtogramParams{}.criterion, BandCriterion::kSpectralKurtosis);
  const BandChoice b = kg.compute(x);
  ASSERT_EQ(b.status, Status::kOk);
  EXPECT_EQ(b.criterion, BandCriterion::kSpectralKurtosis);
  EXPECT_EQ(kg.last_criterion(), BandCriterion::kSpectralKurtosis);
  EXPECT_EQ(b.value, b.spectral_kurtosis);
  for (int r = 0; r < kg.rows(); ++r) {
    const auto sk = kg.row_sk(r);
    const auto v = kg.row_value(r);
    ASSERT_EQ(sk.size(), v.size());
    for (std::size_t i = 0; i < sk.size(); ++i) EXPECT_EQ(std::bit_cast<std::uint64_t>(sk[i]), std::bit_cast<std::uint64_t>(v[i]));
  }
  EXPECT_EQ(kg.band_kurtosis(x, Band{0.2, 0.4}).value, kg.band_kurtosis(x, Band{0.2, 0.4}).spectral_kurtosis);
  // Levels above the one asked for are NaN in both maps.
  KurtogramParams shallow;
  shallow.max_level = 2;
  shallow.criterion = BandCriterion::kAverageNegentropy;
  ASSERT_EQ(kg.compute(x, shallow).status, Status::kOk);
  EXPECT_TRUE(std::isnan(kg.row_value(kg.rows() - 1)[0]));
  EXPECT_TRUE(std::isnan(kg.row_sk(kg.rows() - 1)[0]));
  EXPECT_TRUE(std::isfinite(kg.row_value(0)[0]));
  // A criterion outside the enum is a bad argument, not UB.
  KurtogramParams bad;
  bad.criterion = static_cast<BandCriterion>(42);
  EXPECT_EQ(kg.compute(x, bad).status, Status::kBadArgument);
  EXPECT_TRUE(kg.row_value(99).empty());
  EXPECT_STREQ(to_string(BandCriterion::kSpectralKurtosis), "spectral_kurtosis");
  EXPECT_STREQ(to_string(BandCriterion::kSpectralNegentropy), "spectral_negentropy");
  EXPECT_STREQ(to_string(BandCriterion::kTimeNegentropy), "time_negentropy");
  EXPECT_STREQ(to_string(BandCriterion::kAverageNegentropy), "average_negentropy");
}

}  // namespace
}  // namespace torsion::dsp
