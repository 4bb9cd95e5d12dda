// SPDX-License-Identifier: Apache-2.0
#include "diag/families.hpp"

#include <algorithm>
#include <cmath>

namespace torsion::diag {

namespace {

constexpr std::size_t kMaxFloorHalfBins = 4096;
constexpr std::size_t kMaxCombCandidates = 4000;
constexpr double kTiny = 1e-30;

FamilySpec make(FamilyKind kind, double f, double m1 = 0, double m2 = 0, bool cross = false,
                bool modulation_lines = false) {
  FamilySpec s;
  s.kind = kind;
  s.fundamental_hz = f;
  s.mod1_hz = m1;
  s.mod2_hz = m2;
  s.cross_terms = cross;
  s.modulation_lines = modulation_lines;
  return s;
}

// Largest amplitude within +-halfwidth bins of `centre_bin`; returns its bin through `at`.
float peak_near(std::span<const float> a, double centre_bin, std::size_t halfwidth, std::size_t& at) noexcept {
  const auto c = static_cast<std::ptrdiff_t>(std::lround(centre_bin));
  const auto n = static_cast<std::ptrdiff_t>(a.size());
  const auto hw = static_cast<std::ptrdiff_t>(halfwidth);
  float best = -1.0f;
  at = 0;
  for (std::ptrdiff_t k = std::max<std::ptrdiff_t>(1, c - hw); k <= std::min(n - 1, c + hw); ++k) {
    if (a[static_cast<std::size_t>(k)] > best) {
      best = a[static_cast<std::size_t>(k)];
      at = static_cast<std::size_t>(k);
    }
  }
  return std::max(best, 0.0f);
}

double snr_db_of(float peak, float floor) noexcept {
  if (!(peak > 0)) return 0.0;
  return 20.0 * std::log10(static_cast<double>(peak) / std::max(static_cast<double>(floor), kTiny));
}

std::size_t floor_halfwidth_bins(double f0_hz, double bin_hz, const FamilyParams& p) noexcept {
  const double w = std::ceil(p.floor_halfwidth_fraction * f0_hz / bin_hz);
  return std::clamp<std::size_t>(static_cast<std::size_t>(std::max(0.0, w)), 8, kMaxFloorHalfBins);
}

}  // namespace

FamilySet expected_families(const MachineConfig& m, double reference_hz) noexcept {
  FamilySet set;
  set.reference_hz = reference_hz;
  if (!(reference_hz > 0)) return set;
  model::BearingFrequencies bf;
  if (m.has_gearbox) {
    const auto p = model::planetary_frequencies(m.gearbox.teeth, m.bearing, reference_hz);  // eqs 32-39
    bf = p.bearing;
    set.race_hz = p.planet_rel_carrier_hz;
  } else if (m.rotating_race == RotatingRace::inner) {
    bf = model::fixed_axis_bearing_frequencies(m.bearing, reference_hz);
    set.race_hz = reference_hz;
  } else {
    bf = model::bearing_frequencies(m.bearing, 0.0, reference_hz);
    set.race_hz = reference_hz;
  }
  set.cage_hz = std::abs(bf.cage_hz);
  const double race = set.race_hz;
  const double cage = set.cage_hz;
  if (m.rotating_race == RotatingRace::inner) {
    set.specs[0] = make(FamilyKind::inner_race, bf.bpfi_hz, race);  // defect turns through the load zone
    set.specs[1] = make(FamilyKind::outer_race, bf.bpfo_hz);        // defect stays in the load zone
  } else {
    set.specs[0] = make(FamilyKind::inner_race, bf.bpfi_hz);  // eq. 38: fixed in the carrier frame
    // eq. 37 and Section 4.2: n BPFO^c +- l f_o^c +- k f_cg^c
    set.specs[1] = make(FamilyKind::outer_race, bf.bpfo_hz, race, cage, true);
  }
  set.specs[2] = make(FamilyKind::ball, bf.bsf_hz, cage, 0, false, true);  // eq. 39, and the cage line
  set.specs[3] = make(FamilyKind::cage, cage);
  set.specs[4] = make(FamilyKind::race_rotation, race);
  set.count = 5;
  return set;
}

std::size_t floor_scratch_size(double max_fundamental_hz, double bin_hz, const FamilyParams& p) noexcept {
  if (!(bin_hz > 0)) return 2 * kMaxFloorHalfBins + 2;
  return 2 * floor_halfwidth_bins(max_fundamental_hz, bin_hz, p) + 2;
}

float local_floor(std::span<const float> a, std::size_t lo, std::size_t hi, std::size_t ex_lo, std::size_t ex_hi,
                  std::span<float> scratch) noexcept {
  hi = std::min(hi, a.size());
  std::size_t n = 0;
  for (std::size_t k = lo; k < hi && n < scratch.size(); ++k) {
    if (k >= ex_lo && k < ex_hi) continue;
    scratch[n++] = a[k];
  }
  if (n == 0) return 0.0f;
  auto mid = scratch.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(scratch.begin(), mid, scratch.begin() + static_cast<std::ptrdiff_t>(n));
  return *mid;
}

FamilyResult evaluate_family(const FamilySpec& spec, const SpectrumView& sv, const FamilyParams& p,
                             double reference_hz, double max_hz, std::span<float> scratch,
                             FamilyLines* lines) noexcept {
  if (lines != nullptr) lines->clear();
  FamilyResult r;
  r.kind = spec.kind;
  r.expected_hz = spec.fundamental_hz;
  r.expected_order = reference_hz > 0 ? spec.fundamental_hz / reference_hz : 0.0;
  const double bin = sv.bin_hz;
  const auto& a = sv.amplitude;
  const double f0 = spec.fundamental_hz;
  const double tol = p.slip_tolerance;
  max_hz = std::min(max_hz, bin * static_cast<double>(a.size() - 1));
  if (!(f0 > 0) || !(bin > 0) || a.size() < 16 || f0 * (1 + tol) >= max_hz || f0 < 2 * bin) return r;

  const int n_harm = std::min(p.harmonics, static_cast<int>(std::floor(max_hz / (f0 * (1 + tol)))));
  if (n_harm < 1) return r;

  // Comb search for the fundamental within the slip tolerance (sum of log amplitudes).
  double f_found = f0;
  if (tol > 0) {
    const double lo = f0 * (1 - tol);
    const double hi = f0 * (1 + tol);
    double step = 0.5 * bin / n_harm;
    step = std::max(step, (hi - lo) / static_cast<double>(kMaxCombCandidates));
    double best = -1e300;
    for (double f = lo; f <= hi; f += step) {
      double s = 0;
      for (int n = 1; n <= n_harm; ++n) {
        const double x = n * f / bin;
        const auto k = static_cast<std::size_t>(x);
        if (k + 1 >= a.size()) break;
        const float v = std::max(a[k], a[k + 1]);
        s += std::log(static_cast<double>(v) + kTiny);
      }
      if (s > best) {
        best = s;
        f_found = f;
      }
    }
  }
  r.found_hz = f_found;
  const double ratio = f_found / f0;

  const std::size_t fw = floor_halfwidth_bins(f0, bin, p);
  double score = 0, wsum = 0, sb_sum = 0;
  int sb_count = 0, found = 0;
  const double clip = p.snr_clip_db;
  auto clipped = [clip](double v) { return std::clamp(v, 0.0, clip); };

  for (int n = 1; n <= n_harm; ++n) {
    const double centre = n * f_found / bin;
    std::size_t at = 0;
    const float peak = peak_near(a, centre, 1, at);
    const auto c = static_cast<std::size_t>(std::lround(centre));
    const std::size_t lo = c > fw ? c - fw : 1;
    const float floor = local_floor(a, lo, c + fw + 1, c >= 2 ? c - 2 : 0, c + 3, scratch);
    const double snr = snr_db_of(peak, floor);
    r.harmonic_snr_db[static_cast<std::size_t>(n - 1)] = static_cast<float>(snr);
    r.harmonic_hz[static_cast<std::size_t>(n - 1)] = static_cast<float>(static_cast<double>(at) * bin);
    if (snr >= kLineDetectDb) ++found;
    score += clipped(snr);
    wsum += 1.0;
    if (lines != nullptr) lines->push(n * f_found, snr, LineRole::harmonic, n);

    // Sidebands around this harmonic, read against the same floor.
    auto sideband = [&](double offset_hz) {
      const double f = n * f_found + offset_hz;
      if (f <= 0 || f >= max_hz || std::abs(offset_hz) < 3 * bin) return;
      std::size_t where = 0;
      const float v = peak_near(a, f / bin, 1, where);
      const double sb_snr = snr_db_of(v, floor);
      sb_sum += clipped(sb_snr);
      ++sb_count;
      if (lines != nullptr) lines->push(f, sb_snr, LineRole::sideband, n);
    };
    for (int l = 1; l <= p.sidebands; ++l) {
      if (spec.mod1_hz > 0) {
        sideband(+l * spec.mod1_hz * ratio);
        sideband(-l * spec.mod1_hz * ratio);
      }
      if (spec.mod2_hz > 0) {
        sideband(+l * spec.mod2_hz * ratio);
        sideband(-l * spec.mod2_hz * ratio);
      }
      if (spec.cross_terms && spec.mod1_hz > 0 && spec.mod2_hz > 0) {
        for (int k = 1; k <= p.sidebands; ++k) {
          const double m1 = l * spec.mod1_hz * ratio;
          const double m2 = k * spec.mod2_hz * ratio;
          sideband(+m1 + m2);
          sideband(+m1 - m2);
          sideband(-m1 + m2);
          sideband(-m1 - m2);
        }
      }
    }
  }
  // The modulating source's own lines (ball: k f_cage), each against its own local floor.
  if (spec.modulation_lines && spec.mod1_hz > 0) {
    const double m = spec.mod1_hz * ratio;
    const std::size_t mw = std::min(floor_halfwidth_bins(m, bin, p), scratch.size() / 2 - 1);
    for (int k = 1; k <= std::max(1, p.sidebands); ++k) {
      const double centre = k * m / bin;
      if (centre < 4 || k * m >= max_hz) break;
      std::size_t at = 0;
      const float peak = peak_near(a, centre, 1, at);
      const auto c = static_cast<std::size_t>(std::lround(centre));
      const float floor = local_floor(a, c > mw ? c - mw : 1, c + mw + 1, c - 2, c + 3, scratch);
      if (lines != nullptr) lines->push(k * m, snr_db_of(peak, floor), LineRole::modulation, k);
    }
  }
  r.evaluated = true;
  r.harmonics = static_cast<std::uint8_t>(n_harm);
  r.harmonics_found = static_cast<std::uint8_t>(found);
  r.snr_db = wsum > 0 ? score / wsum : 0.0;
  r.sideband_snr_db = sb_count > 0 ? sb_sum / sb_count : 0.0;
  return r;
}

}  // namespace torsion::diag
