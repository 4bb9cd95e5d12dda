// SPDX-License-Identifier: Apache-2.0
// Why the healthy, noise-free virtual gearbox shows a comb at n·BPFI^c and an impulsive
// linear-prediction residual (docs/model.md, "Why a healthy planet bearing shows lines at BPFI^c"):
// the balls entering and leaving the load zone (eq. 1: k_b δ^1.5 only where δ > 0). These tests pin
// the three facts the finding rests on: the lines and the residual's kurtosis do not depend on the
// RK4 step (not numerics), zero clearance keeps them (not clearance impacts), and a preload that
// keeps every ball loaded removes them (the load-zone edges are the cause).
#include "model/gearbox_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "sim_helpers.hpp"
#include "spectrum_helpers.hpp"

using namespace torsion::model;
using namespace torsion::model::testing;

namespace {
constexpr double kSeconds = 2.0;
constexpr int kLpOrder = 100;  // torsion-analyze's default AR order

// The shipped gearbox (what torsion-sim runs), with the tests' shorter start-up.
GearboxConfig shipped() {
  GearboxConfig c = load_gearbox_config(std::string(TORSION_SOURCE_DIR) + "/configs/paper-gearbox.json");
  c.simulation.settle_s = 0.3;
  return c;
}

// Linear-prediction residual: AR(order) fitted by Yule-Walker (biased autocorrelation,
// Levinson-Durbin), e[n] = x[n] - sum_k a_k x[n-k]. Written out so the test does not depend on dsp.
std::vector<double> lp_residual(const std::vector<double>& in, int order) {
  const std::size_t n = in.size(), p = static_cast<std::size_t>(order);
  double mean = 0;
  for (double v : in) mean += v;
  mean /= static_cast<double>(n);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = in[i] - mean;
  std::vector<double> r(p + 1, 0.0);
  for (std::size_t k = 0; k <= p; ++k) {
    for (std::size_t i = k; i < n; ++i) r[k] += x[i] * x[i - k];
    r[k] /= static_cast<double>(n);
  }
  std::vector<double> a(p + 1, 0.0), prev(p + 1, 0.0);  // a[1..m]: x[n] ≈ sum a_k x[n-k]
  double err = r[0];
  for (std::size_t m = 1; m <= p; ++m) {
    double acc = r[m];
    for (std::size_t k = 1; k < m; ++k) acc -= a[k] * r[m - k];
    const double refl = acc / err;
    prev = a;
    a[m] = refl;
    for (std::size_t k = 1; k < m; ++k) a[k] = prev[k] - refl * prev[m - k];
    err *= 1 - refl * refl;
  }
  std::vector<double> e;
  e.reserve(n - p);
  for (std::size_t i = p; i < n; ++i) {
    double pred = 0;
    for (std::size_t k = 1; k <= p; ++k) pred += a[k] * x[i - k];
    e.push_back(x[i] - pred);
  }
  return e;
}

struct Reading {
  double line[4] = {0, 0, 0, 0};  // amplitude (rad/s) of the raw IAS at 1..4 × BPFI^c
  double lp_kurtosis = 0;         // kurtosis of the AR(100) residual
  double step_s = 0;
  double bpfi_hz = 0;
};

Reading read(GearboxConfig c, double step_factor = 1.0) {
  if (step_factor != 1.0) {
    const GearboxSimulator probe(c);  // the step the modes choose for this configuration
    c.simulation.time_step_s = probe.stats().time_step_s * step_factor;
  }
  const Run run = simulate(c, kSeconds);
  Reading r;
  r.step_s = run.stats.time_step_s;
  r.bpfi_hz = run.f.bearing.bpfi_hz;
  const Spectrum s = amplitude_spectrum(run.speed, run.fs);
  for (int n = 1; n <= 4; ++n) r.line[n - 1] = s.peak(n * r.bpfi_hz, 1.5);
  r.lp_kurtosis = kurtosis(lp_residual(run.speed, kLpOrder));
  return r;
}

void print(const char* name, const Reading& r) {
  std::printf("[ %-28s] h = %.3e s  BPFI^c = %.2f Hz  lines 1-4x: %.3e %.3e %.3e %.3e rad/s  LP kurtosis %.2f\n", name,
              r.step_s, r.bpfi_hz, r.line[0], r.line[1], r.line[2], r.line[3], r.lp_kurtosis);
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }
}  // namespace

// Not numerics: a fixed-step artefact of the δ^1.5 law switching on inside a step would change with
// the step; the comb's amplitudes agree to 1e-3 between the chosen step and a quarter of it.
TEST(HealthyBpfiLines, LineAmplitudesDoNotDependOnTheRk4Step) {
  const Reading a = read(shipped());
  const Reading b = read(shipped(), 0.25);
  print("default step", a);
  print("step / 4", b);
  ASSERT_GT(a.step_s, 3e-5);
  EXPECT_GT(a.line[0], 1e-4) << "the healthy comb at BPFI^c is expected to be there";
  for (int n = 0; n < 4; ++n) EXPECT_LT(rel(a.line[n], b.line[n]), 0.01) << n + 1 << " x BPFI^c";
}

// The impulsiveness of the LP residual is not numerical either. With constant mesh stiffness
// (the bearing alone; the trapezoidal mesh's 5 % ramps add a step-dependent part at the default
// step) it is impulsive and the same at a quarter of the step.
TEST(HealthyBpfiLines, LpResidualKurtosisDoesNotDependOnTheRk4Step) {
  auto c = shipped();
  c.mesh.model = MeshStiffnessModel::constant;
  const Reading a = read(c);
  const Reading b = read(c, 0.25);
  print("constant mesh", a);
  print("constant mesh, step / 4", b);
  EXPECT_GT(a.lp_kurtosis, 10.0);
  EXPECT_LT(rel(a.lp_kurtosis, b.lp_kurtosis), 0.05);
  EXPECT_LT(rel(a.line[0], b.line[0]), 0.01);
}

// Not clearance impacts: with zero clearance half the balls still enter and leave contact, and the
// comb and the impulsive residual stay. A preload that keeps all 8 balls loaded (c = -20 µm; the
// least loaded ball is then still ~13 µm deep) removes both: the lines fall by > 60 dB and the
// residual is no longer impulsive. Read at a quarter of the step: with no ball edges left, the
// trapezoidal mesh's ramps leave a step-dependent residual at the default step (kurtosis ~6).
TEST(HealthyBpfiLines, LinesComeFromBallsEnteringAndLeavingTheLoadZone) {
  auto c = shipped();
  const Reading base = read(c, 0.25);
  c.bearing.radial_clearance_m = 0.0;
  const Reading zero = read(c, 0.25);
  c.bearing.radial_clearance_m = -20e-6;
  const Reading preload = read(c, 0.25);
  print("clearance 5 um, step / 4", base);
  print("clearance 0, step / 4", zero);
  print("preload 20 um, step / 4", preload);
  EXPECT_GT(base.lp_kurtosis, 6.0);
  EXPECT_GT(zero.lp_kurtosis, 6.0);
  EXPECT_GT(zero.line[0], 0.2 * base.line[0]);
  EXPECT_LT(preload.line[0], 1e-3 * base.line[0]);
  EXPECT_LT(preload.line[2], 1e-3 * base.line[2]);
  EXPECT_LT(preload.lp_kurtosis, 4.5);
}
