// SPDX-License-Identifier: Apache-2.0
#pragma once
// Cepstrum pre-whitening (CPW): x_w = IFFT( X / |X| ), i.e. the real cepstrum set to zero except
// at quefrency 0 - the phase kept, the amplitude spectrum flattened (Sawalhi & Randall, COMADEM
// 2011; Borghesani, Pennacchi, Randall, Sawalhi & Ricci, MSSP 36 (2013) 370, "Application of cepstrum
// pre-whitening for the diagnosis of bearing faults under variable speed conditions"). One step
// removes the discrete lines (gear mesh, shaft harmonics: their amplitude drops to the level of
// every other bin) and the colouring by the structure's resonances, with no model order to choose
// - an alternative to the AR (linear-prediction) residual of linear_prediction.hpp. What survives
// is what the phase carries: impulses stay impulses (their phases line up), so a bearing fault's
// train stands out of the whitened signal - because it slips. A strictly periodic train is itself
// a set of discrete lines and is flattened with the gear lines; the random slip of real bearings
// (1-2 % of the period) spreads its spectrum and lets it through (the test's train slips +-2 %).
//
// Regularisation: a bin with |X_k| ~ 0 (the stop band of an anti-alias filter, an exactly
// band-limited test signal) would be raised to full weight from round-off. So the divisor is
// |X_k| + eps * max_k |X_k|: bins more than ~1/eps below the strongest one are attenuated instead
// of amplified (bin 0, the removed mean, is set to 0). The default eps = 1e-6 (-120 dB) sits above
// float FFT round-off (~1e-7 of the strongest bin) yet far below a Gaussian floor under strong
// lines: a line of amplitude 10 over noise of 0.1 on 65,536 samples is 1e-4 of max|X| per noise
// bin, so noise bins keep 99 % of their unit weight. Raise eps if the band edges of the sensor
// carry only noise.
//
// Liftered variant (lifter = q > 0): only the low-quefrency part of the real cepstrum, 0 <= |n| <= q
// samples (the smooth spectral envelope: resonances, sensor response), is removed:
// X_w = X / exp(S), S the log amplitude spectrum lowpass-liftered to q (hard lifter). The lines
// (rahmonics at high quefrency) stay; the resonance colouring goes. Costs two more real FFTs and
// a log and an exp per bin. With q near fft_size/2 it tends to full CPW.
//
// Framing: the input mean is removed, the input is zero-padded to fft_size (good_fft_size of the
// maximum length, 2^a 3^b 5^c 7^d) and the first x.size() samples of the whitened frame are
// returned (the part of the whitened signal that falls in the padding is dropped). The whitening
// filter is the window's own, so it is circular over the frame: whitened impulses near one end
// wrap a little to the other.
//
// Frame edges: a strong line that is not periodic in the window leaves a jump at the frame
// boundary, and whitening turns that step into a burst at both ends - 67 sigma and a kurtosis of
// ~480 on three lines in test_dsp_cepstrum_whitening without a taper (2.5 sigma and 3.0 with it),
// just what MED would lock onto next. So, as in the kurtogram, the input is cosine-tapered over
// edge_taper of its length at each end before the FFT; the output is attenuated over those
// stretches.
//
// Scale: the output is mean-removed again and scaled to unit RMS, both measured over the
// untapered stretch: the raw IFFT(X/|X|) has an arbitrary scale (about 1/sqrt(fft_size)), and
// unit RMS makes the kurtosis, thresholds and later stages independent of the input's amplitude.
//
// A CepstrumWhitening is built for one maximum length (plans and buffers made there); apply()
// allocates nothing. One object per thread.

#include <cstddef>
#include <memory>
#include <span>

#include "dsp/status.hpp"

namespace torsion::dsp {

struct CepstrumWhiteningParams {
  double eps = 1e-6;                // regularisation floor, relative to max |X_k|: divisor |X_k| + eps max|X|
  std::size_t lifter = 0;           // 0: full CPW; q > 0: remove only quefrencies |n| <= q (samples)
  double edge_taper = 1.0 / 32.0;   // fraction of the input cosine-tapered at each end (0 .. 0.25)
};

// Throws std::invalid_argument naming the field: eps in (0, 1); edge_taper in [0, 0.25];
// lifter < fft_size / 2.
void validate(const CepstrumWhiteningParams& p, std::size_t fft_size);

class CepstrumWhitening {
 public:
  // Throws std::invalid_argument if max_length < 4 or the params are invalid (validate()).
  explicit CepstrumWhitening(std::size_t max_length, const CepstrumWhiteningParams& params = {});
  ~CepstrumWhitening();
  CepstrumWhitening(const CepstrumWhitening&) = delete;
  CepstrumWhitening& operator=(const CepstrumWhitening&) = delete;
  CepstrumWhitening(CepstrumWhitening&&) noexcept;
  CepstrumWhitening& operator=(CepstrumWhitening&&) noexcept;

  std::size_t max_length() const noexcept;
  std::size_t fft_size() const noexcept;  // good_fft_size(max_length)
  const CepstrumWhiteningParams& params() const noexcept;

  // Whitens in (mean removed, zero-padded to fft_size()) and writes in.size() samples, zero mean
  // and unit RMS, to out (out.size() >= in.size(); out may be the same buffer as in). Status:
  // check_signal()'s (min 4 samples), kTooLong (> max_length()), kBadArgument (out too small),
  // kNumerical (the whitened window came out with no energy or non-finite), kOk.
  Status apply(std::span<const float> in, std::span<float> out) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::dsp
