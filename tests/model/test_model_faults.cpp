// SPDX-License-Identifier: Apache-2.0
// Seeded planet-bearing faults leave their signatures in the carrier IAS (Section 4.2): read with
// a squared-envelope spectrum written here on FFTW, compared against the healthy gearbox.
#include "model/gearbox_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_helpers.hpp"
#include "spectrum_helpers.hpp"

using namespace torsion::model;
using namespace torsion::model::testing;

namespace {
constexpr double kSeconds = 2.0;
constexpr double kBandLo = 200.0, kBandHi = 4000.0;

struct Case {
  Run run;
  Spectrum env;
};

Case run_case(const std::vector<SpallConfig>& spalls, SlipModel slip = SlipModel::none) {
  auto c = test_config();
  c.faults.spalls = spalls;
  c.faults.slip.model = slip;
  Case k;
  k.run = simulate(c, kSeconds, 11);
  k.env = amplitude_spectrum(squared_envelope(k.run.speed, k.run.fs, kBandLo, kBandHi), k.run.fs);
  return k;
}

const Case& healthy() {
  static const Case h = run_case({});
  return h;
}

void report(const char* name, const Case& k) {
  std::printf("%s: raw IAS kurtosis %.3f, mean %.4f rad/s\n", name, kurtosis(k.run.speed), k.run.mean);
}
}  // namespace

TEST(ModelFaults, InnerRaceSpallShowsBpfiHarmonicsInTheEnvelope) {
  const auto inner = run_case({default_spall(FaultKind::inner_race, 1)});
  const auto& h = healthy();
  report("healthy", h);
  report("inner", inner);
  const double bpfi = inner.run.f.bearing.bpfi_hz;  // ≈ 50.8 Hz
  EXPECT_NEAR(bpfi, 50.8, 0.5);
  for (int n = 1; n <= 2; ++n) {
    const double f = n * bpfi;
    const double p = inner.env.peak(f, 1.0), ph = h.env.peak(f, 1.0), fl = inner.env.floor(f, 15.0, 2.5);
    std::printf("  %d x BPFI %.2f Hz: %.3e (healthy %.3e, floor %.3e)\n", n, f, p, ph, fl);
    EXPECT_GT(p / fl, 10.0) << n << " x BPFI";
    EXPECT_GT(p / ph, 5.0) << n << " x BPFI";
  }
}

TEST(ModelFaults, OuterRaceSpallShowsBpfoWithOuterRaceAndCageSidebands) {
  const auto outer = run_case({default_spall(FaultKind::outer_race, 1)});
  const auto& h = healthy();
  report("outer", outer);
  const auto& b = outer.run.f.bearing;
  const double bpfo = b.bpfo_hz, fo = outer.run.f.planet_rel_carrier_hz, fcg = b.cage_hz;
  EXPECT_NEAR(bpfo, 38.1, 0.5);
  // The outer-race defect turns with the planet through the load zone: the BPFO comb is modulated at
  // f_o^c, so the family n·BPFO ± l·f_o^c carries the energy.
  double family = 0, family_h = 0;
  for (int n = 1; n <= 3; ++n)
    for (int l = -1; l <= 1; ++l) {
      family += outer.env.peak(n * bpfo + l * fo, 0.8);
      family_h += h.env.peak(n * bpfo + l * fo, 0.8);
    }
  std::printf("  family sum %.3e (healthy %.3e)\n", family, family_h);
  EXPECT_GT(family / family_h, 5.0);
  const double side = std::max(outer.env.peak(bpfo - fo, 0.8), outer.env.peak(bpfo + fo, 0.8));
  EXPECT_GT(side / outer.env.floor(bpfo, 20.0, 14.0), 5.0) << "BPFO ± f_o^c sideband";
  const double cage_side = std::max(outer.env.peak(bpfo - fo - fcg, 0.6), outer.env.peak(bpfo + fo + fcg, 0.6)) +
                           std::max(outer.env.peak(bpfo - fcg, 0.6), outer.env.peak(bpfo + fcg, 0.6));
  EXPECT_GT(cage_side / h.env.peak(bpfo + fcg, 0.6), 3.0) << "f_cg^c sidebands";
}

TEST(ModelFaults, BallSpallShowsBsfWithEvenHarmonicsOfTheSpinStrongest) {
  const auto ball = run_case({default_spall(FaultKind::ball, 1)});
  const auto& h = healthy();
  report("ball", ball);
  const double fb = ball.run.f.bearing.ball_spin_hz, bsf = ball.run.f.bearing.bsf_hz;  // 2 f_b ≈ 76.2 Hz
  EXPECT_NEAR(bsf, 76.2, 0.8);
  const double fcg = ball.run.f.bearing.cage_hz;
  // The spall strikes both races once per spin: the comb of f_b with the even members (n·BSF) strongest.
  // The struck ball revolves with the cage through the load zone: lines at n·BSF ± k·f_cg^c.
  auto family = [&](const Spectrum& s, double f) { return s.peak(f, 0.6) + s.peak(f - fcg, 0.6) + s.peak(f + fcg, 0.6); };
  const double even = family(ball.env, bsf) + family(ball.env, 2 * bsf);
  const double odd = family(ball.env, fb) + family(ball.env, 3 * fb);
  std::printf("  BSF family %.3e, 2 BSF %.3e, odd f_b %.3e (healthy BSF %.3e)\n", family(ball.env, bsf),
              family(ball.env, 2 * bsf), odd, family(h.env, bsf));
  EXPECT_GT(even, odd);
  EXPECT_GT(family(ball.env, bsf) / family(h.env, bsf), 5.0);
}

TEST(ModelFaults, SlipAndSeveralFaultsAtOnceRunOnAnyPlanet) {
  auto slip = run_case({}, SlipModel::jitter);
  report("slip", slip);
  auto memory = run_case({}, SlipModel::memory);
  report("slip-memory", memory);
  SpallConfig a = default_spall(FaultKind::inner_race, 2);
  SpallConfig b = default_spall(FaultKind::outer_race, 3);
  b.depth_m = 5e-5;
  const auto both = run_case({a, b}, SlipModel::jitter);
  report("inner(2)+outer(3)+slip", both);
  const auto& h = healthy();
  // Slip spreads the ball-pass lines: the healthy 3 x BPFI line loses height.
  const double l3 = 3 * h.run.f.bearing.bpfi_hz;
  EXPECT_LT(slip.env.peak(l3, 0.6), h.env.peak(l3, 0.6));
  // Both faults show: BPFI from planet 2's inner race, BPFO family from planet 3's outer race.
  EXPECT_GT(both.env.peak(both.run.f.bearing.bpfi_hz, 1.0) / h.env.peak(h.run.f.bearing.bpfi_hz, 1.0), 5.0);
  EXPECT_NEAR(both.run.mean / h.run.mean, 1.0, 1e-3);
}
