// SPDX-License-Identifier: Apache-2.0
#pragma once
// Amplitude and power spectra of one window with a taper, and order spectra of angle-sampled
// signals.
//
// Scaling (one-sided, window-corrected so that a sinusoid A cos(2 pi f n) with f on a bin centre
// reads A in amplitude() and A^2/2 in power(), whatever the window): amplitude = 2 |X_k| / sum(w),
// power = 2 |X_k|^2 / sum(w)^2, halved back at DC and Nyquist. The window mean is removed first
// (option) since for IAS the DC is the mean speed and would leak through the taper.
//
// Bin k is at k / fft_size cycles per sample: k * sample_rate_hz / fft_size Hz, or for a signal
// sampled at samples_per_rev per revolution, order k * samples_per_rev / fft_size.
//
// Built for one FFT size; shorter inputs are zero-padded (the taper then spans the input's own
// length, recomputed on the fly). One Spectrum per thread; calls allocate nothing.

#include <cstddef>
#include <memory>
#include <span>

#include "dsp/status.hpp"

namespace torsion::dsp {

enum class WindowType { kRectangular, kHann, kHamming, kBlackmanHarris, kFlatTop };

// w[0..n) of the given type (periodic = false: symmetric form, as numpy/scipy default).
void make_window(WindowType type, std::span<float> w) noexcept;

class Spectrum {
 public:
  // Throws std::invalid_argument if fft_size < 4.
  Spectrum(std::size_t fft_size, WindowType window = WindowType::kHann, bool remove_mean = true);
  ~Spectrum();
  Spectrum(const Spectrum&) = delete;
  Spectrum& operator=(const Spectrum&) = delete;
  Spectrum(Spectrum&&) noexcept;
  Spectrum& operator=(Spectrum&&) noexcept;

  std::size_t fft_size() const noexcept;
  std::size_t bins() const noexcept { return fft_size() / 2 + 1; }
  WindowType window() const noexcept;

  // out.size() >= bins(). Status: check_signal()'s (min 4 samples; a constant window gives
  // kConstant only when remove_mean is on), kTooLong, kBadArgument, kOk.
  Status amplitude(std::span<const float> x, std::span<float> out) noexcept;
  Status power(std::span<const float> x, std::span<float> out) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Frequency axis helpers.
inline double bin_cycles_per_sample(std::size_t k, std::size_t fft_size) noexcept {
  return static_cast<double>(k) / static_cast<double>(fft_size);
}
// Order (cycles per revolution) of bin k for a signal sampled samples_per_rev times per revolution.
inline double bin_order(std::size_t k, std::size_t fft_size, double samples_per_rev) noexcept {
  return static_cast<double>(k) * samples_per_rev / static_cast<double>(fft_size);
}
// Nearest bin of an order (may be >= bins(): caller checks).
std::size_t order_bin(double order, std::size_t fft_size, double samples_per_rev) noexcept;

}  // namespace torsion::dsp
