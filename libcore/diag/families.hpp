// SPDX-License-Identifier: Apache-2.0
#pragma once
// Fault families: the lines a bearing fault puts into the squared-envelope spectrum, and how
// strongly a spectrum shows them.
//
// A family is a fundamental f with harmonics n f (n = 1..N) and sidebands n f +- l m1 +- k m2:
// - fault on the fixed race: n BPF, no sidebands (the defect stays in the load zone); for a planet
//   bearing this is the inner race, BPFI^c (eq. 38);
// - fault on the rotating race: n BPF +- l f_race (the defect passes through the load zone once
//   per race turn); for a planet bearing (outer race) also +- k f_cg^c and the cross terms
//   n BPFO^c +- l f_o^c +- k f_cg^c (Section 4.2);
// - ball fault: n BSF +- k f_cage, BSF = 2 f_b (eq. 39: the spalled ball strikes both races once
//   per spin, so twice the spin frequency dominates), and the cage line itself, k f_cage: the cage
//   carries the spalled ball through the load zone (Randall & Antoni 2011, Section 2);
// - cage and race-rotation lines (reported; the race's comb is a nuisance comb for the classifier).
//
// Reading a family (evaluate_family): the fundamental is searched within the slip tolerance as the
// comb of N harmonics with the largest sum of log amplitudes (sub-bin steps), then each harmonic's
// peak is read within a small window around n f_found and compared with the local floor: the
// median of the spectrum within +- floor_halfwidth_fraction f around it, the peak's own bins
// excluded. The family SNR is the mean of the harmonics' SNRs, each clipped to [0, snr_clip_db]
// so that one huge line cannot carry a family. Sidebands are read against their harmonic's floor,
// modulation lines against their own.

#include <array>
#include <cstddef>
#include <span>

#include "diag/chain_params.hpp"
#include "diag/machine_config.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

struct FamilySpec {
  FamilyKind kind = FamilyKind::inner_race;
  double fundamental_hz = 0;
  double mod1_hz = 0;    // first modulating frequency (0: none)
  double mod2_hz = 0;    // second (0: none)
  bool cross_terms = false;   // also +- l m1 +- k m2
  // The first modulating frequency is itself a source that shows as a line (ball: the cage, whose
  // turn carries the spalled ball through the load zone): read k m1, k = 1..sidebands, as lines.
  bool modulation_lines = false;
};

// One line of a family as read from the spectrum: where it was expected (n f_found +- offsets)
// and its SNR against the local floor (dB, unclipped). The evidence the classifier scores.
enum class LineRole : std::uint8_t { harmonic, sideband, modulation };
struct LineReading {
  double hz = 0;
  float snr_db = 0;
  LineRole role = LineRole::harmonic;
  std::uint8_t order = 1;  // harmonic number n (sidebands: of their harmonic; modulation lines: k)
};
inline constexpr std::size_t kMaxFamilyLines = 1024;
struct FamilyLines {
  std::size_t count = 0;
  std::array<LineReading, kMaxFamilyLines> lines{};
  void clear() noexcept { count = 0; }
  void push(double hz, double snr_db, LineRole role, int order) noexcept {
    if (count < kMaxFamilyLines)
      lines[count++] = LineReading{hz, static_cast<float>(snr_db), role, static_cast<std::uint8_t>(order)};
  }
  [[nodiscard]] std::span<const LineReading> view() const noexcept { return {lines.data(), count}; }
};

struct FamilySet {
  std::size_t count = 0;
  std::array<FamilySpec, kMaxFamilies> specs{};
  double reference_hz = 0;  // the reference speed they were computed at
  double race_hz = 0;       // rotating race speed relative to the fixed race
  double cage_hz = 0;
};

// Expected families of `machine` at the measured reference speed (carrier for a planet bearing,
// else the rotating race). Order: inner_race, outer_race, ball, cage, race_rotation.
FamilySet expected_families(const MachineConfig& machine, double reference_hz) noexcept;

// An amplitude spectrum on a uniform grid: bin k at k * bin_hz.
struct SpectrumView {
  std::span<const float> amplitude;
  double bin_hz = 0;
};

// Reads `spec` from `spectrum`, harmonics limited to max_hz (band width / Nyquist). `scratch`
// (for the floor medians) must hold at least floor_scratch_size(...) floats; nothing allocates.
// When `lines` is given, every line read (harmonics, sidebands, modulation lines) is listed there.
FamilyResult evaluate_family(const FamilySpec& spec, const SpectrumView& spectrum, const FamilyParams& params,
                             double reference_hz, double max_hz, std::span<float> scratch,
                             FamilyLines* lines = nullptr) noexcept;

// Scratch needed for the floor of a family whose fundamental is at most max_fundamental_hz.
std::size_t floor_scratch_size(double max_fundamental_hz, double bin_hz, const FamilyParams& params) noexcept;

// The local floor: median of amplitude[lo, hi) without [ex_lo, ex_hi). Exposed for tests.
float local_floor(std::span<const float> amplitude, std::size_t lo, std::size_t hi, std::size_t ex_lo,
                  std::size_t ex_hi, std::span<float> scratch) noexcept;

}  // namespace torsion::diag
