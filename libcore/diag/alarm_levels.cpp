// SPDX-License-Identifier: Apache-2.0
#include "diag/alarm_levels.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace torsion::diag {
namespace {

constexpr const char* kFaultKeys[kFaultKinds] = {"inner_race", "outer_race", "ball"};

void read_margin(config::ObjectReader& r, const char* key, std::optional<double>& out) {
  if (!r.has(key)) return;
  double v = 0;
  r.optional(key, v, config::Range::closed(0, 100));
  out = v;
}

}  // namespace

const char* to_string(AlarmLevel l) noexcept {
  switch (l) {
    case AlarmLevel::cleared: return "cleared";
    case AlarmLevel::alert: return "alert";
    case AlarmLevel::danger: return "danger";
  }
  return "unknown";
}

void parse_alarm_levels(config::ObjectReader& r, AlarmLevelParams& out) {
  read_margin(r, "hysteresis_db", out.hysteresis_db);
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    config::ObjectReader f = r.object(kFaultKeys[k]);
    if (!f.valid()) continue;
    read_margin(f, "alert_margin_db", out.faults[k].alert_margin_db);
    read_margin(f, "danger_margin_db", out.faults[k].danger_margin_db);
    const auto& a = out.faults[k].alert_margin_db;
    const auto& d = out.faults[k].danger_margin_db;
    if (a && d && !(*d > *a))
      f.report("danger_margin_db", "expected more than alert_margin_db (" + std::to_string(*a) + "), got " +
                                       std::to_string(*d));
    f.finish();
  }
  r.finish();
}

void check_alarm_levels(const AlarmLevelParams& p) {
  const auto bad = [](const std::optional<double>& v) { return v && !(std::isfinite(*v) && *v >= 0); };
  if (bad(p.hysteresis_db)) throw std::invalid_argument("diagnosis.levels.hysteresis_db must be finite and >= 0");
  for (std::size_t k = 0; k < kFaultKinds; ++k) {
    const auto& f = p.faults[k];
    if (bad(f.alert_margin_db) || bad(f.danger_margin_db))
      throw std::invalid_argument(std::string("diagnosis.levels.") + kFaultKeys[k] + ": margins must be finite and >= 0");
    if (f.alert_margin_db && f.danger_margin_db && !(*f.danger_margin_db > *f.alert_margin_db))
      throw std::invalid_argument(std::string("diagnosis.levels.") + kFaultKeys[k] +
                                  ": danger_margin_db must exceed alert_margin_db");
  }
}

LevelThresholds level_thresholds(const FaultLevelParams& p, const std::optional<double>& hysteresis_db,
                                 double mean_db, double excess_db, double derived_alert_db) noexcept {
  LevelThresholds t;
  t.alert_db = p.alert_margin_db ? mean_db + *p.alert_margin_db : derived_alert_db;
  t.danger_db = p.danger_margin_db ? mean_db + *p.danger_margin_db : t.alert_db + excess_db;
  t.danger_db = std::max(t.danger_db, t.alert_db);
  t.hysteresis_db = hysteresis_db ? *hysteresis_db : 0.5 * excess_db;
  return t;
}

AlarmLevel level_vote(double score_db, AlarmLevel held, const LevelThresholds& t) noexcept {
  if (score_db >= t.danger_db) return AlarmLevel::danger;
  if (held == AlarmLevel::danger && score_db >= t.release(AlarmLevel::danger)) return AlarmLevel::danger;
  if (score_db >= t.alert_db) return AlarmLevel::alert;
  if (held != AlarmLevel::cleared && score_db >= t.release(AlarmLevel::alert)) return AlarmLevel::alert;
  return AlarmLevel::cleared;
}

}  // namespace torsion::diag
