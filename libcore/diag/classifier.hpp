// SPDX-License-Identifier: Apache-2.0
#pragma once
// From fault-family readings to one of healthy / inner_race / outer_race / ball.
//
// Fault score of a family: the mean SNR of its harmonics that no other explanation claims, plus
// sideband_weight times its sideband SNR above the noise level of a sideband reading
// (kSidebandNoiseDb). Harmonics that coincide with another fault family's comb (CWRU: 2 BPFI ~ 3
// BPFO) or with the rotating race's harmonics (2 BPFI ~ 11 x shaft) are shared and left out.
// A family with no lines of its own (the paper's planet bearing: BSF^c = 2 BPFO^c and
// 2 BSF^c = 3 BPFI^c, so every ball line is an outer-race or inner-race line) is scored by
// explaining away: all its lines, minus what the families it shares with show on their own lines -
// a real ball fault leaves the odd BPFO^c harmonics empty, a real outer-race fault fills them.
// The cage lattice: the fixed race's comb is n_b x the cage speed, so a ball fault's lattice
// n BSF +- k f_cg fills it; when the cage line shows and the ball's sidebands are about as strong as
// that comb, the comb is claimed by the lattice (docs/chain.md).
// Sidebands (f_o^c for the outer race, f_cg^c for the ball) then add their share. The best score
// above detect_db is the diagnosis; below it, healthy.
//
// Offline (one file, no baseline) the scores are judged absolutely; a monitor judges them against
// a healthy baseline instead (HealthMonitor), since a healthy planet bearing already shows lines at
// multiples of BPFI^c (varying compliance, NOTES.md).

#include <array>
#include <span>

#include "diag/chain_params.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

inline constexpr double kSidebandNoiseDb = 4.0;

// Scores (inner_race, outer_race, ball) of the first three families of `families` (the order of
// expected_families()); families not evaluated score 0. A harmonic that falls (within 2.5 bins of
// bin_hz) on another fault family's comb or on the rotating race's comb is shared: a family is
// scored on its own (unshared) harmonics when it has at least two, else on all of them minus what
// the families it shares with show on their own lines.
std::array<double, kFaultKinds> fault_scores(std::span<const FamilyResult> families,
                                             const ClassifierParams& params, double bin_hz) noexcept;

// State and confidence from scores: best score >= detect_db (after subtracting `offset_db` of each
// kind, e.g. a baseline) is a fault. Confidence: healthy 1 - e^(-d/s)/2 in (0.5, 1], d the distance
// below the threshold; fault (1 - e^(-d/s)/2)(1 - e^(-m/s)/2) in [0.25, 1], d the distance above it
// and m the margin over the runner-up; s = confidence_scale_db.
Diagnosis decide(const std::array<double, kFaultKinds>& scores, const ClassifierParams& params,
                 const std::array<double, kFaultKinds>& offset_db = {}) noexcept;

}  // namespace torsion::diag
