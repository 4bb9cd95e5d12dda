// SPDX-License-Identifier: Apache-2.0
#include "diag/classifier.hpp"

#include <algorithm>
#include <cmath>

namespace torsion::diag {

namespace {

// Evidence of a set of lines, kept apart by role so that each role is averaged on its own.
// Line n of a pattern weighs n^-harmonic_decay: the envelope of a fault's impulses puts most of
// its evidence in the first harmonics, and the band limit takes the high ones first.
struct Evidence {
  std::array<double, 3> sum{};
  std::array<double, 3> weight{};
  void add(const LineReading& l, const ClassifierParams& p, double clip_db) noexcept {
    const auto r = static_cast<std::size_t>(l.role);
    const double w = std::pow(static_cast<double>(std::max<std::uint8_t>(l.order, 1)), -p.harmonic_decay);
    sum[r] += w * std::clamp(static_cast<double>(l.snr_db) - p.line_noise_db, 0.0, clip_db);
    weight[r] += w;
  }
  [[nodiscard]] double mean(LineRole role) const noexcept {
    const auto r = static_cast<std::size_t>(role);
    return weight[r] > 0 ? sum[r] / weight[r] : 0.0;
  }
  [[nodiscard]] double pattern(const ClassifierParams& p) const noexcept {
    return mean(LineRole::harmonic) + p.sideband_weight * mean(LineRole::sideband) +
           p.modulation_weight * mean(LineRole::modulation);
  }
};

// True when frequency f lies on a multiple of fundamental g (within tol_hz).
bool on_comb(double f, double g, double tol_hz) noexcept {
  if (!(g > 0)) return false;
  const double m = std::round(f / g);
  return m >= 1 && std::abs(f - m * g) <= tol_hz;
}

// True when a line of `sorted` (ascending hz) lies within tol_hz of f.
bool predicted(std::span<const LineReading> sorted, double f, double tol_hz) noexcept {
  auto it = std::lower_bound(sorted.begin(), sorted.end(), f - tol_hz,
                             [](const LineReading& l, double v) { return l.hz < v; });
  return it != sorted.end() && it->hz <= f + tol_hz;
}

}  // namespace

FaultEvidence fault_scores(std::span<const FamilyResult> fam, std::span<const FamilyLines> lines, double nuisance_hz,
                           const ClassifierParams& p, double snr_clip_db, double bin_hz,
                           std::span<LineReading> scratch) noexcept {
  FaultEvidence out;
  if (fam.size() < kFaultKinds || lines.size() < kFaultKinds || scratch.size() < kFaultKinds * kMaxFamilyLines)
    return out;
  const double tol = std::max(p.coincidence_bins * bin_hz, 1e-9);
  // Each hypothesis's predicted lines, nuisance lines removed, sorted by frequency.
  std::array<std::span<LineReading>, kFaultKinds> own;
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    std::size_t n = 0;
    LineReading* base = scratch.data() + i * kMaxFamilyLines;
    if (fam[i].evaluated)
      for (const LineReading& l : lines[i].view())
        if (!on_comb(l.hz, nuisance_hz, tol)) base[n++] = l;
    own[i] = std::span<LineReading>(base, n);
    std::sort(own[i].begin(), own[i].end(), [](const LineReading& a, const LineReading& b) { return a.hz < b.hz; });
  }
  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    if (!fam[i].evaluated) continue;
    Evidence mine;
    for (const LineReading& l : own[i]) mine.add(l, p, snr_clip_db);
    // The strongest competing explanation: what another hypothesis predicts beyond H's pattern,
    // within the range H makes predictions for (a rival's lines above H's highest line say nothing
    // about H: families with different fundamentals reach different heights with their harmonics).
    const double reach = own[i].empty() ? 0.0 : own[i].back().hz + tol;
    double rival = 0;
    for (std::size_t j = 0; j < kFaultKinds; ++j) {
      if (j == i || !fam[j].evaluated) continue;
      Evidence theirs;
      for (const LineReading& l : own[j])
        if (l.hz <= reach && !predicted(own[i], l.hz, tol)) theirs.add(l, p, snr_clip_db);
      rival = std::max(rival, theirs.pattern(p));
    }
    out.pattern_db[i] = mine.pattern(p);
    out.rival_db[i] = rival;
    out.scores_db[i] = std::max(0.0, out.pattern_db[i] - p.contrast_weight * rival);
  }
  return out;
}

Diagnosis diagnose(const FaultEvidence& evidence, const ClassifierParams& params,
                 const std::array<double, kFaultKinds>& offset_db) noexcept {
  Diagnosis d = decide(evidence.scores_db, params, offset_db);
  d.pattern_db = evidence.pattern_db;
  d.rival_db = evidence.rival_db;
  return d;
}

Diagnosis decide(const std::array<double, kFaultKinds>& scores, const ClassifierParams& p,
                 const std::array<double, kFaultKinds>& offset_db) noexcept {
  Diagnosis d;
  std::array<double, kFaultKinds> rel{};
  for (std::size_t i = 0; i < kFaultKinds; ++i) rel[i] = scores[i] - offset_db[i];
  d.scores_db = scores;
  std::size_t best = 0;
  for (std::size_t i = 1; i < kFaultKinds; ++i)
    if (rel[i] > rel[best]) best = i;
  double second = -1e300;
  for (std::size_t i = 0; i < kFaultKinds; ++i)
    if (i != best) second = std::max(second, rel[i]);
  const double scale = p.confidence_scale_db;
  if (rel[best] >= p.detect_db) {
    static constexpr DiagnosisState kStates[kFaultKinds] = {DiagnosisState::inner_race, DiagnosisState::outer_race,
                                                            DiagnosisState::ball};
    d.state = kStates[best];
    const double detect = 1.0 - 0.5 * std::exp(-(rel[best] - p.detect_db) / scale);
    const double margin = 1.0 - 0.5 * std::exp(-std::max(0.0, rel[best] - second) / scale);
    d.confidence = detect * margin;
  } else {
    d.state = DiagnosisState::healthy;
    d.confidence = 1.0 - 0.5 * std::exp(-(p.detect_db - rel[best]) / scale);
  }
  return d;
}

}  // namespace torsion::diag
