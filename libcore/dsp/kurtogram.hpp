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
// A Kurtogram is built for one FFT size and maximum level (plans for every level made there);
// compute() allocates nothing. Shorter inputs are zero-padded. One Kurtogram per thread.

#include <cstddef>
#include <memory>
#include <span>

#include "dsp/envelope.hpp"  // Band
#include "dsp/status.hpp"

namespace torsion::dsp {

struct BandChoice {
  Status status = Status::kEmpty;
  Band band;                     // cycles per sample
  double centre = 0;             // cycles per sample
  double bandwidth = 0;          // cycles per sample
  double level = 0;              // 0, 1, 1.585, 2, 2.585, ...
  double spectral_kurtosis = 0;  // SK of the band (see above)
};

struct KurtogramParams {
  int max_level = -1;      // deepest integer level (2^max_level bands of width 2^-(max_level+1));
                           // -1: the Kurtogram's own max_level
  double min_low = 0.0;    // bands reaching below min_low (cycles/sample) are not chosen, e.g.
                           // to keep the demodulation band clear of shaft and mesh orders
  double max_high = 0.5;   // ... nor those reaching above max_high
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
  // with the largest SK among those allowed by min_low/max_high. Ties: the lower level (wider band),
  // then the lower frequency. Status: check_signal()'s (min 16 samples), kTooLong, kBadArgument, kOk.
  BandChoice compute(std::span<const float> x, const KurtogramParams& params = {}) noexcept;

  // SK of one fixed band (the config's fixed-band option). Same statuses.
  BandChoice band_kurtosis(std::span<const float> x, Band band) noexcept;

  // The map from the last compute(): rows in increasing level (0, 1, 1.585, 2, ...).
  int rows() const noexcept;  // max(1, 2 * max_level) rows: 0, 1, 1.585, ..., max_level
  double row_level(int row) const noexcept;
  std::span<const double> row_sk(int row) const noexcept;  // SK of each band, low to high frequency

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::dsp
