// SPDX-License-Identifier: Apache-2.0
// HealthMonitor's operating states (speed bands: band edges, per-band baselines and teach-in,
// out-of-band windows not judged) and alarm levels (alert/danger thresholds, hysteresis edges,
// confirming windows, the defaults derived from the baseline). Issue 11, items 3 and 4.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "config/json_reader.hpp"
#include "diag/alarm_levels.hpp"
#include "diag/health_monitor.hpp"
#include "diag/operating_state.hpp"

using namespace torsion;
using namespace torsion::diag;

namespace {

WindowResult window(std::uint64_t seq, double speed_hz, double inner, double outer = 0, double ball = 0) {
  WindowResult r;
  r.sequence = seq;
  r.reference_speed_hz = speed_hz;
  r.diagnosis.scores_db = {inner, outer, ball};
  r.diagnosis.state = DiagnosisState::healthy;
  return r;
}

std::vector<SpeedBand> two_bands() { return {{"low", 3.4, 4.0}, {"high", 4.0, 4.8}}; }

config::Problems parse(const char* text, HealthMonitorParams& out) {
  config::Problems problems;
  const auto doc = config::parse_document(text, problems);
  config::ObjectReader r(doc, "/channels/0/diagnosis", problems);
  parse_health_params(r, out);
  return problems;
}

bool has_problem_at(const config::Problems& p, const std::string& pointer) {
  for (const auto& x : p.list())
    if (x.pointer == pointer) return true;
  return false;
}

// Levels on a constant baseline (std 0, mean `mean`): alert at mean + 6, danger at mean + 12,
// hysteresis 2, one window confirms.
HealthMonitor level_monitor(double mean, int confirm = 1) {
  HealthMonitorParams p;
  p.baseline_windows = 2;
  p.hysteresis_windows = confirm;
  p.levels.hysteresis_db = 2.0;
  p.levels.faults[0].alert_margin_db = 6.0;
  p.levels.faults[0].danger_margin_db = 12.0;
  HealthMonitor m(p);
  m.update(window(1, 4.4, mean));
  EXPECT_TRUE(m.update(window(2, 4.4, mean)));  // taught: unknown -> healthy
  return m;
}

}  // namespace

TEST(SpeedBands, EdgesAreHalfOpenAndGapsHoldNothing) {
  const std::vector<SpeedBand> b = {{"low", 3.0, 4.0}, {"high", 4.0, 5.0}, {"top", 6.0, 7.0}};
  EXPECT_EQ(band_of(b, 3.0), 0U);
  EXPECT_EQ(band_of(b, std::nextafter(4.0, 0.0)), 0U);
  EXPECT_EQ(band_of(b, 4.0), 1U);  // a shared edge belongs to the upper band
  EXPECT_EQ(band_of(b, 4.999), 1U);
  EXPECT_FALSE(band_of(b, 5.0));   // the upper edge is outside
  EXPECT_FALSE(band_of(b, 5.5));   // a gap between bands
  EXPECT_FALSE(band_of(b, 2.99));
  EXPECT_EQ(band_of(b, 6.5), 2U);
  EXPECT_FALSE(band_of(b, std::numeric_limits<double>::quiet_NaN()));
  EXPECT_EQ(band_of({}, 123.0), 0U);  // no bands: one band holds every speed
}

TEST(SpeedBands, ParseReportsEveryBadBandAtItsPointer) {
  HealthMonitorParams p;
  auto problems = parse(R"({"speed_bands": [{"name": "low", "min_hz": 3.4, "max_hz": 4.0},
                                            {"name": "high", "min_hz": 4.0, "max_hz": 4.8}]})", p);
  EXPECT_TRUE(problems.empty()) << problems.format("test");
  ASSERT_EQ(p.speed_bands.size(), 2U);
  EXPECT_EQ(p.speed_bands[1].name, "high");
  EXPECT_DOUBLE_EQ(p.speed_bands[1].max_hz, 4.8);

  const char* bad[][2] = {
      {R"({"speed_bands": [{"name": "a", "min_hz": 3, "max_hz": 5}, {"name": "b", "min_hz": 4.9, "max_hz": 6}]})",
       "/channels/0/diagnosis/speed_bands/1"},  // overlap
      {R"({"speed_bands": [{"name": "a", "min_hz": 5, "max_hz": 5}]})", "/channels/0/diagnosis/speed_bands/0"},
      {R"({"speed_bands": [{"name": "a b", "min_hz": 1, "max_hz": 2}]})", "/channels/0/diagnosis/speed_bands/0"},
      {R"({"speed_bands": [{"name": "a", "min_hz": 1, "max_hz": 2}, {"name": "a", "min_hz": 3, "max_hz": 4}]})",
       "/channels/0/diagnosis/speed_bands/1"},
      {R"({"speed_bands": [{"name": "a", "min_hz": 1, "max_hz": 2, "load": 3}]})",
       "/channels/0/diagnosis/speed_bands/0/load"},
      {R"({"speed_bands": [{"name": "a", "max_hz": 2}]})", "/channels/0/diagnosis/speed_bands/0/min_hz"},
      {R"({"speed_bands": {"name": "a"}})", "/channels/0/diagnosis/speed_bands"},
  };
  for (const auto& [text, pointer] : bad) {
    HealthMonitorParams q;
    problems = parse(text, q);
    EXPECT_TRUE(has_problem_at(problems, pointer)) << text << "\n" << problems.format("test");
  }
  HealthMonitorParams q;
  q.speed_bands = {{"a", 3, 5}, {"b", 4, 6}};
  EXPECT_THROW(HealthMonitor{q}, std::invalid_argument);
}

TEST(SpeedBands, EachBandTeachesInItsOwnBaseline) {
  HealthMonitorParams p;
  p.baseline_windows = 3;
  p.speed_bands = two_bands();
  HealthMonitor m(p);
  ASSERT_EQ(m.bands(), 2U);
  std::uint64_t seq = 0;
  // Low speed teaches the low band only; the high band still teaches.
  EXPECT_FALSE(m.update(window(++seq, 3.5, 10)));
  EXPECT_FALSE(m.update(window(++seq, 3.6, 11)));
  auto c = m.update(window(++seq, 3.7, 12));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::taught);
  EXPECT_EQ(c->band, 0U);
  EXPECT_EQ(c->from, DiagnosisState::unknown);
  EXPECT_EQ(c->to, DiagnosisState::healthy);
  EXPECT_FALSE(m.teaching(0));
  EXPECT_TRUE(m.teaching(1));
  EXPECT_EQ(m.baseline_windows_seen(1), 0);
  EXPECT_NEAR(m.baseline_mean(0)[0], 11.0, 1e-12);
  // High speed: its own teach-in, on its own scores; the state stays healthy, the event says so.
  EXPECT_FALSE(m.update(window(++seq, 4.0, 20)));
  EXPECT_FALSE(m.update(window(++seq, 4.5, 20)));
  c = m.update(window(++seq, 4.7, 20));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::taught);
  EXPECT_EQ(c->band, 1U);
  EXPECT_EQ(c->from, DiagnosisState::healthy);
  EXPECT_EQ(c->to, DiagnosisState::healthy);
  EXPECT_NEAR(m.baseline_mean(1)[0], 20.0, 1e-12);
  EXPECT_NEAR(m.baseline_mean(0)[0], 11.0, 1e-12);  // untouched
  // One score, two verdicts: 18 dB is 7 above the low band's mean (a fault vote), 2 below the high's.
  EXPECT_FALSE(m.update(window(++seq, 4.2, 18)));
  EXPECT_EQ(m.last_vote(), DiagnosisState::healthy);
  EXPECT_FALSE(m.update(window(++seq, 3.5, 18)));
  EXPECT_EQ(m.last_vote(), DiagnosisState::inner_race);
  EXPECT_EQ(m.current_band(), 0U);
}

TEST(SpeedBands, OutOfBandWindowsAreCountedNotJudged) {
  HealthMonitorParams p;
  p.baseline_windows = 2;
  p.hysteresis_windows = 3;
  p.speed_bands = two_bands();
  HealthMonitor m(p);
  std::uint64_t seq = 0;
  // Out-of-band windows do not teach either.
  EXPECT_FALSE(m.update(window(++seq, 5.0, 10)));
  EXPECT_EQ(m.baseline_windows_seen(0) + m.baseline_windows_seen(1), 0);
  EXPECT_FALSE(m.update(window(++seq, 3.5, 10)));
  ASSERT_TRUE(m.update(window(++seq, 3.5, 10)));
  // A huge score at a speed outside every band: not a vote, the state stays.
  for (int i = 0; i < 5; ++i) {
    EXPECT_FALSE(m.update(window(++seq, 3.39, 40)));
    EXPECT_FALSE(m.current_band());
  }
  EXPECT_EQ(m.state(), DiagnosisState::healthy);
  EXPECT_EQ(m.out_of_band(), 6U);
  // Nor do they break a run: two fault votes, an out-of-band window, the third vote confirms.
  EXPECT_FALSE(m.update(window(++seq, 3.5, 40)));
  EXPECT_FALSE(m.update(window(++seq, 3.5, 40)));
  EXPECT_FALSE(m.update(window(++seq, 4.8, 40)));  // the high band's upper edge is outside it
  const auto c = m.update(window(++seq, 3.5, 40));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
  EXPECT_EQ(m.out_of_band(), 7U);
  EXPECT_EQ(m.skipped(), 0U);
}

TEST(SpeedBands, AdoptedBaselinesArePerBand) {
  HealthMonitorParams p;
  p.baseline_windows = 2;
  p.speed_bands = two_bands();
  HealthMonitor m(p);
  Baseline b{2, {10, 0, 0}, {0, 0, 0}};
  EXPECT_TRUE(m.adopt_baseline(b, 1));
  EXPECT_FALSE(m.adopt_baseline(b, 2));  // no such band
  EXPECT_TRUE(m.teaching(0));
  EXPECT_FALSE(m.teaching(1));
  EXPECT_FALSE(m.update(window(1, 4.4, 30)));  // judged against band 1 at once: a fault vote
  EXPECT_EQ(m.last_vote(), DiagnosisState::inner_race);
  EXPECT_FALSE(m.update(window(2, 3.5, 30)));  // band 0 teaches (even on this)
  EXPECT_EQ(m.baseline_windows_seen(0), 1);
}

TEST(AlarmLevels, VoteEntersAtThresholdAndLeavesBelowRelease) {
  const LevelThresholds t{6.0, 12.0, 2.0};
  using L = AlarmLevel;
  EXPECT_EQ(level_vote(5.999, L::cleared, t), L::cleared);
  EXPECT_EQ(level_vote(6.0, L::cleared, t), L::alert);
  EXPECT_EQ(level_vote(4.0, L::alert, t), L::alert);  // at the release: held
  EXPECT_EQ(level_vote(3.999, L::alert, t), L::cleared);
  EXPECT_EQ(level_vote(5.0, L::cleared, t), L::cleared);  // from below, the entry again
  EXPECT_EQ(level_vote(11.999, L::alert, t), L::alert);
  EXPECT_EQ(level_vote(12.0, L::alert, t), L::danger);
  EXPECT_EQ(level_vote(10.0, L::danger, t), L::danger);
  EXPECT_EQ(level_vote(9.999, L::danger, t), L::alert);
  EXPECT_EQ(level_vote(3.0, L::danger, t), L::cleared);
  EXPECT_EQ(level_vote(13.0, L::cleared, t), L::danger);
}

TEST(AlarmLevels, HysteresisEdgesThroughTheMonitor) {
  HealthMonitor m = level_monitor(0.0);
  std::uint64_t seq = 2;
  EXPECT_FALSE(m.update(window(++seq, 4.4, 5.999)));
  auto c = m.update(window(++seq, 4.4, 6.0));  // entered at the threshold
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::state_change);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
  EXPECT_EQ(c->level_to, AlarmLevel::alert);
  EXPECT_EQ(c->fault, 0);
  EXPECT_DOUBLE_EQ(c->score_db, 6.0);
  EXPECT_DOUBLE_EQ(c->threshold_db, 6.0);
  EXPECT_DOUBLE_EQ(c->baseline_db, 0.0);
  EXPECT_FALSE(m.update(window(++seq, 4.4, 4.0)));  // below the threshold, not below its release
  EXPECT_EQ(m.state(), DiagnosisState::inner_race);
  c = m.update(window(++seq, 4.4, 12.0));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::level_change);
  EXPECT_EQ(c->from, DiagnosisState::inner_race);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
  EXPECT_EQ(c->level_from, AlarmLevel::alert);
  EXPECT_EQ(c->level_to, AlarmLevel::danger);
  EXPECT_DOUBLE_EQ(c->threshold_db, 12.0);
  EXPECT_FALSE(m.update(window(++seq, 4.4, 10.0)));  // danger held at its release
  c = m.update(window(++seq, 4.4, 9.99));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->level_to, AlarmLevel::alert);
  EXPECT_DOUBLE_EQ(c->threshold_db, 10.0);  // the release crossed
  c = m.update(window(++seq, 4.4, 3.99));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::state_change);
  EXPECT_EQ(c->to, DiagnosisState::healthy);
  EXPECT_EQ(c->level_to, AlarmLevel::cleared);
  EXPECT_EQ(c->fault, 0);  // what was cleared
  EXPECT_DOUBLE_EQ(c->threshold_db, 4.0);
}

TEST(AlarmLevels, ThresholdsAreRelativeToTheBandsBaseline) {
  HealthMonitor m = level_monitor(10.0);
  const auto t = m.level_thresholds(0)[0];
  EXPECT_DOUBLE_EQ(t.alert_db, 16.0);
  EXPECT_DOUBLE_EQ(t.danger_db, 22.0);
  const auto c = m.update(window(3, 4.4, 22.5));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->level_to, AlarmLevel::danger);  // straight to danger
  EXPECT_DOUBLE_EQ(c->threshold_db, 22.0);
  EXPECT_DOUBLE_EQ(c->baseline_db, 10.0);
}

TEST(AlarmLevels, ConfirmingWindowsAndTheLowestLevelOfTheRun) {
  HealthMonitor m = level_monitor(0.0, 3);
  std::uint64_t seq = 2;
  EXPECT_FALSE(m.update(window(++seq, 4.4, 13)));  // danger
  EXPECT_FALSE(m.update(window(++seq, 4.4, 7)));   // alert
  auto c = m.update(window(++seq, 4.4, 13));       // danger: the run confirms, at its lowest level
  ASSERT_TRUE(c);
  EXPECT_EQ(c->to, DiagnosisState::inner_race);
  EXPECT_EQ(c->level_to, AlarmLevel::alert);
  EXPECT_FALSE(m.update(window(++seq, 4.4, 13)));
  EXPECT_FALSE(m.update(window(++seq, 4.4, 13)));
  EXPECT_FALSE(m.update(window(++seq, 4.4, 7)));  // an alert window restarts the level run
  EXPECT_FALSE(m.update(window(++seq, 4.4, 13)));
  EXPECT_FALSE(m.update(window(++seq, 4.4, 13)));
  c = m.update(window(++seq, 4.4, 13));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->event, MonitorEvent::level_change);
  EXPECT_EQ(c->level_to, AlarmLevel::danger);
  EXPECT_EQ(m.level(), AlarmLevel::danger);
}

TEST(AlarmLevels, DefaultsDeriveFromTheBaselineMargin) {
  HealthMonitorParams p;  // margin 6, sigma 3, detect 3: no level configured
  p.baseline_windows = 4;
  HealthMonitor m(p);
  for (const double s : {10.0, 12.0, 10.0, 12.0}) m.update(window(1, 4.4, s, -5.0, 1.0));
  const double sd = m.baseline_std()[0];  // sqrt(4/3) = 1.155: 3 sd = 3.46 < 6
  ASSERT_NEAR(sd, std::sqrt(4.0 / 3.0), 1e-12);
  const auto t = m.level_thresholds()[0];
  EXPECT_DOUBLE_EQ(t.alert_db, 11.0 + 6.0);
  EXPECT_DOUBLE_EQ(t.danger_db, 11.0 + 12.0);
  EXPECT_DOUBLE_EQ(t.hysteresis_db, 3.0);
  EXPECT_DOUBLE_EQ(m.thresholds()[0], t.alert_db);
  // A quiet score (-5 + 6 = 1 dB): the detection threshold floors the alert; the danger stays above it.
  EXPECT_DOUBLE_EQ(m.level_thresholds()[1].alert_db, 3.0);
  EXPECT_DOUBLE_EQ(m.level_thresholds()[1].danger_db, 9.0);
  EXPECT_DOUBLE_EQ(m.level_thresholds()[2].alert_db, 7.0);
  p.baseline_sigma = 10;  // 10 sd = 11.5 > 6: the spread sets the margin
  HealthMonitor wide(p);
  for (const double s : {10.0, 12.0, 10.0, 12.0}) wide.update(window(1, 4.4, s));
  const double e = 10 * sd;
  EXPECT_NEAR(wide.level_thresholds()[0].danger_db, 11.0 + 2 * e, 1e-9);
  EXPECT_NEAR(wide.level_thresholds()[0].hysteresis_db, e / 2, 1e-9);
}

TEST(AlarmLevels, ParseChecksMarginsAndTheirOrder) {
  HealthMonitorParams p;
  auto problems = parse(R"({"levels": {"hysteresis_db": 1.5, "ball": {"alert_margin_db": 4, "danger_margin_db": 9}}})", p);
  EXPECT_TRUE(problems.empty()) << problems.format("test");
  ASSERT_TRUE(p.levels.hysteresis_db);
  EXPECT_DOUBLE_EQ(*p.levels.hysteresis_db, 1.5);
  EXPECT_DOUBLE_EQ(p.levels.faults[2].danger_margin_db.value_or(0), 9.0);
  EXPECT_FALSE(p.levels.faults[0].alert_margin_db);
  const char* bad[][2] = {
      {R"({"levels": {"inner_race": {"alert_margin_db": 8, "danger_margin_db": 8}}})",
       "/channels/0/diagnosis/levels/inner_race/danger_margin_db"},
      {R"({"levels": {"hysteresis_db": -1}})", "/channels/0/diagnosis/levels/hysteresis_db"},
      {R"({"levels": {"cage": {}}})", "/channels/0/diagnosis/levels/cage"},
      {R"({"levels": {"outer_race": {"alert_db": 3}}})", "/channels/0/diagnosis/levels/outer_race/alert_db"},
  };
  for (const auto& [text, pointer] : bad) {
    HealthMonitorParams q;
    problems = parse(text, q);
    EXPECT_TRUE(has_problem_at(problems, pointer)) << text << "\n" << problems.format("test");
  }
  HealthMonitorParams q;
  q.levels.faults[1].alert_margin_db = 5;
  q.levels.faults[1].danger_margin_db = 4;
  EXPECT_THROW(HealthMonitor{q}, std::invalid_argument);
}

TEST(AlarmLevels, WithoutBaselineTheDetectionThresholdIsTheAlert) {
  HealthMonitorParams p;
  p.use_baseline = false;
  p.hysteresis_windows = 1;
  p.speed_bands = two_bands();
  HealthMonitor m(p);
  const auto t = m.level_thresholds()[0];
  EXPECT_DOUBLE_EQ(t.alert_db, 3.0);
  EXPECT_DOUBLE_EQ(t.danger_db, 9.0);
  WindowResult w = window(1, 5.0, 30);
  w.diagnosis.state = DiagnosisState::inner_race;
  EXPECT_FALSE(m.update(w));  // out of band: no verdict even without a baseline
  w.reference_speed_hz = 4.4;
  const auto c = m.update(w);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->level_to, AlarmLevel::danger);
}
