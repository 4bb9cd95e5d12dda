// SPDX-License-Identifier: Apache-2.0
// The per-window calls of every dsp object allocate nothing once the object is built: counted
// through a replaced global operator new in this test binary. (Kurtogram: every criterion;
// CepstrumWhitening: full, padded and liftered.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include "dsp/cepstrum_whitening.hpp"
#include "dsp/envelope.hpp"
#include "dsp/kurtogram.hpp"
#include "dsp/linear_prediction.hpp"
#include "dsp/med.hpp"
#include "dsp/spectrum.hpp"
#include "dsp/statistics.hpp"
#include "test_signals.hpp"

#include "../support/allocation_counter.hpp"

using torsion::testing::allocations;

namespace torsion::dsp {
namespace {

TEST(NoAllocation, TheCounterCounts) {
  const long before = allocations();
  std::vector<float> v(1000, 1.0f);
  const Moments m = moments(v);
  EXPECT_GT(allocations() - before, 0);
  EXPECT_EQ(m.status, Status::kConstant);
}

TEST(NoAllocation, HotPathCallsAllocateNothing) {
  const std::size_t n = 16384;
  const auto base = testing::impulse_train_through_resonance(n, 301, 10, 0.3, 0.05);
  const auto noise = testing::gaussian_noise(n, 0.1, 1);
  std::vector<float> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<float>(base[i]) + noise[i] + 27.0f;

  ArFitter fitter(n, 40);
  ArModel model(40);
  Med med(n, 30);
  Kurtogram kg(n, 6);
  Envelope env(n);
  Spectrum spec(n, WindowType::kHann);
  CepstrumWhitening cpw(n);
  CepstrumWhiteningParams liftered_params;
  liftered_params.lifter = 32;
  CepstrumWhitening liftered(n, liftered_params);
  std::vector<float> e(n), y(n), ses(env.bins()), sq(n), amp(spec.bins()), w(n);
  std::vector<std::complex<float>> z(n);
  ArFitParams autop;
  autop.auto_order = true;
  autop.min_order = 5;
  autop.max_order = 40;
  MedParams mp;
  mp.max_iterations = 5;
  MedParams mp_fft = mp;
  mp_fft.correlation = MedCorrelation::kFft;
  ArFitParams fixed20;
  fixed20.order = 20;
  ArFitParams burg20 = fixed20;
  burg20.method = ArMethod::kBurg;
  std::size_t written = 0;
  KurtogramParams infogram;
  infogram.criterion = BandCriterion::kAverageNegentropy;  // computes both negentropies
  KurtogramParams spectral_negentropy;
  spectral_negentropy.criterion = BandCriterion::kSpectralNegentropy;

  const long before = allocations();
  Status st = fitter.fit(x, fixed20, model);
  st = fitter.fit(x, autop, model);
  st = fitter.fit(x, burg20, model);
  st = model.filter(x, e, written);
  const std::span<const float> lp(e.data(), written);
  const MedResult r1 = med.design(lp, mp, y);
  const MedResult r2 = med.design(lp, mp_fft, y);
  st = med.apply(lp, y, written);
  const BandChoice b = kg.compute(std::span<const float>(y.data(), written));
  const BandChoice fixed = kg.band_kurtosis(std::span<const float>(y.data(), written), Band{0.2, 0.4});
  const BandChoice info = kg.compute(std::span<const float>(y.data(), written), infogram);
  const BandChoice info_spec = kg.compute(std::span<const float>(y.data(), written), spectral_negentropy);
  const Status cpw_full = cpw.apply(x, w);
  const Status cpw_short = cpw.apply(std::span<const float>(x.data(), n - 100), w);  // zero-padded
  const Status cpw_liftered = liftered.apply(x, w);
  st = env.squared_envelope_spectrum(std::span<const float>(y.data(), written), ses, b.band, sq);
  st = env.analytic(x, z);
  st = spec.amplitude(x, amp);
  st = spec.power(std::span<const float>(x.data(), n - 100), amp);  // shorter input: taper recomputed
  const Moments m = moments(x);
  const long after = allocations();

  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(st, Status::kOk);
  EXPECT_EQ(r1.status, Status::kOk);
  EXPECT_EQ(r2.status, Status::kOk);
  EXPECT_EQ(b.status, Status::kOk);
  EXPECT_EQ(fixed.status, Status::kOk);
  EXPECT_EQ(info.status, Status::kOk);
  EXPECT_EQ(info_spec.status, Status::kOk);
  EXPECT_EQ(cpw_full, Status::kOk);
  EXPECT_EQ(cpw_short, Status::kOk);
  EXPECT_EQ(cpw_liftered, Status::kOk);
  EXPECT_EQ(m.status, Status::kOk);
}

}  // namespace
}  // namespace torsion::dsp
