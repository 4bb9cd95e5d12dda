// SPDX-License-Identifier: Apache-2.0
// The five simulated cases of the paper (healthy, slippage, inner race, outer race, ball) from the
// virtual gearbox (libcore/model) through the chain: Table 1's kurtosis ordering (faults:
// raw < after LP <= after MED), the offline diagnosis (no baseline) and the monitor's diagnosis
// (HealthMonitor taught in on a healthy bearing with slippage, another seed than the test runs).
// Diagnosis windows are 4 s long: the outer-race defect passes the load zone only f_o^c = 11 times
// a second, and 1 s windows hold too few passages for its comb to stand out (docs/chain.md).
// Table 1 runs on the model's exact IAS, as the paper's simulation did; the offline diagnosis runs
// on the IAS with torsion-sim's default measurement noise (every measured IAS has a floor,
// docs/model.md "Measurement noise"), over five seeds; GearboxThroughEncoder runs the five cases as
// the daemon sees them: through a virtual encoder with edge jitter and eq. 40. On the exact IAS a
// healthy planet bearing's compliance comb at n BPFI^c (docs/model.md) is judged against a baseline.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <numbers>
#include <random>
#include <vector>

#include "diag/chain.hpp"
#include "diag/health_monitor.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"

using namespace torsion;
using namespace torsion::diag;

namespace {

constexpr double kSeconds = 1.0;           // Table 1 window
constexpr double kDiagnosisSeconds = 4.0;  // diagnosis window
constexpr double kMeasurementNoise = 0.005;  // rad/s rms: torsion-sim's default (eq. 40 quantisation)

enum class Case { healthy, slip, inner, outer, ball };
const char* name(Case c) {
  switch (c) {
    case Case::healthy: return "healthy";
    case Case::slip: return "slip";
    case Case::inner: return "inner";
    case Case::outer: return "outer";
    case Case::ball: return "ball";
  }
  return "?";
}

model::FaultConfig faults(Case c) {
  model::FaultConfig f;
  if (c != Case::healthy) f.slip.model = model::SlipModel::jitter;  // the defect cases include slippage (paper)
  if (c == Case::inner) f.spalls.push_back(model::default_spall(model::FaultKind::inner_race));
  if (c == Case::outer) f.spalls.push_back(model::default_spall(model::FaultKind::outer_race));
  if (c == Case::ball) f.spalls.push_back(model::default_spall(model::FaultKind::ball));
  return f;
}

DiagnosisState expected(Case c) {
  switch (c) {
    case Case::inner: return DiagnosisState::inner_race;
    case Case::outer: return DiagnosisState::outer_race;
    case Case::ball: return DiagnosisState::ball;
    default: return DiagnosisState::healthy;
  }
}

struct Outcome {
  WindowResult r;
};

// The paper's planet bearing in the paper's gearbox, as a sidecar would describe it.
MachineConfig gearbox_machine(const model::GearboxSimulator& sim) {
  MachineConfig m;
  m.rotating_race = RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.teeth = sim.config().teeth;
  m.gearbox.planets = sim.config().planets;
  m.gearbox.carrier_speed_hz = sim.frequencies().carrier_hz;
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  m.bearing = model::BearingGeometry{};
  return m;
}

// noise_rad_s: white measurement noise added to the model's IAS (0: the exact IAS).
Outcome simulate_and_analyze(Case c, std::uint64_t seed, double seconds = kSeconds, double noise_rad_s = 0.0) {
  model::GearboxConfig cfg;  // the paper's gearbox (configs/paper-gearbox.json defaults)
  model::GearboxSimulator sim(cfg, faults(c), seed);
  const double fs = sim.sample_rate_hz();
  std::vector<model::CarrierSample> s(static_cast<std::size_t>(seconds * fs));
  sim.produce(s);
  std::vector<float> x(s.size());
  double mean_speed = 0;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (std::size_t i = 0; i < s.size(); ++i) {
    x[i] = static_cast<float>(s[i].speed_rad_s + (noise_rad_s > 0 ? noise_rad_s * noise(rng) : 0.0));
    mean_speed += s[i].speed_rad_s;
  }
  mean_speed /= static_cast<double>(s.size());
  Chain chain(ChainParams{}, gearbox_machine(sim), x.size(), fs);
  WindowContext ctx;
  ctx.sample_rate_hz = fs;
  ctx.speed_hz = mean_speed / (2 * 3.14159265358979323846);  // measured carrier speed
  return Outcome{chain.analyze(x, ctx)};
}

}  // namespace

namespace {

const auto kFiveCasesThreeSeeds =
    ::testing::Combine(::testing::Values(Case::healthy, Case::slip, Case::inner, Case::outer, Case::ball),
                       ::testing::Values(1u, 2u, 3u));

std::string case_name(const ::testing::TestParamInfo<std::tuple<Case, std::uint64_t>>& tp) {
  return std::string(name(std::get<0>(tp.param))) + "_seed" + std::to_string(std::get<1>(tp.param));
}

}  // namespace

class GearboxCases : public ::testing::TestWithParam<std::tuple<Case, std::uint64_t>> {};

// Table 1's shape holds: faults raise kurtosis after LP and MED raises it further; slippage alone
// stays near Gaussian after LP. (No diagnosis here: on the exact IAS the healthy bearing's own
// compliance comb stands on a numerical floor, so only a baseline can judge it; see below.)
TEST_P(GearboxCases, Table1KurtosisOrdering) {
  const auto [c, seed] = GetParam();
  const WindowResult r = simulate_and_analyze(c, seed).r;
  std::printf("  %-8s seed %llu: %-10s (%.2f) kurtosis raw %.2f LP %.2f MED %.2f scores %.1f %.1f %.1f\n", name(c),
              static_cast<unsigned long long>(seed), to_string(r.diagnosis.state), r.diagnosis.confidence,
              r.kurtosis_raw, r.kurtosis_lp, r.kurtosis_med, r.diagnosis.scores_db[0], r.diagnosis.scores_db[1],
              r.diagnosis.scores_db[2]);
  ASSERT_EQ(r.flags & quality::kFatalFlags, 0u);
  if (c == Case::inner || c == Case::outer || c == Case::ball) {
    EXPECT_LT(r.kurtosis_raw, r.kurtosis_lp);
    EXPECT_LE(r.kurtosis_lp, r.kurtosis_med * 1.0001);
    EXPECT_GT(r.kurtosis_lp, 10.0);
  }
  if (c == Case::slip) {
    EXPECT_LT(r.kurtosis_lp, 4.5);  // Table 1: 2.97 after LP
  }
}

// The whole of Table 1 - healthy included - needs a floor under the model's exact lines: with a
// whisper of measurement noise (1e-4 rad/s rms, a fiftieth of the encoder's) the slip-free healthy
// case stays near Gaussian after LP and MED (the paper: 2.05 / 2.02 / 3.20) while every defect keeps
// raw < after LP <= after MED.
TEST_P(GearboxCases, Table1WithAWhisperOfMeasurementNoise) {
  const auto [c, seed] = GetParam();
  const WindowResult r = simulate_and_analyze(c, seed, kSeconds, 1e-4).r;
  std::printf("  %-8s seed %llu, 1e-4 rad/s noise: kurtosis raw %.2f LP %.2f MED %.2f\n", name(c),
              static_cast<unsigned long long>(seed), r.kurtosis_raw, r.kurtosis_lp, r.kurtosis_med);
  if (c == Case::healthy || c == Case::slip) {
    EXPECT_NEAR(r.kurtosis_lp, 3.0, 0.5);
    EXPECT_LT(r.kurtosis_med, 4.5);
  } else {
    EXPECT_LT(r.kurtosis_raw, r.kurtosis_lp);
    EXPECT_LE(r.kurtosis_lp, r.kurtosis_med * 1.0001);
    EXPECT_GT(r.kurtosis_lp, 10.0);
  }
}

INSTANTIATE_TEST_SUITE_P(FiveCases, GearboxCases, kFiveCasesThreeSeeds, case_name);

namespace {

// Each (case, seed) is simulated and analysed once per kind of window and shared by the tests.
template <class Make>
const WindowResult& cached(Case c, std::uint64_t seed, Make make) {
  static std::map<std::pair<int, std::uint64_t>, WindowResult> cache;  // one per Make
  const auto key = std::make_pair(static_cast<int>(c), seed);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, make()).first;
  return it->second;
}

// One 4 s diagnosis window per (case, seed) with the default measurement noise, shared by the
// offline and the monitor tests.
const WindowResult& diagnosis_window(Case c, std::uint64_t seed) {
  return cached(c, seed, [&] { return simulate_and_analyze(c, seed, kDiagnosisSeconds, kMeasurementNoise).r; });
}

// A monitor taught in on a healthy bearing with slippage (seeds 101..104: not the test seeds).
// A real bearing always slips a little; the paper's slip-free "healthy" case is noise-free (below).
const HealthMonitor& taught_monitor() {
  static const HealthMonitor monitor = [] {
    HealthMonitorParams p;
    p.baseline_windows = 4;
    p.hysteresis_windows = 1;
    HealthMonitor m(p);
    for (std::uint64_t seed = 101; seed <= 104; ++seed) m.update(diagnosis_window(Case::slip, seed));
    return m;
  }();
  return monitor;
}

}  // namespace

class GearboxDiagnosis : public ::testing::TestWithParam<std::tuple<Case, std::uint64_t>> {};

// Offline (torsion-analyze, no baseline): healthy and slippage (not a bearing defect) are healthy;
// inner race, outer race and ball are told apart by their own lines and sidebands.
TEST_P(GearboxDiagnosis, Offline) {
  const auto [c, seed] = GetParam();
  const WindowResult& r = diagnosis_window(c, seed);
  std::printf("  offline %-8s seed %llu: %-10s (%.2f) scores %.1f %.1f %.1f\n", name(c),
              static_cast<unsigned long long>(seed), to_string(r.diagnosis.state), r.diagnosis.confidence,
              r.diagnosis.scores_db[0], r.diagnosis.scores_db[1], r.diagnosis.scores_db[2]);
  ASSERT_EQ(r.flags & quality::kFatalFlags, 0u);
  EXPECT_EQ(r.diagnosis.state, expected(c));
  EXPECT_GE(r.diagnosis.confidence, 0.5);
}

// The monitor judges the same windows against its baseline.
TEST_P(GearboxDiagnosis, AgainstHealthyBaseline) {
  const auto [c, seed] = GetParam();
  HealthMonitor m = taught_monitor();
  ASSERT_FALSE(m.teaching());
  const WindowResult& r = diagnosis_window(c, seed);
  m.update(r);
  const auto thr = m.thresholds();
  std::printf("  monitor %-8s seed %llu: %-10s (%.2f) thresholds %.1f %.1f %.1f\n", name(c),
              static_cast<unsigned long long>(seed), to_string(m.last_vote()), m.confidence(), thr[0], thr[1], thr[2]);
  EXPECT_EQ(m.last_vote(), expected(c));
}

INSTANTIATE_TEST_SUITE_P(FiveCases, GearboxDiagnosis,
                         ::testing::Combine(::testing::Values(Case::healthy, Case::slip, Case::inner, Case::outer,
                                                              Case::ball),
                                            ::testing::Values(1u, 2u, 3u, 4u, 5u)),
                         case_name);

// The paper's slip-free healthy case on the model's exact IAS: its squared envelope is a handful of
// deterministic lines (gear mesh and the compliance comb at n BPFI^c, balls entering and leaving the
// load zone: docs/model.md) far above a numerical floor, which an absolute threshold reads as an
// inner-race fault. Against a baseline taught on the same healthy gearbox it is healthy. (On the
// exact IAS the default spall's own BPFI^c comb scores below the healthy compliance comb, 17 against
// 25 dB, so it does not stand out of that baseline either: docs/chain.md. With measurement noise the
// monitor finds it: GearboxDiagnosis.AgainstHealthyBaseline.)
TEST(GearboxExactIas, HealthyReadsHealthyAgainstItsBaseline) {
  HealthMonitorParams p;
  p.baseline_windows = 4;
  p.hysteresis_windows = 1;
  HealthMonitor m(p);
  // Slip-free and noise-free, the healthy run is the same for every seed: teach in on consecutive
  // windows of one run (a monitor's teach-in), then judge the next one and an inner-race spall.
  model::GearboxConfig cfg;
  model::GearboxSimulator sim(cfg, faults(Case::healthy), 1);
  const double fs = sim.sample_rate_hz();
  std::vector<model::CarrierSample> s(static_cast<std::size_t>(kDiagnosisSeconds * fs));
  Chain chain(ChainParams{}, gearbox_machine(sim), s.size(), fs);
  auto next_window = [&]() -> const WindowResult& {
    sim.produce(s);
    std::vector<float> x(s.size());
    double mean = 0;
    for (std::size_t i = 0; i < s.size(); ++i) {
      x[i] = static_cast<float>(s[i].speed_rad_s);
      mean += s[i].speed_rad_s;
    }
    WindowContext ctx;
    ctx.sample_rate_hz = fs;
    ctx.speed_hz = mean / static_cast<double>(s.size()) / (2 * std::numbers::pi);
    return chain.analyze(x, ctx);
  };
  for (int w = 0; w < 4; ++w) m.update(next_window());
  ASSERT_FALSE(m.teaching());
  const WindowResult& healthy = next_window();
  EXPECT_EQ(healthy.diagnosis.state, DiagnosisState::inner_race) << "offline, the compliance comb reads as a fault";
  m.update(healthy);
  const auto thr = m.thresholds();
  std::printf("  exact healthy against its baseline: %s; scores %.1f %.1f %.1f, thresholds %.1f %.1f %.1f\n",
              to_string(m.last_vote()), healthy.diagnosis.scores_db[0], healthy.diagnosis.scores_db[1],
              healthy.diagnosis.scores_db[2], thr[0], thr[1], thr[2]);
  EXPECT_EQ(m.last_vote(), DiagnosisState::healthy);
}

namespace {

constexpr std::size_t kDaemonWindow = 65536;  // configs/torsiond.json: 65536 encoder lines ~ 2.98 s

// What the daemon sees: the carrier through the virtual encoder (R = 5000, 80 MHz, 10 ns edge
// jitter) and eq. 40, one IAS sample per line, analysed in the angle domain.
WindowResult through_encoder(Case c, std::uint64_t seed) {
  model::GearboxConfig cfg;
  model::GearboxSimulator sim(cfg, faults(c), seed);
  encoder::EncoderConfig ec;
  ec.edge_jitter_s = encoder::kTypicalEdgeJitterS;
  ec.edge_jitter_seed = seed;
  encoder::VirtualEncoder enc(ec);
  encoder::IasFromTicks ias(ec);
  std::vector<float> x;
  x.reserve(kDaemonWindow);
  std::vector<model::CarrierSample> chunk(1000);
  std::uint32_t bad = 0;
  while (x.size() < kDaemonWindow) {
    sim.produce(chunk);
    for (const auto& cs : chunk)
      enc.push(encoder::CarrierState{cs.t_s, cs.angle_rad, cs.speed_rad_s}, [&](const encoder::EncoderEdge& e) {
        if (e.first_edge || x.size() >= kDaemonWindow) return;
        const encoder::IasSample o = ias.push_ticks(e.ticks);
        bad |= o.flags & encoder::kIasBadMask;
        x.push_back(static_cast<float>(o.speed_rad_s));
      });
  }
  EXPECT_EQ(bad, 0u) << "the jittered encoder must not look like missing or extra edges";
  double mean = 0;
  for (float v : x) mean += v;
  mean /= static_cast<double>(x.size());
  Chain chain(ChainParams{}, gearbox_machine(sim), x.size(), sim.frequencies().carrier_hz * ec.lines_per_rev);
  WindowContext ctx;
  ctx.samples_per_rev = ec.lines_per_rev;
  ctx.speed_hz = mean / (2 * std::numbers::pi);
  return chain.analyze(x, ctx);
}

const WindowResult& encoder_window(Case c, std::uint64_t seed) {
  return cached(c, seed, [&] { return through_encoder(c, seed); });
}

}  // namespace

class GearboxThroughEncoder : public ::testing::TestWithParam<std::tuple<Case, std::uint64_t>> {};

// Offline: every case, the slip-free healthy one included, is called right.
TEST_P(GearboxThroughEncoder, Offline) {
  const auto [c, seed] = GetParam();
  const WindowResult& r = encoder_window(c, seed);
  std::printf("  encoder %-8s seed %llu: %-10s (%.2f) kurtosis raw %.2f LP %.2f MED %.2f scores %.1f %.1f %.1f\n",
              name(c), static_cast<unsigned long long>(seed), to_string(r.diagnosis.state), r.diagnosis.confidence,
              r.kurtosis_raw, r.kurtosis_lp, r.kurtosis_med, r.diagnosis.scores_db[0], r.diagnosis.scores_db[1],
              r.diagnosis.scores_db[2]);
  ASSERT_EQ(r.flags & quality::kFatalFlags, 0u);
  EXPECT_EQ(r.diagnosis.state, expected(c));
  EXPECT_GE(r.diagnosis.confidence, 0.5);
  // The encoder's white floor keeps a healthy gearbox Gaussian at every stage; MED still finds the
  // impulses of a defect under it.
  if (expected(c) == DiagnosisState::healthy) {
    EXPECT_NEAR(r.kurtosis_med, 3.0, 0.5);
  } else {
    EXPECT_GT(r.kurtosis_med, 5.0);
  }
}

// The monitor, taught in on a slipping healthy bearing through the same encoder (other seeds).
TEST_P(GearboxThroughEncoder, AgainstHealthyBaseline) {
  const auto [c, seed] = GetParam();
  HealthMonitorParams p;
  p.baseline_windows = 4;
  p.hysteresis_windows = 1;
  HealthMonitor m(p);
  for (std::uint64_t s = 101; s <= 104; ++s) m.update(encoder_window(Case::slip, s));
  ASSERT_FALSE(m.teaching());
  m.update(encoder_window(c, seed));
  EXPECT_EQ(m.last_vote(), expected(c));
}

INSTANTIATE_TEST_SUITE_P(FiveCases, GearboxThroughEncoder, kFiveCasesThreeSeeds, case_name);
