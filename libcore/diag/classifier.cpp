// SPDX-License-Identifier: Apache-2.0
#include "diag/classifier.hpp"

#include <algorithm>
#include <cmath>

namespace torsion::diag {

namespace {

constexpr double kClip = 30.0;
constexpr double kLatticeMarginDb = 6.0;

// True when frequency f lies on a multiple of fundamental g (within tol_hz).
bool on_comb(double f, double g, double tol_hz) noexcept {
  if (!(g > 0)) return false;
  const double m = std::round(f / g);
  return m >= 1 && std::abs(f - m * g) <= tol_hz;
}

// Where a family's comb sits: the comb found in the spectrum when the family shows (its lines are
// then exact), else the kinematic one (a weak family's best comb is just the loudest noise).
double fundamental(const FamilyResult& f) noexcept {
  return (f.found_hz > 0 && f.snr_db >= kLineDetectDb) ? f.found_hz : f.expected_hz;
}

double clipped_snr(const FamilyResult& f, int h) noexcept {
  return std::clamp(static_cast<double>(f.harmonic_snr_db[static_cast<std::size_t>(h - 1)]), 0.0, kClip);
}

// Weighted mean clipped SNR of f's harmonics for which keep(n) holds; count through n_out.
template <class Keep>
double mean_snr(const FamilyResult& f, float odd_weight, Keep keep, int& n_out) noexcept {
  double s = 0, w = 0;
  n_out = 0;
  for (int h = 1; h <= f.harmonics; ++h) {
    if (!keep(h)) continue;
    const double wt = (h % 2 == 1) ? odd_weight : 1.0;
    s += wt * clipped_snr(f, h);
    w += wt;
    ++n_out;
  }
  return w > 0 ? s / w : 0.0;
}

}  // namespace

std::array<double, kFaultKinds> fault_scores(std::span<const FamilyResult> fam, const ClassifierParams& p,
                                             double bin_hz) noexcept {
  std::array<double, kFaultKinds> out{};
  if (fam.size() < kFaultKinds) return out;
  const double tol = std::max(2.5 * bin_hz, 1e-9);
  // Lines that are not fault lines: the rotating race's harmonics (unbalance, looseness).
  double race = 0;
  for (const auto& f : fam)
    if (f.kind == FamilyKind::race_rotation && f.evaluated) race = fundamental(f);
  // The ball family's modulation: the cage line as found in the spectrum, and only when it shows: a spalled ball modulated by the load zone once per cage
  // turn puts a line at f_cg (the l = 0 term of its lattice), and without it the lattice explains nothing.
  double cage = 0;
  for (const auto& f : fam)
    if (f.kind == FamilyKind::cage && f.evaluated && f.snr_db >= kLineDetectDb) cage = f.found_hz;
  // Sideband level of the ball's cage lattice above a sideband reading's noise, and whether a
  // fundamental lies on that lattice (see below).
  const double ball_lattice_db = fam[2].evaluated ? std::max(0.0, fam[2].sideband_snr_db - kSidebandNoiseDb) : 0.0;
  // A comb is claimed by the lattice only when the lattice's lines between its lines are nearly as
  // strong as its own (within kLatticeMarginDb): a real fixed-race fault's comb stands above them.
  // The found cage line is only as exact as a spectral bin, and its m-th multiple m times less so:
  // the tolerance grows with m (BPFI^c = 8 f_cg^c on the paper's bearing).
  auto lattice = [&](const FamilyResult& g) {
    const double fg = fundamental(g);
    const double m = cage > 0 ? std::max(1.0, std::round(fg / cage)) : 1.0;
    return cage > 0 && on_comb(fg, cage, m * std::min(tol, 0.02 * cage)) &&
           fam[2].sideband_snr_db >= g.snr_db - kLatticeMarginDb;
  };
  auto odd_weight = [](std::size_t i) { return i == 2 ? 0.5f : 1.0f; };  // ball: even harmonics strongest

  for (std::size_t i = 0; i < kFaultKinds; ++i) {
    const FamilyResult& f = fam[i];
    if (!f.evaluated) continue;
    const double fi = fundamental(f);
    // Harmonics shared with another fault family's comb or with the race's comb prove nothing alone.
    auto shared = [&](int h) {
      const double x = h * fi;
      if (on_comb(x, race, tol)) return true;
      for (std::size_t j = 0; j < kFaultKinds; ++j)
        if (j != i && fam[j].evaluated && on_comb(x, fundamental(fam[j]), tol)) return true;
      return false;
    };
    int n_excl = 0, n_all = 0;
    const double excl = mean_snr(f, odd_weight(i), [&](int h) { return !shared(h); }, n_excl);
    double score = 0;
    if (n_excl >= 2) {
      score = excl;
    } else {
      // No lines of its own (e.g. the paper's planet bearing: BSF^c = 2 BPFO^c): the family keeps what
      // the families it shares lines with do not explain on their own lines.
      score = mean_snr(f, odd_weight(i), [&](int h) { return !on_comb(h * fi, race, tol); }, n_all);
      double penalty = 0;
      for (std::size_t j = 0; j < kFaultKinds; ++j) {
        if (j == i || !fam[j].evaluated) continue;
        const double fj = fundamental(fam[j]);
        int n_other = 0;
        const double other = mean_snr(
            fam[j], odd_weight(j), [&](int h) { return !on_comb(h * fj, fi, tol) && !on_comb(h * fj, race, tol); },
            n_other);
        // ... unless those lines are themselves claimed by this family's sideband lattice (below).
        const double claimed = (i == 2 && lattice(fam[j])) ? ball_lattice_db : 0.0;
        if (n_other >= 1) penalty = std::max(penalty, other - claimed - kSidebandNoiseDb);
      }
      score -= std::max(0.0, penalty);
    }
    // A comb whose fundamental is a whole multiple of another fault family's modulation lies entirely on
    // that family's sideband lattice: for the paper's planet bearing BPFI^c = n_b f_cg^c and
    // BPFO^c = 6 f_cg^c, so a ball fault (BSF^c +- k f_cg^c, the load zone modulating the spalled
    // ball once per cage turn, with many harmonics) fills every BPFI^c line. Such a comb keeps only
    // what that lattice's own sidebands do not explain.
    if (i != 2 && lattice(f)) score -= ball_lattice_db;
    score += p.sideband_weight * std::max(0.0, f.sideband_snr_db - kSidebandNoiseDb);
    out[i] = std::max(0.0, score);
  }
  return out;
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
