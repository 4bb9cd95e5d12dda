// SPDX-License-Identifier: Apache-2.0
#pragma once
// Minimum entropy deconvolution (Wiggins, Geoexploration 16 (1978) 21; in the iterative
// eigenvector form of Endo & Randall, MSSP 21 (2007) 906): the FIR filter f of length L that
// maximises the kurtosis (Wiggins' varimax norm) of y = f * x, i.e. that best turns the window
// back into the impulse train that excited the structure's resonances.
//
// Iteration (Endo & Randall, eq. 12):  R f_new = (sum y^2 / sum y^4) b,  b_k = sum_n y[n]^3 x[n-k],
// with R the L x L Toeplitz autocorrelation matrix of x (factorised once per design, Cholesky),
// f normalised to unit length each step. Start: a unit impulse at tap L/2 (deterministic; no
// random start). Stops when the relative change of the objective sum y^4 / (sum y^2)^2 falls below
// `tolerance`, or after max_iterations.
//
// Correlations: R is computed through an FFT (once per design). y and b are L-tap products over
// the window, computed either directly (blocked, vectorised float products, double block sums) or
// through FFTs (4 transforms per iteration); kAuto picks direct for L <= 64, where it is faster
// (bench/dsp measures both).
//
// A Med owns its workspace for a maximum window and filter length; design()/apply() allocate
// nothing. One Med per analysis thread. The designed filter is held, so a monitor may design once
// on a baseline and apply() it to later windows, or design on every window.

#include <cstddef>
#include <memory>
#include <span>

#include "dsp/status.hpp"

namespace torsion::dsp {

enum class MedCorrelation { kAuto, kDirect, kFft };

struct MedParams {
  int filter_length = 30;  // L, taps
  int max_iterations = 30;
  double tolerance = 1e-4;  // on the relative change of the objective between iterations
  MedCorrelation correlation = MedCorrelation::kAuto;
};

// Throws std::invalid_argument naming the field (filter_length >= 2, max_iterations >= 1,
// tolerance >= 0).
void validate(const MedParams& p);

struct MedResult {
  Status status = Status::kNotFitted;
  int iterations = 0;        // iterations run
  bool converged = false;    // tolerance met before max_iterations
  double kurtosis_in = 0;    // kurtosis of the input window (Gaussian = 3)
  double kurtosis_out = 0;   // kurtosis of the filtered output
};

class Med {
 public:
  // Throws std::invalid_argument if max_filter_length < 2 or max_window < 2 * max_filter_length.
  Med(std::size_t max_window, int max_filter_length);
  ~Med();
  Med(const Med&) = delete;
  Med& operator=(const Med&) = delete;
  Med(Med&&) noexcept;
  Med& operator=(Med&&) noexcept;

  std::size_t max_window() const noexcept;
  int max_filter_length() const noexcept;

  // Designs the filter on x and holds it; if `y` is not empty (y.size() >= x.size() - L + 1) the
  // filtered window (valid part, x.size() - L + 1 samples) is written there - it is a by-product
  // of the last iteration. Status: check_signal()'s (min size 2 L), kTooLong, kBadArgument,
  // kNumerical (R not positive definite), kOk. On failure the held filter is unchanged.
  MedResult design(std::span<const float> x, const MedParams& params, std::span<float> y = {}) noexcept;

  // Filters x with the held filter: writes x.size() - L + 1 samples to y. kNotFitted, kTooShort,
  // kBadArgument, kOk.
  Status apply(std::span<const float> x, std::span<float> y, std::size_t& written) const noexcept;

  bool designed() const noexcept;
  std::span<const float> filter() const noexcept;  // the held taps, unit norm
  // Holds given taps (1 < size <= max_filter_length). kBadArgument otherwise.
  Status set_filter(std::span<const float> f) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::dsp
