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
  EXPECT_TRUE(s.specs[2].modulation_lines);  // the cage line itself is ball evidence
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

// The classifier on synthetic squared-envelope spectra: a floor with the lines a fault puts there,
// read by the real family reading and scored by fault_scores (docs/chain.md, "Diagnosis").
class Synthetic {
 public:
  Synthetic(const MachineConfig& m, double reference_hz, double bin_hz = 0.1, double max_hz = 2500.0)
      : set_(expected_families(m, reference_hz)), bin_(bin_hz), a_(static_cast<std::size_t>(max_hz / bin_hz)) {
    unsigned state = 7;  // a floor that varies like a real one: 1 +- 0.3, deterministic
    for (auto& v : a_) {
      state = state * 1103515245u + 12345u;
      v = 1.0f + 0.3f * (static_cast<float>((state >> 8) % 1000) / 500.0f - 1.0f);
    }
  }
  void line(double hz, double snr_db) {
    const auto k = static_cast<std::size_t>(std::lround(hz / bin_));
    if (k > 0 && k < a_.size()) a_[k] = std::max(a_[k], static_cast<float>(std::pow(10.0, snr_db / 20.0)));
  }
  const FamilySet& set() const { return set_; }
  FaultEvidence scores(const ClassifierParams& cp = {}) {
    FamilyParams fp;
    std::vector<float> scratch(floor_scratch_size(0, 0, fp));
    std::vector<FamilyResult> res(set_.count);
    std::vector<FamilyLines> lines(set_.count);
    const double max_hz = bin_ * static_cast<double>(a_.size() - 1);
    for (std::size_t i = 0; i < set_.count; ++i)
      res[i] = evaluate_family(set_.specs[i], SpectrumView{a_, bin_}, fp, set_.reference_hz, max_hz, scratch, &lines[i]);
    std::vector<LineReading> work(kFaultKinds * kMaxFamilyLines);
    return fault_scores(res, lines, set_.race_hz, cp, fp.snr_clip_db, bin_, work);
  }

 private:
  FamilySet set_;
  double bin_;
  std::vector<float> a_;
};

DiagnosisState verdict(const FaultEvidence& e) { return diagnose(e, ClassifierParams{}).state; }

}  // namespace

// The paper's planet bearing: f_b^c = BPFO^c, so every ball harmonic is an outer-race harmonic
// and the two are told apart by what modulates them: the cage (ball) or the outer race's own turn.
TEST(Classifier, PlanetBallAndOuterRaceAreToldApartByTheirModulation) {
  const MachineConfig m = paper_planet_bearing();
  const double fc = m.gearbox.carrier_speed_hz;
  {
    Synthetic sp(m, fc);
    const auto& f = sp.set();
    const double bsf = f.specs[2].fundamental_hz, cage = f.cage_hz;
    for (int n = 1; n <= 8; ++n) {
      sp.line(n * bsf, 26);
      for (int k = 1; k <= 3; ++k) {
        sp.line(n * bsf + k * cage, 18);
        sp.line(n * bsf - k * cage, 18);
      }
    }
    for (int k = 1; k <= 3; ++k) sp.line(k * cage, 20);
    const FaultEvidence e = sp.scores();
    EXPECT_EQ(verdict(e), DiagnosisState::ball) << e.scores_db[0] << " " << e.scores_db[1] << " " << e.scores_db[2];
    EXPECT_GT(e.scores_db[2], e.scores_db[1] + 6);
  }
  {
    Synthetic sp(m, fc);
    const auto& f = sp.set();
    const double bpfo = f.specs[1].fundamental_hz, fo = f.race_hz;
    for (int n = 1; n <= 8; ++n) {
      sp.line(n * bpfo, 26);
      for (int l = 1; l <= 2; ++l) {
        sp.line(n * bpfo + l * fo, 22);
        sp.line(n * bpfo - l * fo, 22);
      }
    }
    const FaultEvidence e = sp.scores();
    EXPECT_EQ(verdict(e), DiagnosisState::outer_race) << e.scores_db[0] << " " << e.scores_db[1] << " " << e.scores_db[2];
    EXPECT_GT(e.scores_db[1], e.scores_db[2] + 6);
  }
}

// BPFI^c = n_b f_cg^c: a spalled ball's cage lattice fills every BPFI^c line, and an inner-race
// fault is told from it by the lattice lines between the BPFI^c lines, which only the ball fills.
TEST(Classifier, InnerRaceCombIsNotTakenForTheBallsCageLattice) {
  const MachineConfig m = paper_planet_bearing();
  const double fc = m.gearbox.carrier_speed_hz;
  Synthetic inner(m, fc);
  const double bpfi = inner.set().specs[0].fundamental_hz;
  for (int n = 1; n <= 8; ++n) inner.line(n * bpfi, 24);
  const FaultEvidence ei = inner.scores();
  EXPECT_EQ(verdict(ei), DiagnosisState::inner_race) << ei.scores_db[0] << " " << ei.scores_db[2];
  Synthetic ball(m, fc);
  const double cage = ball.set().cage_hz;
  for (int k = 1; k <= 100; ++k) ball.line(k * cage, 20);  // the whole lattice, BPFI^c lines included
  const FaultEvidence eb = ball.scores();
  EXPECT_EQ(verdict(eb), DiagnosisState::ball) << eb.scores_db[0] << " " << eb.scores_db[2];
}

// CWRU 6205, inner race rotating: each fault with the evidence Randall & Antoni (2011) list.
TEST(Classifier, FixedAxisBearingFaultsAndTheirModulation) {
  const MachineConfig m = cwru_drive_end();
  const double fr = m.shaft_speed_hz;
  {
    Synthetic sp(m, fr);
    const double bpfi = sp.set().specs[0].fundamental_hz;
    for (int n = 1; n <= 8; ++n) {
      sp.line(n * bpfi, 24 - n);
      sp.line(n * bpfi + fr, 16);
      sp.line(n * bpfi - fr, 16);
    }
    const FaultEvidence e = sp.scores();
    EXPECT_EQ(verdict(e), DiagnosisState::inner_race) << e.scores_db[0];
  }
  {
    Synthetic sp(m, fr);
    const double bpfo = sp.set().specs[1].fundamental_hz;
    for (int n = 1; n <= 8; ++n) sp.line(n * bpfo, 26 - n);
    const FaultEvidence e = sp.scores();
    EXPECT_EQ(verdict(e), DiagnosisState::outer_race) << e.scores_db[1];
  }
  {
    // Ball: 2 x spin (the family's fundamental) with cage sidebands, and the cage line itself.
    Synthetic sp(m, fr);
    const double bsf = sp.set().specs[2].fundamental_hz, cage = sp.set().cage_hz;
    for (int n = 1; n <= 2; ++n) {
      sp.line(n * bsf, 16);
      sp.line(n * bsf + cage, 12);
      sp.line(n * bsf - cage, 12);
    }
    sp.line(cage, 14);
    const FaultEvidence e = sp.scores();
    EXPECT_EQ(verdict(e), DiagnosisState::ball) << e.scores_db[0] << " " << e.scores_db[1] << " " << e.scores_db[2];
  }
}

// The rotating race's comb (unbalance, looseness) is on every machine: it is nobody's evidence,
// even where a fault family's harmonic falls on it.
TEST(Classifier, ShaftHarmonicsDoNotMakeAFault) {
  const MachineConfig m = cwru_drive_end();
  Synthetic sp(m, m.shaft_speed_hz);
  for (int k = 1; k <= 60; ++k) sp.line(k * m.shaft_speed_hz, 30);
  const FaultEvidence e = sp.scores();
  EXPECT_EQ(verdict(e), DiagnosisState::healthy) << e.scores_db[0] << " " << e.scores_db[1] << " " << e.scores_db[2];
}

// A floor and nothing else scores near zero for every hypothesis.
TEST(Classifier, NoLinesNoFault) {
  Synthetic sp(cwru_drive_end(), cwru_drive_end().shaft_speed_hz);
  const FaultEvidence e = sp.scores();
  for (double v : e.scores_db) EXPECT_LT(v, 1.0);
  EXPECT_EQ(verdict(e), DiagnosisState::healthy);
}

// Every parameter of the score is the config's: a larger contrast weight lowers a score whose
// rival shows, a larger line_noise_db lowers the evidence of every line.
TEST(Classifier, ParametersComeFromTheConfig) {
  const MachineConfig m = cwru_drive_end();
  Synthetic sp(m, m.shaft_speed_hz);
  const double bpfo = sp.set().specs[1].fundamental_hz, bpfi = sp.set().specs[0].fundamental_hz;
  for (int n = 1; n <= 8; ++n) {
    sp.line(n * bpfo, 26);
    sp.line(n * bpfi, 12);
  }
  ClassifierParams cp;
  const FaultEvidence base = sp.scores(cp);
  EXPECT_GT(base.rival_db[1], 3.0);
  cp.contrast_weight = 2.0;
  EXPECT_NEAR(sp.scores(cp).scores_db[1], base.scores_db[1] - base.rival_db[1], 1e-9);
  cp = ClassifierParams{};
  cp.line_noise_db = 10.0;
  EXPECT_NEAR(sp.scores(cp).pattern_db[1], base.pattern_db[1] - 6.0, 0.5);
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
