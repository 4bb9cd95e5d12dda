// SPDX-License-Identifier: Apache-2.0
#pragma once
// Spectral kurtosis and the fast kurtogram (Antoni, MSSP 21 (2007) 108), to choose the band in
// which the window is most impulsive and so where to demodulate.
//
// The band tree is Antoni's 1/3-binary tree: level 0 is the whole band [0, 1/2]; level k holds
// 2^k bands of width 2^-(k+1); for k >= 1, between k and k+1 sits level k + log2(3) - 1 (k + 0.585, Antoni's
// "1.6, 2.6, ...") with 3 * 2^(k-1) bands of width 1/(3 * 2^k). Up to max_level (an integer level).
//
// Each band's complex envelope is obtained by masking the window's one-sided spectrum to the band
// and an inverse FFT of the band's bins alone (shifted to baseband, i.e. decimated by the band's
// share of the spectrum): an FFT-domain equivalent of Antoni's quasi-analytic filter bank, with
// ideal (brick-wall) band edges instead of his 16-tap filters; bands of a 1/3 level whose bins do
// not divide exactly are zero-padded to a common FFT size (docs/dsp.md). The spectral kurtosis of
// a band is that of its complex envelope c:  SK = <|c|^4> / <|c|^2>^2 - 2  (0 for Gaussian noise,
// positive for impulses).
//
// Frame edges: a strong low-order line (the IAS carries many) that is not periodic in the window
// leaves a jump at the frame boundary, and a brick-wall band filter turns that jump into a burst
// at both ends of every band's envelope - an impulsive artefact that would win the kurtogram.
// So the window is tapered (cosine, edge_taper of its length at each end) before the FFT and the
// tapered stretches are left out of every band's SK.
//
// Band criterion (KurtogramParams::criterion). The default, kSpectralKurtosis, is the kurtogram
// above. The others are Antoni's infogram (MSSP 74 (2016) 73, "The infogram: entropic evidence of
// the signature of repetitive transients") on the same tree and the same band envelopes. With
// e = |c|^2 the band's squared envelope (SE) over the untapered stretch and, for a positive
// sequence v of M values, the negentropy  N(v) = (1/M) sum (v_i / <v>) ln(v_i / <v>)  (0 when v
// is constant, ln M when all of it sits in one value):
//   kTimeNegentropy     dI_e = N(e): how impulsive the SE is - like SK, an isolated spike scores.
//   kSpectralNegentropy dI_E = N(E), E_k = |DFT(e - <e>)|^2, k = 1 .. m/2 (one-sided; e zero-padded
//                       to the row's envelope length m): how concentrated the squared-envelope
//                       spectrum is, i.e. how REPETITIVE the transients are. A single isolated
//                       impulse (an EMI spike) has a smooth, spread SES and scores little, so it
//                       no longer hides a fault train in another band, which it does in the
//                       kurtogram (test_dsp_kurtogram shows both).
//   kAverageNegentropy  dI_1/2 = (dI_e + dI_E) / 2, Antoni's "average infogram".
// Values are Antoni's, not re-centred: for Gaussian noise SE/<SE> and E_k/<E> are unit-exponential,
// so both negentropies sit near E[x ln x] = 1 - gamma = 0.42 (not 0 as SK does); a repetitive
// fault reaches several units (bounded by ln M). Ranking, hence the chosen band, does not depend
// on that offset. The edge taper rule holds for all criteria: tapered stretches are left out of e.
// Cost: the spectral criteria add one real FFT of each band's envelope (an m-point r2c per row,
// planned in the constructor) and a vectorised log per SES bin; the time criterion a log per
// envelope sample. 65,536 samples, level 7, one core (medians of 50): SK 1.5 ms, dI_e 1.8 ms,
// dI_E 2.7 ms, average 2.9 ms (~1.9x the kurtogram).
//
// A Kurtogram is built for one FFT size and maximum level (plans for every level made there);
// compute() allocates nothing, whatever the criterion. Shorter inputs are zero-padded. One
// Kurtogram per thread.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "dsp/envelope.hpp"  // Band
#include "dsp/status.hpp"

namespace torsion::dsp {

// What compute() maximises over the band tree (see above).
enum class BandCriterion : std::uint8_t {
  kSpectralKurtosis,    // Antoni 2007: SK of the band's complex envelope (the kurtogram; default)
  kSpectralNegentropy,  // Antoni 2016: dI_E, negentropy of the squared-envelope spectrum
  kTimeNegentropy,      // Antoni 2016: dI_e, negentropy of the squared envelope
  kAverageNegentropy,   // Antoni 2016: (dI_e + dI_E) / 2
};

// Short lower-case name ("spectral_kurtosis", "spectral_negentropy", ...), for logs and JSON.
const char* to_string(BandCriterion c) noexcept;

struct BandChoice {
  Status status = Status::kEmpty;
  Band band;                     // cycles per sample
  double centre = 0;             // cycles per sample
  double bandwidth = 0;          // cycles per sample
  double level = 0;              // 0, 1, 1.585, 2, 2.585, ...
  double spectral_kurtosis = 0;  // SK of the band (see above), whatever the criterion
  BandCriterion criterion = BandCriterion::kSpectralKurtosis;  // what chose the band
  double value = 0;              // the criterion's value of the band (== spectral_kurtosis for SK)
};

struct KurtogramParams {
  int max_level = -1;      // deepest integer level (2^max_level bands of width 2^-(max_level+1));
                           // -1: the Kurtogram's own max_level
  double min_low = 0.0;    // bands reaching below min_low (cycles/sample) are not chosen, e.g.
                           // to keep the demodulation band clear of shaft and mesh orders
  double max_high = 0.5;   // ... nor those reaching above max_high
  BandCriterion criterion = BandCriterion::kSpectralKurtosis;  // what is maximised
};

class Kurtogram {
 public:
  // Throws std::invalid_argument if fft_size < 2^(max_level + 3) (each finest band needs at least
  // 4 bins) or max_level < 0 or max_level > 12, or edge_taper outside [0, 0.25].
  // edge_taper: fraction of the input length tapered (and left out of SK) at each end.
  Kurtogram(std::size_t fft_size, int max_level = 7, double edge_taper = 1.0 / 32.0);
  ~Kurtogram();
  Kurtogram(const Kurtogram&) = delete;
  Kurtogram& operator=(const Kurtogram&) = delete;
  Kurtogram(Kurtogram&&) noexcept;
  Kurtogram& operator=(Kurtogram&&) noexcept;

  std::size_t fft_size() const noexcept;
  int max_level() const noexcept;

  // Computes the whole kurtogram of x (up to params.max_level <= max_level()) and returns the band
  // with the largest value of params.criterion (SK by default) among those allowed by
  // min_low/max_high. Ties: the lower level (wider band), then the lower frequency. Status:
  // check_signal()'s (min 16 samples), kTooLong, kBadArgument (also for a criterion outside the
  // enum), kOk.
  BandChoice compute(std::span<const float> x, const KurtogramParams& params = {}) noexcept;

  // SK of one fixed band (the config's fixed-band option). Same statuses.
  BandChoice band_kurtosis(std::span<const float> x, Band band) noexcept;

  // The map from the last compute(): rows in increasing level (0, 1, 1.585, 2, ...).
  int rows() const noexcept;  // max(1, 2 * max_level) rows: 0, 1, 1.585, ..., max_level
  double row_level(int row) const noexcept;
  // SK of each band, low to high frequency; computed for every criterion. NaN above the last
  // compute()'s level.
  std::span<const double> row_sk(int row) const noexcept;
  // The last compute()'s criterion value of each band (the map it chose from: equal to row_sk()
  // for kSpectralKurtosis, the negentropy otherwise). NaN above the last compute()'s level.
  std::span<const double> row_value(int row) const noexcept;
  BandCriterion last_criterion() const noexcept;  // criterion of the last compute() that ran

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::dsp
