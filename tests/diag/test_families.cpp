// SPDX-License-Identifier: Apache-2.0
// Fault families, local floor, SNR and the classifier, against naive implementations and hand
// computations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "diag/classifier.hpp"
#include "diag/families.hpp"
#include "model/kinematics.hpp"

using namespace torsion;
using namespace torsion::diag;

namespace {

MachineConfig paper_planet_bearing() {
  MachineConfig m;
  m.rotating_race = RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.carrier_speed_hz = 27.5 / (2 * std::numbers::pi);
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  return m;  // bearing defaults: the paper's Table B2 planet bearing
}

MachineConfig cwru_drive_end() {
  MachineConfig m;
  m.rotating_race = RotatingRace::inner;
  m.shaft_speed_hz = 1797.0 / 60.0;
  m.bearing = {9, 0.3126 * 0.0254, 1.537 * 0.0254, 0.0};
  return m;
}

// Naive median of a[lo, hi) without [ex_lo, ex_hi): copy and sort.
float naive_floor(const std::vector<float>& a, std::size_t lo, std::size_t hi, std::size_t ex_lo, std::size_t ex_hi) {
  std::vector<float> v;
  for (std::size_t k = lo; k < std::min(hi, a.size()); ++k)
    if (k < ex_lo || k >= ex_hi) v.push_back(a[k]);
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0f : v[v.size() / 2];
}

}  // namespace

TEST(Families, PlanetBearingInCarrierFrameMatchesPaper) {
  const FamilySet s = expected_families(paper_planet_bearing(), 27.5 / (2 * std::numbers::pi));
  ASSERT_EQ(s.count, 5u);
  EXPECT_EQ(s.specs[0].kind, FamilyKind::inner_race);
  EXPECT_NEAR(s.specs[0].fundamental_hz, 50.79, 0.01);  // eq. 38
  EXPECT_EQ(s.specs[0].mod1_hz, 0.0);                   // inner race fixed in the carrier frame
  EXPECT_NEAR(s.specs[1].fundamental_hz, 38.09, 0.01);  // eq. 37
  EXPECT_NEAR(s.specs[1].mod1_hz, 11.110, 0.002);       // f_o^c
  EXPECT_NEAR(s.specs[1].mod2_hz, 6.349, 0.002);        // f_cg^c
  EXPECT_TRUE(s.specs[1].cross_terms);
  EXPECT_NEAR(s.specs[2].fundamental_hz, 76.18, 0.02);  // eq. 39
  EXPECT_NEAR(s.specs[2].mod1_hz, 6.349, 0.002);
  EXPECT_FLOAT_EQ(s.specs[2].odd_weight, 0.5f);
}

TEST(Families, FixedAxisBearingUsesRotatingInnerRace) {
  const MachineConfig m = cwru_drive_end();
  const FamilySet s = expected_families(m, m.shaft_speed_hz);
  const auto f = model::fixed_axis_bearing_frequencies(m.bearing, m.shaft_speed_hz);
  EXPECT_NEAR(s.specs[0].fundamental_hz / m.shaft_speed_hz, 5.4152, 1e-3);  // data/README.md
  EXPECT_NEAR(s.specs[1].fundamental_hz / m.shaft_speed_hz, 3.5848, 1e-3);
  EXPECT_DOUBLE_EQ(s.specs[2].fundamental_hz, f.bsf_hz);
  EXPECT_DOUBLE_EQ(s.specs[0].mod1_hz, m.shaft_speed_hz);  // inner defect turns through the load zone
  EXPECT_EQ(s.specs[1].mod1_hz, 0.0);                      // outer defect stays in it
  EXPECT_DOUBLE_EQ(s.specs[3].fundamental_hz, f.cage_hz);
  EXPECT_DOUBLE_EQ(s.specs[4].fundamental_hz, m.shaft_speed_hz);
}

TEST(Families, NoSpeedNoFamilies) { EXPECT_EQ(expected_families(cwru_drive_end(), 0.0).count, 0u); }

TEST(Families, LocalFloorEqualsSortedMedian) {
  std::vector<float> a(5000);
  unsigned s = 12345;
  for (auto& v : a) {
    s = s * 1103515245u + 12345u;
    v = static_cast<float>((s >> 8) % 10000) / 100.0f;
  }
  std::vector<float> scratch(6000);
  for (std::size_t lo : {1u, 100u, 4000u}) {
    for (std::size_t w : {10u, 333u, 2000u}) {
      const std::size_t hi = lo + w, c = lo + w / 2;
      EXPECT_EQ(local_floor(a, lo, hi, c - 2, c + 3, scratch), naive_floor(a, lo, hi, c - 2, c + 3))
          << lo << " " << w;
    }
  }
}

// A flat floor with a comb of lines: SNRs and found frequencies against hand values.
TEST(Families, EvaluateReadsCombAndSidebands) {
  const double bin = 0.25;
  std::vector<float> a(40000, 1.0f);
  const double f0 = 101.3, fm = 7.0;
  for (int n = 1; n <= 8; ++n) {
    a[static_cast<std::size_t>(std::lround(n * f0 / bin))] = 10.0f;                 // +20 dB
    a[static_cast<std::size_t>(std::lround((n * f0 + fm) / bin))] = std::sqrt(10.0f);  // +10 dB
    a[static_cast<std::size_t>(std::lround((n * f0 - fm) / bin))] = std::sqrt(10.0f);
  }
  FamilySpec spec;
  spec.kind = FamilyKind::inner_race;
  spec.fundamental_hz = 100.0;  // 1.3 % off: found by the comb search
  spec.mod1_hz = fm * 100.0 / f0;
  FamilyParams p;
  p.harmonics = 8;
  p.sidebands = 1;
  std::vector<float> scratch(floor_scratch_size(100.0, bin, p));
  const FamilyResult r = evaluate_family(spec, SpectrumView{a, bin}, p, 25.0, 5000.0, scratch);
  ASSERT_TRUE(r.evaluated);
  EXPECT_NEAR(r.found_hz, f0, bin);
  EXPECT_EQ(r.harmonics, 8);
  EXPECT_EQ(r.harmonics_found, 8);
  for (int n = 0; n < 8; ++n) EXPECT_NEAR(r.harmonic_snr_db[n], 20.0, 0.01);
  EXPECT_NEAR(r.snr_db, 20.0, 0.01);
  EXPECT_NEAR(r.sideband_snr_db, 10.0, 0.01);
  EXPECT_DOUBLE_EQ(r.expected_order, 4.0);
}

TEST(Families, HarmonicsStopAtBandEdge) {
  std::vector<float> a(8000, 1.0f);
  FamilySpec spec;
  spec.fundamental_hz = 100;
  FamilyParams p;
  p.harmonics = 10;
  std::vector<float> scratch(floor_scratch_size(100, 0.5, p));
  const FamilyResult r = evaluate_family(spec, SpectrumView{a, 0.5}, p, 10, 350.0, scratch);
  ASSERT_TRUE(r.evaluated);
  EXPECT_EQ(r.harmonics, 3);
  const FamilyResult none = evaluate_family(spec, SpectrumView{a, 0.5}, p, 10, 90.0, scratch);
  EXPECT_FALSE(none.evaluated);
}

namespace {
FamilyResult family(FamilyKind k, double f, std::initializer_list<float> snr, double sb = 0) {
  FamilyResult r;
  r.kind = k;
  r.evaluated = true;
  r.expected_hz = r.found_hz = f;
  r.harmonics = static_cast<std::uint8_t>(snr.size());
  std::size_t i = 0;
  double s = 0;
  for (float v : snr) {
    r.harmonic_snr_db[i++] = v;
    s += v;
  }
  r.snr_db = s / static_cast<double>(snr.size());
  r.sideband_snr_db = sb;
  return r;
}
}  // namespace

// The paper's planet bearing: BSF^c = 2 BPFO^c and 2 BSF^c = 3 BPFI^c, so a ball fault's lines are
// all outer-race lines. Explaining away must still tell them apart.
TEST(Classifier, PlanetBallAndOuterRaceAreToldApart) {
  const double bpfi = 50.79, bpfo = 38.09, bsf = 76.18;
  ClassifierParams cp;
  // Ball fault: lines at n BSF, even ones strong; odd BPFO harmonics empty.
  std::vector<FamilyResult> ball = {
      family(FamilyKind::inner_race, bpfi, {2, 2, 25, 2, 2, 25, 2, 2}),
      family(FamilyKind::outer_race, bpfo, {2, 20, 2, 28, 2, 20, 2, 28}),
      family(FamilyKind::ball, bsf, {20, 28, 20, 28, 20, 28, 20, 28}, 14),
      family(FamilyKind::race_rotation, 11.11, {1, 1, 1, 1, 1, 1, 1, 1})};
  const auto sb = fault_scores(ball, cp, 0.1);
  EXPECT_GT(sb[2], sb[1] + 6);
  EXPECT_EQ(decide(sb, cp).state, DiagnosisState::ball);
  // Outer-race fault: every BPFO harmonic, hence also every BSF line.
  std::vector<FamilyResult> outer = {
      family(FamilyKind::inner_race, bpfi, {2, 2, 25, 2, 2, 25, 2, 2}),
      family(FamilyKind::outer_race, bpfo, {28, 28, 28, 28, 28, 28, 28, 28}, 15),
      family(FamilyKind::ball, bsf, {28, 28, 28, 28, 28, 28, 28, 28}),
      family(FamilyKind::race_rotation, 11.11, {1, 1, 1, 1, 1, 1, 1, 1})};
  const auto so = fault_scores(outer, cp, 0.1);
  EXPECT_GT(so[1], so[2] + 6);
  EXPECT_EQ(decide(so, cp).state, DiagnosisState::outer_race);
}

// For any bearing the fixed race's comb is n_b x the cage speed (planet bearing: BPFI^c = 8 f_cg^c,
// BPFO^c = 6 f_cg^c, BSF^c = 12 f_cg^c). A spalled ball, modulated by the load zone once per cage
// turn, fills the whole f_cg^c lattice and so every BPFI^c line (figures of the virtual gearbox's
// ball case, 4 s window): the lattice claims the inner comb when its sidebands are about as strong
// and the cage line shows; a real inner-race comb stands above a weak lattice and keeps its score.
TEST(Classifier, CageLatticeClaimsTheFixedRaceComb) {
  const double cage = 6.372, bpfi = 8 * cage, bpfo = 6 * cage, bsf = 12 * cage;
  ClassifierParams cp;
  auto set = [&](double ball_sb, float cage_snr) {
    return std::vector<FamilyResult>{family(FamilyKind::inner_race, bpfi, {27, 28, 32, 25, 27, 29, 22, 26}),
                                     family(FamilyKind::outer_race, bpfo, {11, 32, 15, 32, 16, 30, 16, 29}, 6.7),
                                     family(FamilyKind::ball, bsf, {33, 32, 31, 30, 29, 24, 27, 31}, ball_sb),
                                     family(FamilyKind::cage, cage, {cage_snr, 3, 3, 3, 3, 3, 3, 3}),
                                     family(FamilyKind::race_rotation, 11.15, {1, 1, 1, 1, 1, 1, 1, 1})};
  };
  const auto ball = set(24.4, 80);  // snr_db of the cage family = mean of its harmonics: (80 + 21) / 8 > 10
  const auto sb = fault_scores(ball, cp, 0.15);
  EXPECT_EQ(decide(sb, cp).state, DiagnosisState::ball) << sb[0] << " " << sb[1] << " " << sb[2];
  EXPECT_GT(sb[2], sb[0] + 10);
  // Weak lattice (an inner-race fault): the comb keeps its score.
  const auto si = fault_scores(set(4.7, 80), cp, 0.15);
  EXPECT_EQ(decide(si, cp).state, DiagnosisState::inner_race);
  // No cage line: the lattice explains nothing.
  const auto sn = fault_scores(set(24.4, 3), cp, 0.15);
  EXPECT_EQ(decide(sn, cp).state, DiagnosisState::inner_race);
}

TEST(Classifier, SharedShaftHarmonicsDoNotMakeAFault) {
  // 2 BPFI within a bin of 11 x shaft (CWRU): even harmonics on shaft lines only.
  const double shaft = 29.95, bpfi = 11.0 * shaft / 2.0;
  std::vector<FamilyResult> f = {family(FamilyKind::inner_race, bpfi, {3, 25, 3, 25, 3, 25, 3, 25}),
                                 family(FamilyKind::outer_race, 107.3, {3, 3, 3, 3, 3, 3, 3, 3}),
                                 family(FamilyKind::ball, 141.1, {3, 3, 3, 3, 3, 3, 3, 3}),
                                 family(FamilyKind::race_rotation, shaft, {25, 25, 25, 25, 25, 25, 25, 25})};
  ClassifierParams cp;
  const auto s = fault_scores(f, cp, 0.1);
  EXPECT_LT(s[0], cp.detect_db);
  EXPECT_EQ(decide(s, cp).state, DiagnosisState::healthy);
}

TEST(Classifier, DecideThresholdAndConfidence) {
  ClassifierParams cp;
  cp.detect_db = 12;
  EXPECT_EQ(decide({5, 3, 2}, cp).state, DiagnosisState::healthy);
  EXPECT_EQ(decide({20, 3, 2}, cp).state, DiagnosisState::inner_race);
  EXPECT_EQ(decide({3, 20, 2}, cp).state, DiagnosisState::outer_race);
  EXPECT_EQ(decide({3, 2, 20}, cp).state, DiagnosisState::ball);
  // Farther from the threshold, or a larger margin: more confident.
  EXPECT_GT(decide({30, 3, 2}, cp).confidence, decide({14, 3, 2}, cp).confidence);
  EXPECT_GT(decide({30, 3, 2}, cp).confidence, decide({30, 28, 2}, cp).confidence);
  EXPECT_GT(decide({0, 0, 0}, cp).confidence, decide({11, 0, 0}, cp).confidence);
  for (double v : {0.0, 11.9, 12.1, 50.0}) {
    const double c = decide({v, 0, 0}, cp).confidence;
    EXPECT_GE(c, 0.0);
    EXPECT_LE(c, 1.0);
  }
  // A baseline offset turns a high absolute score back into healthy.
  EXPECT_EQ(decide({20, 3, 2}, cp, {15, 0, 0}).state, DiagnosisState::healthy);
}
