// SPDX-License-Identifier: Apache-2.0
// Per-stage cost of the dsp kernels on one 65,536-sample window (LP order 100, MED 30 taps x 30
// iterations, kurtogram to level 7, band envelope + squared-envelope spectrum, spectra), the
// kernels strung together as the chain runs them, and the straightforward baseline of baseline.cpp.
// Run with --benchmark_repetitions=10 --benchmark_report_aggregates_only=true for medians.

#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "baseline.hpp"
#include "dsp/envelope.hpp"
#include "dsp/fft.hpp"
#include "dsp/kurtogram.hpp"
#include "dsp/linear_prediction.hpp"
#include "dsp/med.hpp"
#include "dsp/spectrum.hpp"
#include "dsp/statistics.hpp"

namespace {

using namespace torsion::dsp;

constexpr std::size_t kWindow = 65536;
constexpr int kOrder = 100;
constexpr int kMedLength = 30;
constexpr int kMedIterations = 30;
constexpr int kLevels = 7;

// IAS-like window: mean speed, gear lines, a weak impulse train through a resonance, noise.
const std::vector<float>& window() {
  static const std::vector<float> x = [] {
    std::vector<float> v(kWindow);
    std::mt19937 gen(1);
    std::normal_distribution<double> noise(0.0, 0.01);
    const double r = std::exp(-0.04), w = 2 * std::numbers::pi * 0.31;
    double y1 = 0, y2 = 0;
    for (std::size_t i = 0; i < kWindow; ++i) {
      const double t = static_cast<double>(i);
      const double e = i % 731 == 17 ? 0.3 : 0.0;
      const double y = e + 2 * r * std::cos(w) * y1 - r * r * y2;
      y2 = y1;
      y1 = y;
      v[i] = static_cast<float>(27.5 + 0.8 * std::cos(2 * std::numbers::pi * 0.0198 * t) +
                                0.3 * std::cos(2 * std::numbers::pi * 0.0396 * t + 1) +
                                0.2 * std::cos(2 * std::numbers::pi * 0.127 * t + 2) + y + noise(gen));
    }
    return v;
  }();
  return x;
}

MedParams med_params() {
  MedParams p;
  p.filter_length = kMedLength;
  p.max_iterations = kMedIterations;
  p.tolerance = 0.0;  // always the full 30 iterations: the worst case
  return p;
}

void BM_RealFft(benchmark::State& st) {
  const RealFft fft(kWindow);
  AlignedVector<float> x(window().begin(), window().end());
  AlignedVector<std::complex<float>> out(fft.bins());
  for (auto _ : st) {
    fft.forward(x, out);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_RealFft)->Unit(benchmark::kMillisecond);

void BM_ComplexFft(benchmark::State& st) {
  const ComplexFft fft(kWindow);
  AlignedVector<std::complex<float>> x(kWindow), out(kWindow);
  for (std::size_t i = 0; i < kWindow; ++i) x[i] = window()[i];
  for (auto _ : st) {
    fft.inverse(x, out);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ComplexFft)->Unit(benchmark::kMillisecond);

void BM_Moments(benchmark::State& st) {
  const auto& x = window();
  for (auto _ : st) benchmark::DoNotOptimize(moments(x));
}
BENCHMARK(BM_Moments)->Unit(benchmark::kMillisecond);

void BM_LpFitYuleWalker(benchmark::State& st) {
  const auto& x = window();
  ArFitter fitter(kWindow, kOrder);
  ArModel model(kOrder);
  ArFitParams p;
  p.order = kOrder;
  for (auto _ : st) benchmark::DoNotOptimize(fitter.fit(x, p, model));
}
BENCHMARK(BM_LpFitYuleWalker)->Unit(benchmark::kMillisecond);

void BM_LpFitBurg(benchmark::State& st) {
  const auto& x = window();
  ArFitter fitter(kWindow, kOrder);
  ArModel model(kOrder);
  ArFitParams p;
  p.order = kOrder;
  p.method = ArMethod::kBurg;
  for (auto _ : st) benchmark::DoNotOptimize(fitter.fit(x, p, model));
}
BENCHMARK(BM_LpFitBurg)->Unit(benchmark::kMillisecond);

void BM_LpFilter(benchmark::State& st) {
  const auto& x = window();
  ArFitter fitter(kWindow, kOrder);
  ArModel model(kOrder);
  fitter.fit(x, ArFitParams{}, model);
  std::vector<float> e(kWindow);
  std::size_t written = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(model.filter(x, e, written));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_LpFilter)->Unit(benchmark::kMillisecond);

void BM_MedDesign(benchmark::State& st) {
  const auto& x = window();
  ArFitter fitter(kWindow, kOrder);
  ArModel model(kOrder);
  fitter.fit(x, ArFitParams{}, model);
  std::vector<float> e(kWindow), y(kWindow);
  std::size_t written = 0;
  model.filter(x, e, written);
  Med med(kWindow, kMedLength);
  MedParams p = med_params();
  p.correlation = st.range(0) == 0 ? MedCorrelation::kDirect : MedCorrelation::kFft;
  for (auto _ : st) benchmark::DoNotOptimize(med.design(std::span<const float>(e.data(), written), p, y));
  st.SetLabel(st.range(0) == 0 ? "direct" : "fft");
}
BENCHMARK(BM_MedDesign)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_MedApplyHeld(benchmark::State& st) {
  const auto& x = window();
  Med med(kWindow, kMedLength);
  med.design(x, med_params());
  std::vector<float> y(kWindow);
  std::size_t written = 0;
  for (auto _ : st) {
    benchmark::DoNotOptimize(med.apply(x, y, written));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MedApplyHeld)->Unit(benchmark::kMillisecond);

void BM_Kurtogram(benchmark::State& st) {
  const auto& x = window();
  Kurtogram kg(kWindow, kLevels);
  for (auto _ : st) benchmark::DoNotOptimize(kg.compute(x));
}
BENCHMARK(BM_Kurtogram)->Unit(benchmark::kMillisecond);

void BM_SquaredEnvelopeSpectrum(benchmark::State& st) {
  const auto& x = window();
  Envelope env(kWindow);
  std::vector<float> ses(env.bins());
  for (auto _ : st) {
    benchmark::DoNotOptimize(env.squared_envelope_spectrum(x, ses, Band{0.25, 0.375}));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_SquaredEnvelopeSpectrum)->Unit(benchmark::kMillisecond);

void BM_AmplitudeSpectrum(benchmark::State& st) {
  const auto& x = window();
  Spectrum s(kWindow, WindowType::kHann);
  std::vector<float> out(s.bins());
  for (auto _ : st) {
    benchmark::DoNotOptimize(s.amplitude(x, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_AmplitudeSpectrum)->Unit(benchmark::kMillisecond);

// The kernels as the chain strings them, everything built once: statistics of raw, LP (fit per
// window + filter), MED design (30 x 30), kurtogram on the MED output, band SES, raw order
// spectrum, envelope order spectrum.
void BM_KernelChain(benchmark::State& st) {
  const auto& x = window();
  ArFitter fitter(kWindow, kOrder);
  ArModel model(kOrder);
  Med med(kWindow, kMedLength);
  Kurtogram kg(kWindow, kLevels);
  Envelope env(kWindow);
  Spectrum spec(kWindow, WindowType::kHann);
  std::vector<float> e(kWindow), y(kWindow), ses(env.bins()), sq(kWindow), raw_spec(spec.bins()), env_spec(spec.bins());
  const MedParams mp = med_params();
  for (auto _ : st) {
    benchmark::DoNotOptimize(moments(x));
    fitter.fit(x, ArFitParams{}, model);
    std::size_t n_lp = 0;
    model.filter(x, e, n_lp);
    benchmark::DoNotOptimize(moments(std::span<const float>(e.data(), n_lp)));
    const std::span<const float> lp(e.data(), n_lp);
    const MedResult mr = med.design(lp, mp, y);
    const std::span<const float> med_out(y.data(), n_lp - kMedLength + 1);
    benchmark::DoNotOptimize(mr);
    const BandChoice band = kg.compute(med_out);
    env.squared_envelope_spectrum(med_out, ses, band.band, sq);
    spec.amplitude(x, raw_spec);
    spec.amplitude(std::span<const float>(sq.data(), med_out.size()), env_spec);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KernelChain)->Unit(benchmark::kMillisecond);

// ---- baseline -------------------------------------------------------------------------------
void BM_BaselineLpFit(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(baseline::ar_fit(window(), kOrder));
}
BENCHMARK(BM_BaselineLpFit)->Unit(benchmark::kMillisecond);

void BM_BaselineLpFilter(benchmark::State& st) {
  const auto a = baseline::ar_fit(window(), kOrder);
  for (auto _ : st) benchmark::DoNotOptimize(baseline::ar_filter(window(), a));
}
BENCHMARK(BM_BaselineLpFilter)->Unit(benchmark::kMillisecond);

void BM_BaselineMed(benchmark::State& st) {
  const auto e = baseline::ar_filter(window(), baseline::ar_fit(window(), kOrder));
  for (auto _ : st) benchmark::DoNotOptimize(baseline::med(e, kMedLength, kMedIterations));
}
BENCHMARK(BM_BaselineMed)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_BaselineKurtogram(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(baseline::kurtogram(window(), kLevels));
}
BENCHMARK(BM_BaselineKurtogram)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_BaselineSquaredEnvelopeSpectrum(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(baseline::squared_envelope_spectrum(window(), 0.25, 0.375));
}
BENCHMARK(BM_BaselineSquaredEnvelopeSpectrum)->Unit(benchmark::kMillisecond);

void BM_BaselineAmplitudeSpectrum(benchmark::State& st) {
  for (auto _ : st) benchmark::DoNotOptimize(baseline::amplitude_spectrum(window()));
}
BENCHMARK(BM_BaselineAmplitudeSpectrum)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
