// SPDX-License-Identifier: Apache-2.0
#pragma once
// Analytic signal, envelope and squared-envelope spectrum through FFTW, with an optional
// band-pass by masking the one-sided spectrum (the demodulation band chosen by the kurtogram or
// fixed in the config).
//
// Frequencies are normalised, in cycles per sample (0 .. 0.5): Hz / sample_rate_hz for a
// time-sampled signal, order / samples_per_rev for an angle-sampled one, so the same code serves
// both domains.
//
// An Envelope is built for one FFT size (plans and buffers made there, nothing allocated per
// call). Inputs of up to fft_size samples are accepted; shorter ones are zero-padded (the analytic
// signal is then computed on the padded frame and its first x.size() samples returned; spectra
// keep the fft_size bin grid, bin k <-> k / fft_size cycles per sample). One Envelope per thread.

#include <complex>
#include <cstddef>
#include <memory>
#include <span>

#include "dsp/status.hpp"

namespace torsion::dsp {

// A pass band [low, high] in cycles per sample, 0 <= low < high <= 0.5.
struct Band {
  double low = 0.0;
  double high = 0.5;
  double centre() const noexcept { return 0.5 * (low + high); }
  double width() const noexcept { return high - low; }
};
inline constexpr Band kFullBand{0.0, 0.5};

class Envelope {
 public:
  // Throws std::invalid_argument if fft_size < 4.
  explicit Envelope(std::size_t fft_size);
  ~Envelope();
  Envelope(const Envelope&) = delete;
  Envelope& operator=(const Envelope&) = delete;
  Envelope(Envelope&&) noexcept;
  Envelope& operator=(Envelope&&) noexcept;

  std::size_t fft_size() const noexcept;
  std::size_t bins() const noexcept { return fft_size() / 2 + 1; }

  // Analytic signal z = x + i H[x] of the mean-removed x, limited to `band`: the one-sided
  // spectrum is kept (doubled) inside the band and zeroed outside (DC and Nyquist halved as in
  // scipy.signal.hilbert). z.size() >= x.size(). Status: check_signal()'s (min 4 samples),
  // kTooLong, kBadArgument (band, output size), kOk.
  Status analytic(std::span<const float> x, std::span<std::complex<float>> z, Band band = kFullBand) noexcept;
  // |z| and |z|^2 over x.size() samples.
  Status envelope(std::span<const float> x, std::span<float> env, Band band = kFullBand) noexcept;
  Status squared_envelope(std::span<const float> x, std::span<float> sq_env, Band band = kFullBand) noexcept;

  // Squared-envelope spectrum: |DFT(|z|^2 - mean)| / x.size() over bins() bins (amplitude of
  // each envelope line, one-sided: doubled except at DC). spectrum.size() >= bins().
  // If sq_env is not empty (size >= x.size()) the squared envelope is also returned there.
  Status squared_envelope_spectrum(std::span<const float> x, std::span<float> spectrum, Band band = kFullBand,
                                   std::span<float> sq_env = {}) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::dsp
