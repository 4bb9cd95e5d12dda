// SPDX-License-Identifier: Apache-2.0
// HealthMonitor (teach-in, hysteresis, events) and the JSON parse functions of the diag part.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"
#include "diag/chain_params.hpp"
#include "diag/health_monitor.hpp"
#include "diag/machine_config.hpp"

using namespace torsion;
using namespace torsion::diag;

namespace {

WindowResult window(std::uint64_t seq, double inner, double outer, double ball, std::uint32_t flags = 0) {
  WindowResult r;
  r.sequence = seq;
  r.flags = flags;
  r.diagnosis.scores_db = {inner, outer, ball};
  r.diagnosis.state = (flags & quality::kFatalFlags) ? DiagnosisState::unknown : DiagnosisState::healthy;
  return r;
}

config::Problems parse_with(const char* text, auto&& parse) {
  config::Problems problems;
  const auto doc = config::parse_document(text, problems);
  config::ObjectReader r(doc, "", problems);
  parse(r);
  return problems;
}

bool has_problem_at(const config::Problems& p, const std::string& pointer) {
  for (const auto& x : p.list())
    if (x.pointer == pointer) return true;
  return false;
}

}  // namespace

TEST(HealthMonitor, TeachInThenHysteresis) {
  HealthMonitorParams p;
  p.baseline_windows = 5;
  p.hysteresis_windows = 3;
  p.margin_db = 6;
  HealthMonitor m(p);
  std::uint64_t seq = 0;
  // Teach-in on a healthy planet bearing that already shows BPFI^c lines (score 14 dB).
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(m.update(window(++seq, 14 + 0.2 * i, 3, 5)));
    EXPECT_TRUE(m.teaching());
  }
  auto c = m.update(window(++seq, 14.5, 3, 5));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->from, DiagnosisState::unknown);
  EXPECT_EQ(c->to, DiagnosisState::healthy);
  EXPECT_FALSE(m.teaching());
  EXPECT_NEAR(m.baseline_mean()[0], 14.34, 1e-9);  // 14, 14.2, 14.4, 14.6, 14.5
  // 16 dB would be a fault offline (> 12) but is within the baseline's margin: healthy.
  for (int i = 0; i < 5; ++i) EXPECT_FALSE(m.update(window(++seq, 16, 3, 5)));
  EXPECT_EQ(m.state(), DiagnosisState::healthy);
  // A fault: two windows are not enough, a skipped (bad) window does not break the run, the third changes state.
  EXPECT_FALSE(m.update(window(++seq, 30, 3, 5)));
  EXPECT_FALSE(m.update(window(++seq, 30, 3, 5)));
  EXPECT_FALSE(m.update(window(++seq, 0, 0, 0, quality::kNonFinite)));
  EXPECT_EQ(m.skipped(), 1u);
  c = m.update(window(++seq, 31, 3, 5));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->from, DiagnosisState::healthy);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
  EXPECT_EQ(c->window_sequence, seq);
  EXPECT_GT(c->confidence, 0.5);
  // A single healthy-looking window does not clear the alarm; an interrupted run restarts.
  EXPECT_FALSE(m.update(window(++seq, 10, 3, 5)));
  EXPECT_FALSE(m.update(window(++seq, 30, 3, 5)));
  EXPECT_FALSE(m.update(window(++seq, 10, 3, 5)));
  EXPECT_FALSE(m.update(window(++seq, 10, 3, 5)));
  EXPECT_EQ(m.state(), DiagnosisState::inner_race);
  c = m.update(window(++seq, 10, 3, 5));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to, DiagnosisState::healthy);
}

TEST(HealthMonitor, WithoutBaselineUsesWindowDiagnosis) {
  HealthMonitorParams p;
  p.use_baseline = false;
  p.hysteresis_windows = 2;
  HealthMonitor m(p);
  WindowResult w = window(1, 30, 0, 0);
  w.diagnosis.state = DiagnosisState::inner_race;
  w.diagnosis.confidence = 0.9;
  EXPECT_FALSE(m.update(w));
  const auto c = m.update(w);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
}

TEST(HealthMonitor, RejectsBadParams) {
  HealthMonitorParams p;
  p.hysteresis_windows = 0;
  EXPECT_THROW(HealthMonitor{p}, std::invalid_argument);
}

TEST(DiagConfig, MachineConfigFromSidecarShape) {
  MachineConfig m;
  const auto problems = parse_with(R"({"rotating_race": "outer", "shaft_speed_hz": 11.152279469867839,
      "bearing": {"rolling_elements": 8, "element_diameter_m": 0.01, "pitch_diameter_m": 0.07,
                  "contact_angle_deg": 0.0, "designation": "planet"},
      "gearbox": {"sun_teeth": 21, "planet_teeth": 39, "ring_teeth": 99, "planets": 3,
                  "carrier_speed_hz": 4.393322215402482}})",
                                   [&](config::ObjectReader& r) { parse_machine_config(r, m); });
  EXPECT_TRUE(problems.empty()) << problems.format("test");
  EXPECT_TRUE(m.has_gearbox);
  EXPECT_NEAR(m.nominal_reference_hz(), 4.3933, 1e-4);
  EXPECT_NEAR(m.race_speed_hz(m.nominal_reference_hz()), 11.1523, 1e-4);
  EXPECT_EQ(m.designation, "planet");
}

TEST(DiagConfig, MachineConfigReportsEveryProblemWithPointer) {
  MachineConfig m;
  const auto problems = parse_with(R"({"rotating_race": "sideways",
      "bearing": {"rolling_elements": 2, "element_diameter_m": 0.08, "pitch_diameter_m": 0.07, "colour": "red"},
      "extra": 1})",
                                   [&](config::ObjectReader& r) { parse_machine_config(r, m); });
  EXPECT_TRUE(has_problem_at(problems, "/rotating_race"));
  EXPECT_TRUE(has_problem_at(problems, "/shaft_speed_hz"));  // missing
  EXPECT_TRUE(has_problem_at(problems, "/bearing/rolling_elements"));
  EXPECT_TRUE(has_problem_at(problems, "/bearing/element_diameter_m"));
  EXPECT_TRUE(has_problem_at(problems, "/bearing/colour"));
  EXPECT_TRUE(has_problem_at(problems, "/extra"));
}

TEST(DiagConfig, PlanetBearingMustTurnItsOuterRaceAndAgreeOnSpeed) {
  MachineConfig m;
  const auto problems = parse_with(R"({"rotating_race": "inner", "shaft_speed_hz": 20,
      "bearing": {"rolling_elements": 8, "element_diameter_m": 0.01, "pitch_diameter_m": 0.07},
      "gearbox": {"sun_teeth": 21, "planet_teeth": 39, "ring_teeth": 98, "carrier_speed_hz": 4.39}})",
                                   [&](config::ObjectReader& r) { parse_machine_config(r, m); });
  EXPECT_TRUE(has_problem_at(problems, "/rotating_race"));
  EXPECT_TRUE(has_problem_at(problems, "/shaft_speed_hz"));
  EXPECT_TRUE(has_problem_at(problems, "/gearbox/ring_teeth"));
}

TEST(DiagConfig, ChainParamsDefaultsAndOverrides) {
  ChainParams p;
  auto problems = parse_with(R"({"lp": {"order": 60, "fit": "baseline"}, "med": {"filter_length": 20},
      "band": {"selection": "fixed", "low_hz": 1000, "high_hz": 3000}, "families": {"harmonics": 5}})",
                             [&](config::ObjectReader& r) { parse_chain_params(r, p); });
  EXPECT_TRUE(problems.empty()) << problems.format("test");
  EXPECT_EQ(p.lp.order, 60);
  EXPECT_EQ(p.lp.fit, FitMode::baseline);
  EXPECT_EQ(p.med.filter_length, 20);
  EXPECT_EQ(p.med.max_iterations, 30);  // default kept
  EXPECT_EQ(p.band.selection, BandSelection::fixed);
  EXPECT_NO_THROW(validate(p));

  ChainParams q;
  problems = parse_with(R"({"lp": {"order": 0, "method": "magic"}, "med": {"tolerance": -1},
      "band": {"selection": "fixed"}, "families": {"harmonics": 99}, "bogus": {}})",
                        [&](config::ObjectReader& r) { parse_chain_params(r, q); });
  for (const char* ptr : {"/lp/order", "/lp/method", "/med/tolerance", "/band/high_hz", "/families/harmonics", "/bogus"})
    EXPECT_TRUE(has_problem_at(problems, ptr)) << ptr << "\n" << problems.format("test");
}

TEST(DiagConfig, HealthParams) {
  HealthMonitorParams h;
  auto problems = parse_with(R"({"baseline_windows": 50, "hysteresis_windows": 4, "use_baseline": false})",
                             [&](config::ObjectReader& r) { parse_health_params(r, h); });
  EXPECT_TRUE(problems.empty());
  EXPECT_EQ(h.baseline_windows, 50);
  EXPECT_EQ(h.hysteresis_windows, 4);
  EXPECT_FALSE(h.use_baseline);
  problems = parse_with(R"({"hysteresis_windows": 0, "x": 1})", [&](config::ObjectReader& r) { parse_health_params(r, h); });
  EXPECT_TRUE(has_problem_at(problems, "/hysteresis_windows"));
  EXPECT_TRUE(has_problem_at(problems, "/x"));
}
