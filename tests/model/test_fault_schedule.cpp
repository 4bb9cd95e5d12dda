// SPDX-License-Identifier: Apache-2.0
// Faults that develop (SpallConfig::onset_s, growth_m_per_s; SlipConfig::onset_s; the schedule of
// model/fault_schedule.hpp): absent to the last bit before the onset, present after it, deeper as
// they grow, several at once, and every bad entry refused at its JSON pointer.
#include "model/fault_schedule.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "model/gearbox_simulator.hpp"
#include "sim_helpers.hpp"
#include "spectrum_helpers.hpp"

using namespace torsion;
using namespace torsion::model;
using namespace torsion::model::testing;

namespace {

constexpr std::uint64_t kSeed = 5;
constexpr double kBandLo = 200.0, kBandHi = 4000.0;

struct Trace {
  std::vector<CarrierSample> s;
  SimulatorStats stats;
  double fs = 0;
};

Trace run(const FaultConfig& faults, double seconds) {
  GearboxSimulator sim(test_config(), faults, kSeed);
  Trace t;
  t.fs = sim.sample_rate_hz();
  t.s.resize(static_cast<std::size_t>(seconds * t.fs));
  sim.produce(t.s);
  t.stats = sim.stats();
  return t;
}

// Index of the first sample whose speed or angle differs in any bit (size when none does).
std::size_t first_difference(const Trace& a, const Trace& b) {
  const std::size_t n = std::min(a.s.size(), b.s.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (std::memcmp(&a.s[i].speed_rad_s, &b.s[i].speed_rad_s, sizeof(double)) != 0 ||
        std::memcmp(&a.s[i].angle_rad, &b.s[i].angle_rad, sizeof(double)) != 0)
      return i;
  }
  return n;
}

std::vector<double> speed(const Trace& t, double from_s, double to_s) {
  std::vector<double> v;
  for (const auto& x : t.s)
    if (x.t_s >= from_s && x.t_s < to_s) v.push_back(x.speed_rad_s);
  return v;
}

// The 1 x and 2 x BPFI^c lines of the squared envelope of [from, to).
double bpfi_lines(const Trace& t, double from_s, double to_s) {
  const auto env = amplitude_spectrum(squared_envelope(speed(t, from_s, to_s), t.fs, kBandLo, kBandHi), t.fs);
  const auto f = planetary_frequencies(GearboxConfig{}.teeth, GearboxConfig{}.bearing.geometry,
                                       27.6027 / (2 * std::numbers::pi));
  return env.peak(f.bearing.bpfi_hz, 1.0) + env.peak(2 * f.bearing.bpfi_hz, 1.0);
}

SpallConfig spall(FaultKind k, int planet, double onset_s, double depth_m = 5e-5, double growth_m_per_s = 0) {
  SpallConfig s = default_spall(k, planet);
  s.onset_s = onset_s;
  s.depth_m = depth_m;
  s.growth_m_per_s = growth_m_per_s;
  return s;
}

config::Problems parse_schedule(const std::string& text, FaultSchedule& out) {
  config::Problems p;
  const auto doc = config::parse_document(text, p);
  if (p.empty()) parse_fault_schedule(doc, "/faults", p, out);
  return p;
}

bool has_problem_at(const config::Problems& p, const std::string& pointer) {
  return std::any_of(p.list().begin(), p.list().end(), [&](const auto& x) { return x.pointer == pointer; });
}

}  // namespace

TEST(FaultSchedule, BeforeItsOnsetTheGearboxIsTheHealthyOneToTheLastBit) {
  constexpr double kOnsetS = 0.6;
  const Trace healthy = run({}, 1.2);
  FaultConfig f;
  f.spalls = {spall(FaultKind::inner_race, 1, kOnsetS)};
  const Trace faulty = run(f, 1.2);
  const std::size_t d = first_difference(healthy, faulty);
  ASSERT_LT(d, healthy.s.size()) << "the spall never acted";
  std::printf("first differing sample at t = %.5f s (onset %.2f s)\n", faulty.s[d].t_s, kOnsetS);
  EXPECT_GE(faulty.s[d].t_s, kOnsetS);  // every sample before the onset is the healthy one
  EXPECT_LT(faulty.s[d].t_s, kOnsetS + 0.05);
  // Same work per step while the spall is not there: the start-up (modes, step, settle) is the
  // healthy one's, and so is the step.
  EXPECT_EQ(faulty.stats.startup_rhs_evals, healthy.stats.startup_rhs_evals);
  EXPECT_EQ(faulty.stats.time_step_s, healthy.stats.time_step_s);
  EXPECT_EQ(faulty.stats.highest_mode_hz, healthy.stats.highest_mode_hz);

  // A slip that starts later leaves the start the healthy one's too (no random draw before it).
  FaultConfig slip;
  slip.slip.model = SlipModel::jitter;
  slip.slip.onset_s = kOnsetS;
  const Trace slipping = run(slip, 1.2);
  const std::size_t ds = first_difference(healthy, slipping);
  ASSERT_LT(ds, healthy.s.size());
  EXPECT_GE(slipping.s[ds].t_s, kOnsetS);
}

TEST(FaultSchedule, AfterItsOnsetTheSpallShowsAtBpfi) {
  constexpr double kOnsetS = 2.0;
  FaultConfig f;
  f.spalls = {spall(FaultKind::inner_race, 1, kOnsetS)};
  GearboxSimulator sim(test_config(), f, kSeed);
  Trace t;
  t.fs = sim.sample_rate_hz();
  t.s.resize(static_cast<std::size_t>(kOnsetS * t.fs));
  sim.produce(t.s);
  EXPECT_FALSE(sim.spall_state(0).active);
  EXPECT_EQ(sim.spall_state(0).relief_m, 0.0);
  std::vector<CarrierSample> rest(static_cast<std::size_t>(2.5 * t.fs));
  sim.produce(rest);
  t.s.insert(t.s.end(), rest.begin(), rest.end());
  EXPECT_TRUE(sim.spall_state(0).active);
  EXPECT_NEAR(sim.spall_state(0).relief_m, 5e-5, 1e-12);  // 0.05 mm: less than the 1.5 mm spall allows
  // Healthy 2 s before the onset against 2 s from half a second after it.
  const double before = bpfi_lines(t, 0.0, kOnsetS), after = bpfi_lines(t, kOnsetS + 0.5, kOnsetS + 2.5);
  const double k_before = kurtosis(speed(t, 0.0, kOnsetS)),
               k_after = kurtosis(speed(t, kOnsetS + 0.5, kOnsetS + 2.5));
  std::printf("BPFI lines %.3e -> %.3e, raw kurtosis %.2f -> %.2f\n", before, after, k_before, k_after);
  EXPECT_GT(after / before, 5.0);
  EXPECT_GT(k_after, k_before + 0.5);
}

TEST(FaultSchedule, GrowthDeepensTheSpallUpToWhatTheGeometryAllows) {
  // 10 µm at t = 0, +72 mm/h = +20 µm/s: 30 µm at 1 s, 50 µm at 2 s; the 1.5 mm spall lets a ball
  // drop ~66 µm, reached at ~2.8 s.
  constexpr double kGrowth = 2e-5;
  FaultConfig grow, fixed;
  grow.spalls = {spall(FaultKind::inner_race, 1, 0.0, 1e-5, kGrowth)};
  fixed.spalls = {spall(FaultKind::inner_race, 1, 0.0, 1e-5)};
  GearboxSimulator sim(test_config(), grow, kSeed);
  std::vector<CarrierSample> chunk(static_cast<std::size_t>(sim.sample_rate_hz()));  // 1 s
  std::vector<double> depth, relief;
  Trace t;
  t.fs = sim.sample_rate_hz();
  for (int i = 0; i < 4; ++i) {
    sim.produce(chunk);
    t.s.insert(t.s.end(), chunk.begin(), chunk.end());
    depth.push_back(sim.spall_state(0).depth_m);
    relief.push_back(sim.spall_state(0).relief_m);
    std::printf("t = %d s: depth %.2f um, relief %.2f um\n", i + 1, depth.back() * 1e6, relief.back() * 1e6);
  }
  EXPECT_NEAR(depth[0], 1e-5 + kGrowth * 1.0, 2e-7);
  EXPECT_NEAR(depth[1], 1e-5 + kGrowth * 2.0, 2e-7);
  EXPECT_NEAR(relief[1], depth[1], 3e-7);    // 10 ms between updates: 0.2 µm at this rate
  EXPECT_GT(depth[3], relief[3]);            // deeper than a ball can drop into it ...
  EXPECT_NEAR(relief[3], relief[2], 1e-12);  // ... so the relief stays at the geometric limit
  EXPECT_GT(relief[3], 6e-5);
  // The signature grows with the depth: the growing spall against the same spall at its first depth.
  const Trace f = run(fixed, 4.0);
  const double grown = bpfi_lines(t, 2.0, 4.0), small = bpfi_lines(f, 2.0, 4.0);
  const double early = bpfi_lines(t, 0.0, 1.0);
  std::printf("BPFI lines: growing %.3e (first second %.3e), fixed 10 um %.3e\n", grown, early, small);
  EXPECT_GT(grown / small, 2.0);
  EXPECT_GT(grown, early);
}

TEST(FaultSchedule, TwoFaultsAtOnceBothAct) {
  // Planet 1's inner race from 0.5 s, planet 2's outer race from 1.0 s: with the same seed the run
  // is the one-fault run to the last bit until the second onset, then both faults show.
  FaultConfig one, two;
  one.spalls = {spall(FaultKind::inner_race, 1, 0.5)};
  two.spalls = {spall(FaultKind::inner_race, 1, 0.5), spall(FaultKind::outer_race, 2, 1.0)};
  const Trace healthy = run({}, 3.5), a = run(one, 3.5), ab = run(two, 3.5);
  const std::size_t d_a = first_difference(healthy, ab), d_b = first_difference(a, ab);
  ASSERT_LT(d_b, ab.s.size());
  EXPECT_GE(ab.s[d_a].t_s, 0.5);
  EXPECT_LT(ab.s[d_a].t_s, 0.55);
  EXPECT_GE(ab.s[d_b].t_s, 1.0);
  EXPECT_LT(ab.s[d_b].t_s, 1.05);
  // Both signatures over [1.5, 3.5): BPFI^c (planet 1) and the BPFO^c ± f_o^c family (planet 2).
  const auto env = [](const Trace& t) {
    return amplitude_spectrum(squared_envelope(speed(t, 1.5, 3.5), t.fs, kBandLo, kBandHi), t.fs);
  };
  const Spectrum eh = env(healthy), ea = env(a), eab = env(ab);
  const auto f = planetary_frequencies(GearboxConfig{}.teeth, GearboxConfig{}.bearing.geometry,
                                       27.6027 / (2 * std::numbers::pi));
  const double bpfi = f.bearing.bpfi_hz, bpfo = f.bearing.bpfo_hz, fo = f.planet_rel_carrier_hz;
  auto outer_family = [&](const Spectrum& s) {
    double sum = 0;
    for (int n = 1; n <= 3; ++n)
      for (int l = -1; l <= 1; ++l) sum += s.peak(n * bpfo + l * fo, 0.8);
    return sum;
  };
  std::printf("BPFI: healthy %.3e, inner %.3e, both %.3e; BPFO family: healthy %.3e, inner %.3e, both %.3e\n",
              eh.peak(bpfi, 1.0), ea.peak(bpfi, 1.0), eab.peak(bpfi, 1.0), outer_family(eh), outer_family(ea),
              outer_family(eab));
  EXPECT_GT(eab.peak(bpfi, 1.0) / eh.peak(bpfi, 1.0), 5.0);
  EXPECT_GT(outer_family(eab) / outer_family(ea), 3.0);
}

TEST(FaultSchedule, EntriesParseInUserUnits) {
  FaultSchedule s;
  const auto p = parse_schedule(R"([
      {"kind": "inner", "planet": 2, "onset_s": 60, "depth_mm": 0.05, "growth_mm_per_h": 0.5, "length_mm": 1.2},
      {"kind": "ball", "ball": 3, "angle_deg": 10, "comment": "a note"},
      {"kind": "slip", "planets": [1, 3], "model": "memory", "onset_s": 30}])",
                                s);
  ASSERT_TRUE(p.empty()) << p.format("schedule");
  ASSERT_EQ(s.faults.spalls.size(), 2U);
  const auto& a = s.faults.spalls[0];
  EXPECT_EQ(a.kind, FaultKind::inner_race);
  EXPECT_EQ(a.planet, 2);
  EXPECT_DOUBLE_EQ(a.onset_s, 60.0);
  EXPECT_DOUBLE_EQ(a.depth_m, 5e-5);
  EXPECT_DOUBLE_EQ(a.length_m, 1.2e-3);
  EXPECT_DOUBLE_EQ(a.growth_m_per_s * 3600.0, 5e-4);
  const auto& b = s.faults.spalls[1];
  EXPECT_EQ(b.kind, FaultKind::ball);
  EXPECT_EQ(b.ball, 3);
  EXPECT_EQ(b.depth_m, default_spall(FaultKind::ball).depth_m);  // defaults stay exact
  EXPECT_EQ(b.onset_s, 0.0);
  EXPECT_EQ(s.faults.slip.model, SlipModel::memory);
  EXPECT_EQ(s.faults.slip.planets, (std::vector<int>{1, 3}));
  EXPECT_DOUBLE_EQ(s.faults.slip.onset_s, 30.0);
  EXPECT_EQ(s.spall_pointers, (std::vector<std::string>{"/faults/0", "/faults/1"}));
  EXPECT_EQ(s.slip_pointer, "/faults/2");
  // What a run records parses back to the same faults.
  FaultSchedule back;
  const auto q = parse_schedule(fault_schedule_json(s.faults).dump(), back);
  ASSERT_TRUE(q.empty()) << q.format("round trip");
  EXPECT_DOUBLE_EQ(back.faults.spalls[0].growth_m_per_s, a.growth_m_per_s);
  EXPECT_EQ(back.faults.slip.planets, s.faults.slip.planets);
  EXPECT_NE(describe_faults(s.faults).find(
                "inner_race spall on planet 2 from t = 60 s (0.05 mm deep, growing 0.5 mm/h"),
            std::string::npos)
      << describe_faults(s.faults);
}

TEST(FaultSchedule, BadEntriesAreRefusedAtTheirPointers) {
  FaultSchedule s;
  const auto p = parse_schedule(R"([
      {"kind": "crack", "depth_mm": 1},
      {"planet": 1},
      {"kind": "inner", "depth_mm": 0, "length_mm": -1, "growth_mm_per_h": -2, "onset_s": -1, "model": "jitter"},
      {"kind": "outer", "ball": 2, "angle_deg": true},
      {"kind": "slip", "depth_mm": 0.1, "planet": 1, "planets": [2]},
      {"kind": "slip"},
      {"kind": "ball", "colour": "red"},
      42])",
                                s);
  for (const char* at : {"/faults/0/kind", "/faults/1/kind", "/faults/2/depth_mm", "/faults/2/length_mm",
                         "/faults/2/growth_mm_per_h", "/faults/2/onset_s", "/faults/2/model",
                         "/faults/3/ball", "/faults/3/angle_deg", "/faults/4/depth_mm", "/faults/4/planets",
                         "/faults/5/kind", "/faults/6/colour", "/faults/7"}) {
    EXPECT_TRUE(has_problem_at(p, at)) << at << "\n" << p.format("schedule");
  }
  EXPECT_FALSE(has_problem_at(p, "/faults/0/depth_mm")) << "an unknown kind's other keys are not judged";
  FaultSchedule t;
  EXPECT_TRUE(has_problem_at(parse_schedule(R"({"kind": "inner"})", t), "/faults"));
}

TEST(FaultSchedule, EntriesAreCheckedAgainstTheGearbox) {
  FaultSchedule s;
  ASSERT_TRUE(parse_schedule(R"([
      {"kind": "inner", "planet": 4},
      {"kind": "ball", "ball": 9, "length_mm": 12},
      {"kind": "outer", "length_mm": 300},
      {"kind": "inner", "depth_mm": 6},
      {"kind": "slip", "planet": 7}])",
                             s)
                  .empty());
  config::Problems p;
  check_fault_schedule(GearboxConfig{}, s, p);
  for (const char* at : {"/faults/0/planet", "/faults/1/ball", "/faults/1/length_mm", "/faults/2/length_mm",
                         "/faults/3/depth_mm", "/faults/4/planet"}) {
    EXPECT_TRUE(has_problem_at(p, at)) << at << "\n" << p.format("schedule");
  }
  EXPECT_EQ(p.size(), 6U) << p.format("schedule");
  // The gearbox file takes the same time course in SI keys.
  config::Problems q;
  GearboxConfig g;
  const auto doc = config::parse_document(
      R"({"faults": {"spalls": [{"kind": "inner_race", "onset_s": 60, "growth_m_per_h": 5e-4},
                                {"kind": "outer_race", "onset_s": -1}], "slip": {"model": "jitter", "onset_s": 5}}})",
      q);
  config::ObjectReader r(doc, "", q);
  parse_gearbox_config(r, g);
  EXPECT_TRUE(has_problem_at(q, "/faults/spalls/1/onset_s")) << q.format("gearbox");
  EXPECT_EQ(q.size(), 1U) << q.format("gearbox");
  EXPECT_DOUBLE_EQ(g.faults.spalls[0].onset_s, 60.0);
  EXPECT_DOUBLE_EQ(g.faults.spalls[0].growth_m_per_s * 3600.0, 5e-4);
  EXPECT_DOUBLE_EQ(g.faults.slip.onset_s, 5.0);
}

TEST(FaultSchedule, FilesAreAnArrayOrAnObjectWithFaults) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("torsion-schedule-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.json") << R"([{"kind": "inner", "onset_s": 60}])";
  std::ofstream(dir / "b.json") << R"({"comment": "demo", "faults": [{"kind": "outer", "onset_s": 5}]})";
  std::ofstream(dir / "c.json") << R"({"faults": [{"kind": "inner", "depth_mm": "deep"}], "x": 1})";
  EXPECT_EQ(load_fault_schedule((dir / "a.json").string()).faults.spalls.at(0).onset_s, 60.0);
  EXPECT_EQ(load_fault_schedule((dir / "b.json").string()).faults.spalls.at(0).kind, FaultKind::outer_race);
  try {
    (void)load_fault_schedule((dir / "c.json").string());
    ADD_FAILURE() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("c.json"), std::string::npos) << what;
    EXPECT_NE(what.find("/faults/0/depth_mm"), std::string::npos) << what;
    EXPECT_NE(what.find("/x"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}
