// SPDX-License-Identifier: Apache-2.0
#pragma once
// Resampling between the angle and time domains.
//
// Both directions are the same operation. The source signal y[i] is uniformly sampled in its own
// domain (angle-domain IAS: one sample per encoder line; time-domain signals: one per 1/fs), and
// coord[i] (strictly increasing) is each sample's coordinate in the other domain (the edge time
// of each angle sample; the carrier angle at each time sample). For every output coordinate
// c_k = c0 + k·dc, the fractional source index u_k with coord(u_k) = c_k is found by linear
// interpolation of coord, and y is evaluated at u_k:
//  * linear: linear interpolation of y (enough at steady speed, NOTES.md);
//  * windowed_sinc: band-limited interpolation of y on its uniform grid, a Kaiser-windowed sinc of
//    half-width `half_width` source samples, normalised to unit DC gain; when the output is
//    coarser than the source (du = u_(k+1) − u_k > 1) the cutoff is lowered to cutoff/du and the
//    kernel widened accordingly, so decimation does not alias.
// Outputs whose coordinate lies outside [coord.front(), coord.back()] are not produced: the call
// returns how many outputs from c0 were written (a prefix of out). For windowed_sinc, samples
// near the ends use the available taps (renormalised).
//
// angle → time: coord = edge times t_i (IasSample::t_s), y = speed, c0/dc in seconds.
// time → angle: coord = carrier angle at each sample (e.g. the cumulative integral of the
// measured speed), y = signal, c0/dc in radians (dc = 2π / samples_per_rev for orders).

#include <cstddef>
#include <span>
#include <vector>

namespace torsion::encoder {

enum class ResampleMethod { linear, windowed_sinc };

struct ResampleOptions {
  ResampleMethod method = ResampleMethod::linear;
  int half_width = 16;       // windowed_sinc: taps each side at unit ratio
  double cutoff = 0.45;      // windowed_sinc: cutoff in cycles per source sample (< 0.5)
  double kaiser_beta = 8.0;  // windowed_sinc: Kaiser window shape
};

class Resampler {
 public:
  // Throws std::invalid_argument for half_width < 1, cutoff not in (0, 0.5], beta < 0.
  explicit Resampler(ResampleOptions options = {});

  // See the file comment. coord and y have equal size >= 2 (else 0 is returned); dc > 0.
  // No allocation. Returns the number of outputs written.
  std::size_t resample(std::span<const double> coord, std::span<const double> y, double c0, double dc,
                       std::span<double> out) const noexcept;

  [[nodiscard]] const ResampleOptions& options() const noexcept { return opt_; }

 private:
  [[nodiscard]] double sinc_at(std::span<const double> y, double u, double ratio) const noexcept;
  [[nodiscard]] double kaiser(double x) const noexcept;  // x in [-1, 1]

  ResampleOptions opt_;
  std::vector<double> window_table_;  // Kaiser window sampled on [0, 1], interpolated linearly
};

// The carrier angle at each time sample from measured speed (trapezoidal integration), starting at
// angle0_rad: a helper for the time → angle direction. out.size() == speed_rad_s.size().
void integrate_angle(std::span<const double> speed_rad_s, double sample_rate_hz, double angle0_rad,
                     std::span<double> out) noexcept;

}  // namespace torsion::encoder
