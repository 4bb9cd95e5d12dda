// SPDX-License-Identifier: Apache-2.0
#pragma once
// The diagnostic chain of one channel (paper Section 4.2, docs/chain.md):
//
//   window -> checks + raw indicators -> linear prediction residual (AR, removes gear/shaft lines)
//          -> MED (Wiggins / Endo-Randall: sharpens the fault impulses) -> demodulation band
//          (fast kurtogram, a fixed band, or none) -> squared-envelope spectrum -> fault families
//          (harmonics, sidebands, SNR against the local floor) -> diagnosis + confidence,
//          plus order spectra of the raw window and of the envelope.
//
// A Chain is built once from its parameters, the machine it watches, the longest window it will
// see and the nominal sample rate: every buffer, FFT plan and workspace is made in the constructor
// (which throws std::invalid_argument / std::runtime_error with the reason). analyze() is noexcept
// and allocates nothing; it returns a reference to the chain's own WindowResult, overwritten by
// the next call. One Chain per analysis thread (it is not thread-safe).
//
// Fit modes: with lp.fit / med.fit = baseline, the AR model and the MED filter are fitted on the
// first window that analyses cleanly and then held for later windows (the form a monitor wants:
// the filters describe the healthy machine); reset_baseline() refits on the next window.
//
// Bad windows never throw: NaN/inf, constant, too short/long, no usable rate or speed set
// quality flags (WindowResult::flags), and the diagnosis is `unknown` with confidence 0. Clipped
// windows are analysed but flagged and their confidence halved.

#include <chrono>
#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "diag/chain_params.hpp"
#include "diag/families.hpp"
#include "diag/machine_config.hpp"
#include "diag/window_result.hpp"

namespace torsion::diag {

class Chain {
 public:
  // max_window: longest window analyze() accepts (samples). nominal_sample_rate_hz: the rate used
  // when a WindowContext gives none; it also converts the band parameters (Hz) at design time.
  Chain(const ChainParams& params, const MachineConfig& machine, std::size_t max_window,
        double nominal_sample_rate_hz);
  ~Chain();
  Chain(const Chain&) = delete;
  Chain& operator=(const Chain&) = delete;
  Chain(Chain&&) noexcept;
  Chain& operator=(Chain&&) noexcept;

  const WindowResult& analyze(std::span<const float> window, const WindowContext& ctx) noexcept;

  void reset_baseline() noexcept;  // baseline fit modes: refit LP and MED on the next window

  // Shortest window the chain analyses (LP order, MED length and the kurtogram need room).
  [[nodiscard]] std::size_t min_window() const noexcept;
  [[nodiscard]] std::size_t max_window() const noexcept;
  [[nodiscard]] std::size_t fft_size() const noexcept;
  [[nodiscard]] const ChainParams& params() const noexcept;
  [[nodiscard]] const MachineConfig& machine() const noexcept;
  [[nodiscard]] const WindowResult& result() const noexcept;

  // Intermediate signals of the last analyze(), valid until the next call (for plots and tests).
  [[nodiscard]] std::span<const float> lp_residual() const noexcept;
  [[nodiscard]] std::span<const float> med_output() const noexcept;
  [[nodiscard]] std::span<const float> envelope_spectrum() const noexcept;  // squared-envelope spectrum
  [[nodiscard]] std::span<const float> raw_amplitude_spectrum() const noexcept;
  [[nodiscard]] double bin_hz() const noexcept;  // bin width of both spectra above
  [[nodiscard]] const FamilySet& family_set() const noexcept;  // expected families of the last window

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::diag
