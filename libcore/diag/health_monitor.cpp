// SPDX-License-Identifier: Apache-2.0
#include "diag/health_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diag/classifier.hpp"

namespace torsion::diag {

using config::Range;

namespace {

bool is_fault(DiagnosisState s) noexcept {
  return s == DiagnosisState::inner_race || s == DiagnosisState::outer_race || s == DiagnosisState::ball;
}
// Score index of a fault state (the order of scores_db).
std::size_t fault_index(DiagnosisState s) noexcept { return static_cast<std::size_t>(s) - 1; }

}  // namespace

void parse_health_params(config::ObjectReader& r, HealthMonitorParams& out) {
  r.optional("baseline_windows", out.baseline_windows, Range::closed(1, 1e6));
  r.optional("hysteresis_windows", out.hysteresis_windows, Range::closed(1, 1e6));
  r.optional("margin_db", out.margin_db, Range::closed(0, 100));
  r.optional("baseline_sigma", out.baseline_sigma, Range::closed(0, 100));
  r.optional("use_baseline", out.use_baseline);
  parse_speed_bands(r, out.speed_bands);
  if (config::ObjectReader levels = r.object("levels"); levels.valid()) parse_alarm_levels(levels, out.levels);
  r.finish();
}

HealthMonitor::HealthMonitor(const HealthMonitorParams& p, const ClassifierParams& c)
    : params_(p), classifier_(c), bands_(std::max<std::size_t>(p.speed_bands.size(), 1)) {
  if (p.use_baseline && p.baseline_windows < 1) throw std::invalid_argument("diagnosis.baseline_windows must be >= 1");
  if (p.hysteresis_windows < 1) throw std::invalid_argument("diagnosis.hysteresis_windows must be >= 1");
  if (!(p.margin_db >= 0)) throw std::invalid_argument("diagnosis.margin_db must be >= 0");
  if (!(p.baseline_sigma >= 0)) throw std::invalid_argument("diagnosis.baseline_sigma must be >= 0");
  check_speed_bands(p.speed_bands);
  check_alarm_levels(p.levels);
}

void HealthMonitor::restart_baseline() noexcept {
  state_ = pending_ = vote_ = DiagnosisState::unknown;
  level_ = run_level_ = pending_level_ = AlarmLevel::cleared;
  confidence_ = 0;
  streak_ = level_streak_ = 0;
  current_.reset();
  std::fill(bands_.begin(), bands_.end(), Baseline{});
}

bool HealthMonitor::adopt_baseline(const Baseline& b, std::size_t band) noexcept {
  if (!params_.use_baseline || band >= bands_.size() || b.windows != params_.baseline_windows) return false;
  for (std::size_t i = 0; i < kFaultKinds; ++i)
    if (!std::isfinite(b.mean[i]) || !std::isfinite(b.m2[i]) || b.m2[i] < 0) return false;
  state_ = pending_ = vote_ = DiagnosisState::unknown;
  level_ = AlarmLevel::cleared;
  streak_ = level_streak_ = 0;
  confidence_ = 0;
  bands_[band] = b;
  return true;
}

bool HealthMonitor::teaching(std::size_t band) const noexcept {
  return params_.use_baseline && band < bands_.size() && bands_[band].windows < params_.baseline_windows;
}

std::array<double, kFaultKinds> HealthMonitor::baseline_std(std::size_t band) const noexcept {
  std::array<double, kFaultKinds> s{};
  const Baseline& b = bands_.at(band);
  if (b.windows < 2) return s;
  for (std::size_t i = 0; i < kFaultKinds; ++i) s[i] = std::sqrt(b.m2[i] / (b.windows - 1));
  return s;
}

std::array<LevelThresholds, kFaultKinds> HealthMonitor::level_thresholds(std::size_t band) const noexcept {
  std::array<LevelThresholds, kFaultKinds> t{};
  const auto sd = baseline_std(band);
  const auto& mean = bands_.at(band).mean;
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    const double m = params_.use_baseline ? mean[i] : 0.0;
    const double excess = params_.use_baseline ? std::max(params_.margin_db, params_.baseline_sigma * sd[i]) : params_.margin_db;
    // Never below the absolute detection threshold: a quiet baseline must not make noise a fault.
    const double alert = params_.use_baseline ? std::max(classifier_.detect_db, m + excess) : classifier_.detect_db;
    t[i] = diag::level_thresholds(params_.levels.faults[i], params_.levels.hysteresis_db, m, excess, alert);
  }
  return t;
}

std::array<double, kFaultKinds> HealthMonitor::thresholds(std::size_t band) const noexcept {
  std::array<double, kFaultKinds> a{};
  const auto t = level_thresholds(band);
  for (std::size_t i = 0; i < kFaultKinds; ++i) a[i] = t[i].alert_db;
  return a;
}

std::optional<StateChange> HealthMonitor::update(const WindowResult& w) noexcept {
  if ((w.flags & quality::kFatalFlags) != 0 || w.diagnosis.state == DiagnosisState::unknown) {
    ++skipped_;
    return std::nullopt;
  }
  current_ = band_of(params_.speed_bands, w.reference_speed_hz);
  if (!current_) {
    ++out_of_band_;
    return std::nullopt;
  }
  return teaching(*current_) ? learn(w, *current_) : judge(w, *current_);
}

std::optional<StateChange> HealthMonitor::learn(const WindowResult& w, std::size_t band) noexcept {
  Baseline& b = bands_[band];
  const auto& s = w.diagnosis.scores_db;
  ++b.windows;  // Welford
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    const double d = s[i] - b.mean[i];
    b.mean[i] += d / b.windows;
    b.m2[i] += d * (s[i] - b.mean[i]);
  }
  if (b.windows < params_.baseline_windows) return std::nullopt;
  if (state_ != DiagnosisState::unknown) return change(MonitorEvent::taught, state_, level_, w, band);
  StateChange c = change(MonitorEvent::taught, DiagnosisState::healthy, AlarmLevel::cleared, w, band);
  state_ = pending_ = DiagnosisState::healthy;
  confidence_ = c.confidence = 1.0;
  return c;
}

std::optional<StateChange> HealthMonitor::judge(const WindowResult& w, std::size_t band) noexcept {
  const auto& s = w.diagnosis.scores_db;
  const auto thr = level_thresholds(band);
  Diagnosis d = w.diagnosis;
  if (params_.use_baseline) {
    std::array<double, kFaultKinds> alert{};
    for (std::size_t i = 0; i < kFaultKinds; ++i) alert[i] = thr[i].alert_db;
    ClassifierParams rel = classifier_;
    rel.detect_db = 0.0;
    d = decide(s, rel, alert);
  }
  // A confirmed fault is held down to its alert release (hysteresis on the score, not only in time).
  if (is_fault(state_) && d.state == DiagnosisState::healthy &&
      s[fault_index(state_)] >= thr[fault_index(state_)].release(AlarmLevel::alert)) {
    d.state = state_;
    d.confidence = confidence_;
  }
  vote_ = d.state;
  AlarmLevel level = AlarmLevel::cleared;
  if (is_fault(d.state)) {
    const std::size_t k = fault_index(d.state);
    level = std::max(AlarmLevel::alert, level_vote(s[k], d.state == state_ ? level_ : AlarmLevel::cleared, thr[k]));
  }
  if (d.state == state_) {
    streak_ = 0;
    pending_ = state_;
    confidence_ = d.confidence;
    return level_step(level, w, band);
  }
  level_streak_ = 0;
  if (d.state == pending_ && streak_ > 0) {
    ++streak_;
    run_level_ = std::min(run_level_, level);
  } else {
    pending_ = d.state;
    streak_ = 1;
    run_level_ = level;
  }
  if (streak_ < params_.hysteresis_windows) return std::nullopt;
  StateChange c = change(MonitorEvent::state_change, d.state, run_level_, w, band);
  c.confidence = confidence_ = d.confidence;
  state_ = d.state;
  level_ = run_level_;
  streak_ = 0;
  return c;
}

std::optional<StateChange> HealthMonitor::level_step(AlarmLevel vote, const WindowResult& w, std::size_t band) noexcept {
  if (vote == level_) {
    level_streak_ = 0;
    return std::nullopt;
  }
  if (vote == pending_level_ && level_streak_ > 0) {
    ++level_streak_;
  } else {
    pending_level_ = vote;
    level_streak_ = 1;
  }
  if (level_streak_ < params_.hysteresis_windows) return std::nullopt;
  StateChange c = change(MonitorEvent::level_change, state_, vote, w, band);
  c.confidence = confidence_;
  level_ = vote;
  level_streak_ = 0;
  return c;
}

StateChange HealthMonitor::change(MonitorEvent e, DiagnosisState to, AlarmLevel level_to, const WindowResult& w,
                                  std::size_t band) const noexcept {
  StateChange c;
  c.event = e;
  c.from = state_;
  c.to = to;
  c.level_from = level_;
  c.level_to = level_to;
  c.confidence = confidence_;
  c.window_sequence = w.sequence;
  c.band = band;
  c.scores_db = w.diagnosis.scores_db;
  const auto thr = level_thresholds(band);
  for (std::size_t i = 0; i < kFaultKinds; ++i) c.alert_db[i] = thr[i].alert_db;
  const DiagnosisState about = is_fault(to) ? to : state_;
  if (e == MonitorEvent::taught || !is_fault(about)) return c;
  const std::size_t k = fault_index(about);
  c.fault = static_cast<int>(k);
  c.score_db = c.scores_db[k];
  c.baseline_db = params_.use_baseline ? bands_[band].mean[k] : 0.0;
  if (level_to > level_) {
    c.threshold_db = thr[k].entry(level_to);
  } else if (level_to < level_) {
    c.threshold_db = thr[k].release(static_cast<AlarmLevel>(static_cast<int>(level_to) + 1));
  } else {
    c.threshold_db = thr[k].entry(level_to == AlarmLevel::cleared ? AlarmLevel::alert : level_to);
  }
  return c;
}

}  // namespace torsion::diag
