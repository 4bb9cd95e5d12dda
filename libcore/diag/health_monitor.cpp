// SPDX-License-Identifier: Apache-2.0
#include "diag/health_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "diag/classifier.hpp"

namespace torsion::diag {

using config::Range;

void parse_health_params(config::ObjectReader& r, HealthMonitorParams& out) {
  r.optional("baseline_windows", out.baseline_windows, Range::closed(1, 1e6));
  r.optional("hysteresis_windows", out.hysteresis_windows, Range::closed(1, 1e6));
  r.optional("margin_db", out.margin_db, Range::closed(0, 100));
  r.optional("baseline_sigma", out.baseline_sigma, Range::closed(0, 100));
  r.optional("use_baseline", out.use_baseline);
  r.finish();
}

HealthMonitor::HealthMonitor(const HealthMonitorParams& p, const ClassifierParams& c) : params_(p), classifier_(c) {
  if (p.use_baseline && p.baseline_windows < 1) throw std::invalid_argument("diagnosis.baseline_windows must be >= 1");
  if (p.hysteresis_windows < 1) throw std::invalid_argument("diagnosis.hysteresis_windows must be >= 1");
  if (!(p.margin_db >= 0)) throw std::invalid_argument("diagnosis.margin_db must be >= 0");
  if (!(p.baseline_sigma >= 0)) throw std::invalid_argument("diagnosis.baseline_sigma must be >= 0");
}

void HealthMonitor::restart_baseline() noexcept {
  state_ = pending_ = vote_ = DiagnosisState::unknown;
  confidence_ = 0;
  streak_ = taught_ = 0;
  mean_ = {};
  m2_ = {};
}

bool HealthMonitor::adopt_baseline(const Baseline& b) noexcept {
  if (!params_.use_baseline || b.windows != params_.baseline_windows) return false;
  for (std::size_t i = 0; i < kFaultKinds; ++i)
    if (!std::isfinite(b.mean[i]) || !std::isfinite(b.m2[i]) || b.m2[i] < 0) return false;
  restart_baseline();
  taught_ = b.windows;
  mean_ = b.mean;
  m2_ = b.m2;
  return true;
}

std::array<double, kFaultKinds> HealthMonitor::baseline_std() const noexcept {
  std::array<double, kFaultKinds> s{};
  if (taught_ < 2) return s;
  for (std::size_t i = 0; i < kFaultKinds; ++i) s[i] = std::sqrt(m2_[i] / (taught_ - 1));
  return s;
}

std::array<double, kFaultKinds> HealthMonitor::thresholds() const noexcept {
  std::array<double, kFaultKinds> t{};
  const auto sd = baseline_std();
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    // Never below the absolute detection threshold: a quiet baseline must not make noise a fault.
    t[i] = std::max(classifier_.detect_db, mean_[i] + std::max(params_.margin_db, params_.baseline_sigma * sd[i]));
  }
  return t;
}

std::optional<StateChange> HealthMonitor::update(const WindowResult& w) noexcept {
  if ((w.flags & quality::kFatalFlags) != 0 || w.diagnosis.state == DiagnosisState::unknown) {
    ++skipped_;
    return std::nullopt;
  }
  const auto& s = w.diagnosis.scores_db;
  if (params_.use_baseline && taught_ < params_.baseline_windows) {
    ++taught_;  // Welford
    for (std::size_t i = 0; i < kFaultKinds; ++i) {
      const double d = s[i] - mean_[i];
      mean_[i] += d / taught_;
      m2_[i] += d * (s[i] - mean_[i]);
    }
    if (taught_ < params_.baseline_windows) return std::nullopt;
    StateChange c;
    c.from = state_;
    c.to = state_ = DiagnosisState::healthy;
    c.confidence = confidence_ = 1.0;
    c.window_sequence = w.sequence;
    c.scores_db = s;
    c.baseline_db = thresholds();
    return c;
  }

  Diagnosis d;
  std::array<double, kFaultKinds> thr{};
  if (params_.use_baseline) {
    thr = thresholds();
    ClassifierParams rel = classifier_;
    rel.detect_db = 0.0;
    d = decide(s, rel, thr);
  } else {
    d = w.diagnosis;
    thr.fill(classifier_.detect_db);
  }
  vote_ = d.state;
  if (d.state == state_) {
    streak_ = 0;
    pending_ = state_;
    confidence_ = d.confidence;
    return std::nullopt;
  }
  if (d.state == pending_) {
    ++streak_;
  } else {
    pending_ = d.state;
    streak_ = 1;
  }
  if (streak_ < params_.hysteresis_windows) return std::nullopt;
  StateChange c;
  c.from = state_;
  c.to = state_ = d.state;
  c.confidence = confidence_ = d.confidence;
  c.window_sequence = w.sequence;
  c.scores_db = s;
  c.baseline_db = thr;
  streak_ = 0;
  return c;
}

}  // namespace torsion::diag
