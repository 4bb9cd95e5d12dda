// SPDX-License-Identifier: Apache-2.0
// The whole chain on synthetic impulse trains through a resonance (the fault kinds of Section 4.2
// with their modulations), healthy windows, the kurtosis ordering, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "diag/chain.hpp"
#include "diag/synthetic_signal.hpp"

using namespace torsion::diag;

namespace {

MachineConfig cwru_drive_end() {
  MachineConfig m;
  m.rotating_race = RotatingRace::inner;
  m.shaft_speed_hz = 1797.0 / 60.0;
  m.bearing = {9, 0.3126 * 0.0254, 1.537 * 0.0254, 0.0};
  return m;
}

MachineConfig paper_planet_bearing() {
  MachineConfig m;
  m.rotating_race = RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.carrier_speed_hz = 27.5 / (2 * std::numbers::pi);
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  return m;
}

struct Case {
  const char* name;
  FamilyKind fault;  // race_rotation: healthy
  std::uint64_t seed;
};

// A window with the given fault's impulses (with the modulation the fault kind has) on gear lines and noise.
std::vector<float> make_window(const MachineConfig& m, FamilyKind fault, double fs, std::uint64_t seed,
                               std::size_t n = 65536) {
  const FamilySet fam = expected_families(m, m.nominal_reference_hz());
  SyntheticSignal s;
  s.sample_rate_hz = fs;
  s.seed = seed;
  s.resonance_hz = 0.28 * fs;
  s.damping_ratio = 0.04;
  s.noise_rms = 0.15;
  s.mesh_hz = m.has_gearbox ? m.gearbox.teeth.ring * m.nominal_reference_hz() : 20.5 * m.shaft_speed_hz;
  s.mesh_amplitude = 3.0;  // strong deterministic lines: LP must take them out
  s.offset = m.has_gearbox ? 27.5 : 0.0;
  switch (fault) {
    case FamilyKind::inner_race:
      s.fault_hz = fam.specs[0].fundamental_hz;
      if (!m.has_gearbox) s.mod1_hz = fam.race_hz, s.mod1_depth = 0.5;  // inner race turning through the load zone
      break;
    case FamilyKind::outer_race:
      s.fault_hz = fam.specs[1].fundamental_hz;
      if (m.has_gearbox) s.mod1_hz = fam.race_hz, s.mod1_depth = 0.6, s.mod2_hz = fam.cage_hz, s.mod2_depth = 0.3;
      break;
    case FamilyKind::ball:
      s.fault_hz = fam.specs[2].fundamental_hz;
      s.mod1_hz = fam.cage_hz;  // the defective ball travels with the cage
      s.mod1_depth = 0.6;
      break;
    default:
      s.fault_hz = 0;
  }
  s.impulse_amplitude = 1.5;
  std::vector<float> x(n);
  synthesize(s, x);
  return x;
}

DiagnosisState expected_state(FamilyKind k) {
  switch (k) {
    case FamilyKind::inner_race: return DiagnosisState::inner_race;
    case FamilyKind::outer_race: return DiagnosisState::outer_race;
    case FamilyKind::ball: return DiagnosisState::ball;
    default: return DiagnosisState::healthy;
  }
}

void check_cases(const MachineConfig& m, double fs) {
  Chain chain(ChainParams{}, m, 65536, fs);
  WindowContext ctx;
  ctx.sample_rate_hz = fs;
  ctx.speed_hz = m.nominal_reference_hz();
  for (FamilyKind k : {FamilyKind::race_rotation, FamilyKind::inner_race, FamilyKind::outer_race, FamilyKind::ball}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      const auto x = make_window(m, k, fs, seed);
      const WindowResult& r = chain.analyze(x, ctx);
      SCOPED_TRACE(std::string(to_string(expected_state(k))) + " seed " + std::to_string(seed));
      EXPECT_EQ(r.flags & quality::kFatalFlags, 0u);
      EXPECT_EQ(r.diagnosis.state, expected_state(k))
          << "scores " << r.diagnosis.scores_db[0] << " " << r.diagnosis.scores_db[1] << " " << r.diagnosis.scores_db[2];
      EXPECT_GT(r.diagnosis.confidence, 0.5);
      if (k != FamilyKind::race_rotation) {
        // Table 1's shape: impulses hidden under gear lines come out after LP, sharper after MED.
        EXPECT_LT(r.kurtosis_raw, r.kurtosis_lp);
        EXPECT_LE(r.kurtosis_lp, r.kurtosis_med * 1.0001);
        const FamilyResult& f = r.families[static_cast<std::size_t>(k)];
        EXPECT_NEAR(f.found_hz, f.expected_hz, 0.01 * f.expected_hz);
      } else {
        EXPECT_NEAR(r.kurtosis_lp, 3.0, 0.5);  // healthy: Gaussian residual
      }
    }
  }
}

}  // namespace

TEST(ChainSynthetic, FixedAxisBearingFaultsAreDiagnosed) { check_cases(cwru_drive_end(), 12000.0); }

TEST(ChainSynthetic, PlanetBearingFaultsAreDiagnosed) { check_cases(paper_planet_bearing(), 20000.0); }

TEST(ChainSynthetic, ResultIsFixedSizeWithOrderSpectra) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const auto x = make_window(m, FamilyKind::outer_race, 12000.0, 7);
  const WindowResult& r = chain.analyze(x, WindowContext{12000.0, 0, m.shaft_speed_hz, 0});
  EXPECT_GT(r.raw_spectrum.bins, 100u);
  EXPECT_LE(r.raw_spectrum.bins, kMaxSpectrumBins);
  EXPECT_GT(r.envelope_spectrum.bins, 100u);
  // The envelope order spectrum peaks near the BPFO order.
  const double bpfo_order = r.families[1].expected_order;
  const auto bin = static_cast<std::size_t>(std::lround(bpfo_order / r.envelope_spectrum.order_step));
  float around = 0, elsewhere = 0;
  for (std::size_t k = bin - 2; k <= bin + 2; ++k) around = std::max(around, r.envelope_spectrum.amplitude[k]);
  // between the first and second harmonic, away from both
  for (std::size_t k = bin * 6 / 5; k < bin * 9 / 5; ++k) elsewhere = std::max(elsewhere, r.envelope_spectrum.amplitude[k]);
  EXPECT_GT(around, 3 * elsewhere);
  EXPECT_EQ(r.sequence, 1u);
  EXPECT_EQ(chain.analyze(x, WindowContext{12000.0, 0, m.shaft_speed_hz, 0}).sequence, 2u);
}

TEST(ChainSynthetic, AngleSampledWindowUsesSamplesPerRev) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 0.0);
  const auto x = make_window(m, FamilyKind::inner_race, 12000.0, 3);
  WindowContext ctx;
  ctx.samples_per_rev = 12000.0 / m.shaft_speed_hz;
  ctx.speed_hz = m.shaft_speed_hz;
  const WindowResult& r = chain.analyze(x, ctx);
  EXPECT_NEAR(r.sample_rate_hz, 12000.0, 1e-6);
  EXPECT_EQ(r.diagnosis.state, DiagnosisState::inner_race);
}

TEST(ChainSynthetic, BaselineFitIsHeld) {
  const MachineConfig m = cwru_drive_end();
  ChainParams p;
  p.lp.fit = FitMode::baseline;
  p.med.fit = FitMode::baseline;
  Chain chain(p, m, 65536, 12000.0);
  const WindowContext ctx{12000.0, 0, m.shaft_speed_hz, 0};
  const auto healthy = make_window(m, FamilyKind::race_rotation, 12000.0, 11);
  chain.analyze(healthy, ctx);
  EXPECT_EQ(chain.result().diagnosis.state, DiagnosisState::healthy);
  const auto fault = make_window(m, FamilyKind::inner_race, 12000.0, 12);
  const WindowResult& r = chain.analyze(fault, ctx);  // filters fitted on the healthy window
  EXPECT_EQ(r.diagnosis.state, DiagnosisState::inner_race);
  EXPECT_EQ(r.med_iterations, 0);  // MED applied, not redesigned
  chain.reset_baseline();
  EXPECT_GT(chain.analyze(fault, ctx).med_iterations, 0);
}

// Bad input: a flag and `unknown` with zero confidence, never a crash or a confident answer.
TEST(ChainBadInput, FlaggedNeverConfident) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const WindowContext ctx{12000.0, 0, m.shaft_speed_hz, 0};
  auto expect_fatal = [&](std::span<const float> x, std::uint32_t flag, const WindowContext& c) {
    const WindowResult& r = chain.analyze(x, c);
    EXPECT_NE(r.flags & flag, 0u) << "flags " << r.flags;
    EXPECT_EQ(r.diagnosis.state, DiagnosisState::unknown);
    EXPECT_EQ(r.diagnosis.confidence, 0.0);
  };
  expect_fatal({}, quality::kTooShort, ctx);
  std::vector<float> constant(65536, 1.25f);
  expect_fatal(constant, quality::kConstant, ctx);
  auto x = make_window(m, FamilyKind::inner_race, 12000.0, 5);
  auto nan = x;
  nan[1000] = std::numeric_limits<float>::quiet_NaN();
  expect_fatal(nan, quality::kNonFinite, ctx);
  auto inf = x;
  inf[5] = std::numeric_limits<float>::infinity();
  expect_fatal(inf, quality::kNonFinite, ctx);
  expect_fatal(std::span<const float>(x.data(), 300), quality::kTooShort, ctx);
  std::vector<float> longer(70000, 0.0f);
  expect_fatal(longer, quality::kTooLong, ctx);
  // A rate far too low for this bearing's lines (BPFI 162 Hz at 500 samples/s).
  expect_fatal(x, quality::kBadRate, WindowContext{500.0, 0, m.shaft_speed_hz, 0});
  // A speed that puts every line below the window's resolution (a sidecar's 1e-300 Hz).
  expect_fatal(x, quality::kBadRate, WindowContext{12000.0, 0, 1e-300, 0});
  MachineConfig no_speed = m;
  no_speed.shaft_speed_hz = 0;
  Chain chain2(ChainParams{}, no_speed, 65536, 12000.0);
  const WindowResult& r = chain2.analyze(x, WindowContext{12000.0, 0, 0, 0});
  EXPECT_NE(r.flags & quality::kNoSpeed, 0u);
  EXPECT_EQ(r.diagnosis.state, DiagnosisState::unknown);
}

TEST(ChainBadInput, ClippedAndGapsAreFlaggedWithLowerConfidence) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const WindowContext ctx{12000.0, 0, m.shaft_speed_hz, 0};
  auto x = make_window(m, FamilyKind::inner_race, 12000.0, 9);
  const double clean = chain.analyze(x, ctx).diagnosis.confidence;
  for (auto& v : x) v = std::clamp(v, -2.0f, 2.0f);
  const WindowResult& r = chain.analyze(x, ctx);
  EXPECT_NE(r.flags & quality::kClipped, 0u);
  EXPECT_LE(r.diagnosis.confidence, 0.5 * clean + 1e-9);
  EXPECT_LE(r.diagnosis.confidence, 0.5);
  const WindowResult& g = chain.analyze(make_window(m, FamilyKind::inner_race, 12000.0, 9), WindowContext{12000.0, 0, m.shaft_speed_hz, quality::kGap});
  EXPECT_NE(g.flags & quality::kGap, 0u);
  EXPECT_LE(g.diagnosis.confidence, 0.5);
}

// One EMI spike at 5x the window's peak must not flip a diagnosis: it is found, flagged, repaired,
// and the whitened residual is blanked around the repair (docs/chain.md, "Conditioning").
TEST(ChainBadInput, OneSpikeKeepsTheDiagnosisAndIsFlagged) {
  for (const MachineConfig& m : {cwru_drive_end(), paper_planet_bearing()}) {
    const double fs = m.has_gearbox ? 20000.0 : 12000.0;
    Chain chain(ChainParams{}, m, 65536, fs);
    const WindowContext ctx{fs, 0, m.nominal_reference_hz(), 0};
    for (FamilyKind k : {FamilyKind::inner_race, FamilyKind::outer_race, FamilyKind::race_rotation}) {
      auto x = make_window(m, k, fs, 21);
      const WindowResult clean = chain.analyze(x, ctx);
      EXPECT_EQ(clean.flags & quality::kOutliers, 0u) << "no spike, no flag";
      float peak = 0;
      for (float v : x) peak = std::max(peak, std::abs(v - (m.has_gearbox ? 27.5f : 0.0f)));
      x[x.size() / 3] += 5 * peak;
      const WindowResult& r = chain.analyze(x, ctx);
      SCOPED_TRACE(std::string(to_string(expected_state(k))) + (m.has_gearbox ? " planet" : " fixed axis"));
      EXPECT_NE(r.flags & quality::kOutliers, 0u);
      EXPECT_EQ(r.diagnosis.state, clean.diagnosis.state);
      for (std::size_t i = 0; i < kFaultKinds; ++i)
        EXPECT_NEAR(r.diagnosis.scores_db[i], clean.diagnosis.scores_db[i], 3.0) << "kind " << i;
      // Without conditioning the spike carries the chain (the failure this guards against).
      ChainParams raw;
      raw.conditioning.enabled = false;
      Chain unguarded(raw, m, 65536, fs);
      if (k != FamilyKind::race_rotation) {
        EXPECT_LT(unguarded.analyze(x, ctx).diagnosis.scores_db[static_cast<std::size_t>(k)],
                  clean.diagnosis.scores_db[static_cast<std::size_t>(k)]);
      }
    }
  }
}

// A short dropout (samples stuck at zero, a lost packet) is flagged, filled, and does not flip the
// diagnosis; its confidence is halved. Denormal samples are flagged and flushed; a window of
// denormals only is constant. A truncated file's flag comes from upstream and halves confidence.
TEST(ChainBadInput, DropoutDenormalAndTruncationAreFlagged) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const WindowContext ctx{12000.0, 0, m.shaft_speed_hz, 0};
  auto x = make_window(m, FamilyKind::inner_race, 12000.0, 9);
  const WindowResult clean = chain.analyze(x, ctx);
  auto gap = x;
  std::fill(gap.begin() + 30000, gap.begin() + 30200, 0.0f);
  const WindowResult& d = chain.analyze(gap, ctx);
  EXPECT_NE(d.flags & quality::kDropout, 0u);
  EXPECT_EQ(d.diagnosis.state, clean.diagnosis.state);
  EXPECT_LE(d.diagnosis.confidence, 0.5 * clean.diagnosis.confidence + 1e-9);
  auto den = x;
  for (std::size_t i = 0; i < den.size(); i += 97) den[i] = 1e-40f;
  const WindowResult& dn = chain.analyze(den, ctx);
  EXPECT_NE(dn.flags & quality::kDenormal, 0u);
  EXPECT_EQ(dn.flags & quality::kClipped, 0u);
  EXPECT_EQ(dn.diagnosis.state, clean.diagnosis.state);
  std::vector<float> only(65536);
  for (std::size_t i = 0; i < only.size(); ++i) only[i] = (i % 3 == 0 ? 1e-40f : -2e-39f);
  const WindowResult& o = chain.analyze(only, ctx);
  EXPECT_NE(o.flags & quality::kDenormal, 0u);
  EXPECT_NE(o.flags & quality::kConstant, 0u);
  EXPECT_EQ(o.flags & quality::kClipped, 0u);
  EXPECT_EQ(o.diagnosis.state, DiagnosisState::unknown);
  const WindowResult& t = chain.analyze(x, WindowContext{12000.0, 0, m.shaft_speed_hz, quality::kTruncated});
  EXPECT_NE(t.flags & quality::kTruncated, 0u);
  EXPECT_LE(t.diagnosis.confidence, 0.5 * clean.diagnosis.confidence + 1e-9);
}

// MED maximises kurtosis, and one residual event maximises it best: such an output is set aside.
TEST(ChainBadInput, MedLockedOnOneEventIsSetAside) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const WindowContext ctx{12000.0, 0, m.shaft_speed_hz, 0};
  auto x = make_window(m, FamilyKind::race_rotation, 12000.0, 3);  // healthy: nothing for MED to find
  x[20000] += 2.0f;  // a step-like glitch below the spike threshold: LP makes it one residual event
  x[20001] -= 2.0f;
  const WindowResult& r = chain.analyze(x, ctx);
  if (r.flags & quality::kMedFailed) {
    EXPECT_DOUBLE_EQ(r.kurtosis_med, r.kurtosis_lp);  // the LP residual went on
  }
  EXPECT_EQ(r.diagnosis.state, DiagnosisState::healthy);
}

// Issue 13: an envelope stage that failed was flagged med_failed (and its empty spectrum read
// as healthy). It has a flag of its own, and torsion-analyze treats it as unanalysable. No input
// has been found that reaches that stage with a constant or non-finite signal (the stages before
// it catch those), so this checks the flag itself.
TEST(ChainBadInput, Issue13EnvelopeFailureHasItsOwnFlag) {
  EXPECT_NE(quality::kEnvelopeFailed, quality::kMedFailed);
  EXPECT_STREQ(quality::flag_name(quality::kEnvelopeFailed), "envelope_failed");
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1) {
    if (bit != quality::kEnvelopeFailed) {
      EXPECT_STRNE(quality::flag_name(bit), "envelope_failed");
    }
  }
  EXPECT_EQ(quality::kEnvelopeFailed & (quality::kUpstreamMask | quality::kFatalFlags), 0u);
}

TEST(ChainBadInput, SpeedFarFromNominalIsFlagged) {
  const MachineConfig m = cwru_drive_end();
  Chain chain(ChainParams{}, m, 65536, 12000.0);
  const auto x = make_window(m, FamilyKind::inner_race, 12000.0, 4);
  EXPECT_NE(chain.analyze(x, WindowContext{12000.0, 0, 2 * m.shaft_speed_hz, 0}).flags & quality::kSpeedMismatch, 0u);
}

TEST(ChainConstruction, RejectsBadParameters) {
  const MachineConfig m = cwru_drive_end();
  ChainParams p;
  p.lp.order = 0;
  EXPECT_THROW(Chain(p, m, 65536, 12000.0), std::invalid_argument);
  p = ChainParams{};
  p.med.filter_length = 1;
  EXPECT_THROW(Chain(p, m, 65536, 12000.0), std::invalid_argument);
  EXPECT_THROW(Chain(ChainParams{}, m, 100, 12000.0), std::invalid_argument);
  MachineConfig bad = m;
  bad.bearing.element_diameter_m = 1.0;
  EXPECT_THROW(Chain(ChainParams{}, bad, 65536, 12000.0), std::invalid_argument);
}
