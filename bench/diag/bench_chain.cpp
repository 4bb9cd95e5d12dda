// SPDX-License-Identifier: Apache-2.0
// The full diagnostic chain (LP order 100, MED 30 taps x 30 iterations, fast kurtogram, envelope,
// families) on a 65,536-sample window, its stages, and a straightforward implementation of the
// same steps (direct-form FIR, direct correlations, FFT plans made per call) for the ratio.
// Target (issue 4): >= 2.2 M samples/s per core with 50 % overlap, i.e. <= 14.9 ms per window.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include <fftw3.h>
#include <Eigen/Dense>

#include "diag/chain.hpp"
#include "diag/synthetic_signal.hpp"

using namespace torsion::diag;

namespace {

constexpr std::size_t kWindow = 65536;
constexpr double kFs = 20000.0;

MachineConfig paper_planet_bearing() {
  MachineConfig m;
  m.rotating_race = RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.carrier_speed_hz = 27.5 / (2 * std::numbers::pi);
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  return m;
}

std::vector<float> window() {
  const MachineConfig m = paper_planet_bearing();
  const FamilySet f = expected_families(m, m.nominal_reference_hz());
  SyntheticSignal s;
  s.sample_rate_hz = kFs;
  s.offset = 27.5;
  s.fault_hz = f.specs[0].fundamental_hz;
  s.resonance_hz = 5000;
  s.mesh_hz = 99 * m.nominal_reference_hz();
  s.mesh_amplitude = 2;
  s.noise_rms = 0.2;
  std::vector<float> x(kWindow);
  synthesize(s, x);
  return x;
}

ChainParams bench_params() {
  ChainParams p;  // defaults: LP 100 per window, MED 30 x 30, kurtogram, envelope, families
  p.lp.order = 100;
  p.med.filter_length = 30;
  p.med.max_iterations = 30;
  p.med.tolerance = 0.0;  // always run all 30 iterations: the worst case
  return p;
}

void BM_ChainFull(benchmark::State& state) {
  const auto x = window();
  const MachineConfig m = paper_planet_bearing();
  Chain chain(bench_params(), m, kWindow, kFs);
  const WindowContext ctx{kFs, 0, m.nominal_reference_hz(), 0};
  StageTimes sum{};
  std::int64_t n = 0;
  for (auto _ : state) {
    const WindowResult& r = chain.analyze(x, ctx);
    benchmark::DoNotOptimize(r.diagnosis.state);
    sum.lp_s += r.times.lp_s;
    sum.med_s += r.times.med_s;
    sum.band_s += r.times.band_s;
    sum.envelope_s += r.times.envelope_s;
    sum.families_s += r.times.families_s;
    sum.spectra_s += r.times.spectra_s;
    sum.checks_s += r.times.checks_s;
    ++n;
  }
  const double k = 1e3 / static_cast<double>(std::max<std::int64_t>(n, 1));
  state.counters["checks_ms"] = sum.checks_s * k;
  state.counters["lp_ms"] = sum.lp_s * k;
  state.counters["med_ms"] = sum.med_s * k;
  state.counters["band_ms"] = sum.band_s * k;
  state.counters["envelope_ms"] = sum.envelope_s * k;
  state.counters["families_ms"] = sum.families_s * k;
  state.counters["spectra_ms"] = sum.spectra_s * k;
  // 50 % overlap: each window brings kWindow / 2 new samples.
  state.counters["samples_per_s_50pct"] =
      benchmark::Counter(static_cast<double>(kWindow / 2), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ChainFull)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// ---- the straightforward implementation -------------------------------------------------------

double kurt(const std::vector<double>& y) {
  double m = 0;
  for (double v : y) m += v;
  m /= static_cast<double>(y.size());
  double m2 = 0, m4 = 0;
  for (double v : y) {
    const double d = (v - m) * (v - m);
    m2 += d;
    m4 += d * d;
  }
  m2 /= static_cast<double>(y.size());
  m4 /= static_cast<double>(y.size());
  return m4 / (m2 * m2);
}

// Direct-form FIR, valid part.
std::vector<double> fir(const std::vector<double>& x, const std::vector<double>& h) {
  std::vector<double> y(x.size() - h.size() + 1);
  for (std::size_t n = 0; n < y.size(); ++n) {
    double s = 0;
    for (std::size_t k = 0; k < h.size(); ++k) s += h[k] * x[n + h.size() - 1 - k];
    y[n] = s;
  }
  return y;
}

std::vector<std::complex<double>> fft(std::vector<std::complex<double>> a, int sign) {
  std::vector<std::complex<double>> out(a.size());
  fftw_plan p = fftw_plan_dft_1d(static_cast<int>(a.size()), reinterpret_cast<fftw_complex*>(a.data()),
                                 reinterpret_cast<fftw_complex*>(out.data()), sign, FFTW_ESTIMATE);
  fftw_execute(p);
  fftw_destroy_plan(p);  // plan per call
  return out;
}

std::vector<double> straightforward(const std::vector<float>& xf, const MachineConfig& m) {
  const std::size_t n = xf.size();
  std::vector<double> x(xf.begin(), xf.end());
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  for (double& v : x) v -= mean;
  // AR(100), Yule-Walker: direct autocorrelation, Levinson.
  const int p = 100;
  std::vector<double> r(p + 1);
  for (int k = 0; k <= p; ++k) {
    double s = 0;
    for (std::size_t i = static_cast<std::size_t>(k); i < n; ++i) s += x[i] * x[i - k];
    r[static_cast<std::size_t>(k)] = s / static_cast<double>(n);
  }
  std::vector<double> a(p + 1, 0.0), tmp(p + 1);
  a[0] = 1;
  double err = r[0];
  for (int i = 1; i <= p; ++i) {
    double acc = r[static_cast<std::size_t>(i)];
    for (int j = 1; j < i; ++j) acc += a[static_cast<std::size_t>(j)] * r[static_cast<std::size_t>(i - j)];
    const double kk = -acc / err;
    tmp = a;
    for (int j = 1; j < i; ++j) a[static_cast<std::size_t>(j)] = tmp[static_cast<std::size_t>(j)] + kk * tmp[static_cast<std::size_t>(i - j)];
    a[static_cast<std::size_t>(i)] = kk;
    err *= 1 - kk * kk;
  }
  const std::vector<double> e = fir(x, a);
  // MED 30 x 30 (Wiggins): Toeplitz system solved each iteration.
  const int L = 30;
  Eigen::MatrixXd R(L, L);
  std::vector<double> re(L);
  for (int k = 0; k < L; ++k) {
    double s = 0;
    for (std::size_t i = static_cast<std::size_t>(k); i < e.size(); ++i) s += e[i] * e[i - k];
    re[static_cast<std::size_t>(k)] = s;
  }
  for (int i = 0; i < L; ++i)
    for (int j = 0; j < L; ++j) R(i, j) = re[static_cast<std::size_t>(std::abs(i - j))];
  std::vector<double> f(L, 0.0);
  f[L / 2] = 1;
  std::vector<double> y;
  for (int it = 0; it < 30; ++it) {
    y = fir(e, f);
    Eigen::VectorXd b(L);
    double s2 = 0, s4 = 0;
    for (double v : y) s2 += v * v, s4 += v * v * v * v;
    for (int k = 0; k < L; ++k) {
      double s = 0;
      for (std::size_t i = 0; i < y.size(); ++i) s += y[i] * y[i] * y[i] * e[i + L - 1 - static_cast<std::size_t>(k)];
      b(k) = s * s2 / s4;
    }
    Eigen::VectorXd fn = R.ldlt().solve(b);
    fn.normalize();
    for (int k = 0; k < L; ++k) f[static_cast<std::size_t>(k)] = fn(k);
  }
  // Kurtogram (binary levels 1..7): band envelopes by masking the spectrum, one FFT plan per band.
  std::vector<std::complex<double>> X(y.begin(), y.end());
  X = fft(X, FFTW_FORWARD);
  double best = -1e300, lo = 0, hi = 0.5;
  for (int level = 1; level <= 7; ++level) {
    const int bands = 1 << level;
    for (int b = 0; b < bands; ++b) {
      const double l = 0.5 * b / bands, h = 0.5 * (b + 1) / bands;
      std::vector<std::complex<double>> Z(X.size(), 0.0);
      for (std::size_t k = 0; k < X.size() / 2; ++k) {
        const double fk = static_cast<double>(k) / static_cast<double>(X.size());
        if (fk >= l && fk < h) Z[k] = 2.0 * X[k];
      }
      const auto z = fft(Z, FFTW_BACKWARD);
      double m2 = 0, m4 = 0;
      for (const auto& c : z) {
        const double e2 = std::norm(c);
        m2 += e2;
        m4 += e2 * e2;
      }
      m2 /= static_cast<double>(z.size());
      m4 /= static_cast<double>(z.size());
      const double sk = m4 / (m2 * m2) - 2;
      if (sk > best) best = sk, lo = l, hi = h;
    }
  }
  // Squared envelope of the chosen band and its spectrum.
  std::vector<std::complex<double>> Z(X.size(), 0.0);
  for (std::size_t k = 0; k < X.size() / 2; ++k) {
    const double fk = static_cast<double>(k) / static_cast<double>(X.size());
    if (fk >= lo && fk < hi) Z[k] = 2.0 * X[k];
  }
  const auto z = fft(Z, FFTW_BACKWARD);
  std::vector<std::complex<double>> env(z.size());
  for (std::size_t i = 0; i < z.size(); ++i) env[i] = std::norm(z[i]);
  const auto S = fft(env, FFTW_FORWARD);
  std::vector<double> amp(S.size() / 2 + 1);
  for (std::size_t k = 0; k < amp.size(); ++k) amp[k] = std::abs(S[k]);
  // Families: read the expected harmonics directly.
  const FamilySet fam = expected_families(m, m.nominal_reference_hz());
  std::vector<double> out = {kurt(e), kurt(y)};
  const double bin = kFs / static_cast<double>(S.size());
  for (std::size_t i = 0; i < fam.count; ++i) {
    double s = 0;
    for (int h = 1; h <= 8; ++h) {
      const auto k = static_cast<std::size_t>(std::lround(h * fam.specs[i].fundamental_hz / bin));
      if (k < amp.size()) s += amp[k];
    }
    out.push_back(s);
  }
  return out;
}

void BM_Straightforward(benchmark::State& state) {
  const auto x = window();
  const MachineConfig m = paper_planet_bearing();
  for (auto _ : state) benchmark::DoNotOptimize(straightforward(x, m));
  state.counters["samples_per_s_50pct"] =
      benchmark::Counter(static_cast<double>(kWindow / 2), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Straightforward)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
