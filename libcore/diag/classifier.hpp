// SPDX-License-Identifier: Apache-2.0
#pragma once
// From the lines read in the squared-envelope spectrum to one of healthy / inner_race /
// outer_race / ball: the diagnosis model of docs/chain.md ("Diagnosis").
//
// Each fault hypothesis H predicts a pattern of lines (diag/families.hpp): its harmonics n F_H,
// the sidebands its modulation must put around them, and (ball) the modulating cage line itself.
// The evidence of one line is how far it stands above what a noise-only reading gives,
//     e = clamp(SNR - line_noise_db, 0, snr_clip_db),
// and the evidence of a pattern is the mean over its harmonics plus sideband_weight x the mean
// over its sidebands plus modulation_weight x the mean over its modulation lines.
// One score for every hypothesis, whatever the bearing:
//     score_H = P_H - contrast_weight x max over H' != H of A_H'
// P_H: the evidence of H's own pattern. A_H': the evidence of the lines that a competing
// hypothesis H' predicts and H does not (within coincidence_bins): a fault must show its own lines
// and must not be better explained by another fault's pattern. Lines on the rotating race's comb
// (unbalance, looseness: present on healthy machines) are nuisance lines and count for nobody.
// This needs no special case for coincident geometry: on the paper's planet bearing every BPFI^c
// line sits on the ball's cage lattice (BPFI^c = n_b f_cg^c), so an inner-race fault is told from a
// ball fault by the lattice lines between the BPFI^c lines, which only a ball fault fills.
//
// Offline (one file, no baseline) the scores are judged absolutely against detect_db; a monitor
// judges them against a healthy baseline (HealthMonitor; torsion-analyze --baseline), since a
// healthy planet bearing already shows lines at multiples of BPFI^c (docs/model.md).

#include <array>
#include <span>

#include "diag/chain_params.hpp"
#include "diag/families.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

// Scores (inner_race, outer_race, ball) from the line readings of the first three families of
// `families` (the order of expected_families()); `lines[i]` belongs to `families[i]`. A family not
// evaluated scores 0 and predicts nothing. `nuisance_hz`: the rotating race's speed (0: none).
// `scratch` holds at least 2 x kMaxFamilyLines readings (sorted copies); nothing allocates.
FaultEvidence fault_scores(std::span<const FamilyResult> families,
                           std::span<const FamilyLines> lines, double nuisance_hz, const ClassifierParams& params,
                           double snr_clip_db, double bin_hz, std::span<LineReading> scratch) noexcept;

// The diagnosis of an evidence: decide() on its scores, with the evidence kept beside them.
// State and confidence from scores (decide): best score >= detect_db (after subtracting `offset_db` of each
// kind, e.g. a baseline) is a fault. Confidence: healthy 1 - e^(-d/s)/2 in (0.5, 1], d the distance
// below the threshold; fault (1 - e^(-d/s)/2)(1 - e^(-m/s)/2) in [0.25, 1], d the distance above it
// and m the margin over the runner-up; s = confidence_scale_db.
Diagnosis diagnose(const FaultEvidence& evidence, const ClassifierParams& params,
                 const std::array<double, kFaultKinds>& offset_db = {}) noexcept;
Diagnosis decide(const std::array<double, kFaultKinds>& scores, const ClassifierParams& params,
                 const std::array<double, kFaultKinds>& offset_db = {}) noexcept;

}  // namespace torsion::diag
