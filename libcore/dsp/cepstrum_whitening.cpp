// SPDX-License-Identifier: Apache-2.0
#include "dsp/cepstrum_whitening.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dsp/fft.hpp"
#include "dsp/statistics.hpp"

namespace torsion::dsp {

void validate(const CepstrumWhiteningParams& p, std::size_t fft_size) {
  if (!(p.eps > 0.0 && p.eps < 1.0)) {
    throw std::invalid_argument("CepstrumWhiteningParams: eps " + std::to_string(p.eps) + " outside (0, 1)");
  }
  if (!(p.edge_taper >= 0.0 && p.edge_taper <= 0.25)) {
    throw std::invalid_argument("CepstrumWhiteningParams: edge_taper " + std::to_string(p.edge_taper) + " outside 0..0.25");
  }
  if (p.lifter >= fft_size / 2) {
    throw std::invalid_argument("CepstrumWhiteningParams: lifter " + std::to_string(p.lifter) +
                                " >= fft_size / 2 = " + std::to_string(fft_size / 2));
  }
}

struct CepstrumWhitening::Impl {
  std::size_t max_len;
  std::size_t n;  // FFT size
  CepstrumWhiteningParams params;
  RealFft rfft;
  AlignedVector<float> real;                  // n: the padded frame, then the whitened frame
  AlignedVector<std::complex<float>> half;    // n/2 + 1: its spectrum
  AlignedVector<float> cep;                   // liftered variant: the real cepstrum (n)
  AlignedVector<std::complex<float>> smooth;  // liftered variant: log-spectrum bins, then S

  Impl(std::size_t max_length, std::size_t size, const CepstrumWhiteningParams& p)
      : max_len(max_length), n(size), params(p), rfft(size), real(size), half(size / 2 + 1) {
    if (params.lifter > 0) {
      cep.assign(n, 0.0f);
      smooth.assign(n / 2 + 1, std::complex<float>{});
    }
  }

  // Divides every bin by exp(S_k), S the log amplitude spectrum liftered to quefrencies
  // |q| <= lifter: c = IFFT(log(|X| + floor)) (real, even), keep c[0..q] and c[n-q..n), FFT back.
  // Bin 0 holds what is left of the removed mean (round-off, different in float and double, and
  // the taper's share): its log would be a deep notch of arbitrary depth, which the lifter would
  // spread over every quefrency kept. So bin 0 takes bin 1's log magnitude (X_0 itself is zeroed
  // by the caller).
  void divide_by_smooth_envelope(float floor) noexcept {
    const std::size_t bins = n / 2 + 1;
    for (std::size_t k = 1; k < bins; ++k) {
      const double mag = std::sqrt(static_cast<double>(half[k].real()) * half[k].real() +
                                   static_cast<double>(half[k].imag()) * half[k].imag());
      smooth[k] = std::complex<float>(static_cast<float>(std::log(mag + floor)), 0.0f);
    }
    smooth[0] = smooth[1];
    rfft.inverse(smooth, cep);
    // 1/n of the inverse transform folded into the lifter window.
    const std::size_t q = params.lifter;
    const float inv_n = static_cast<float>(1.0 / static_cast<double>(n));
    for (std::size_t i = 0; i <= q; ++i) cep[i] *= inv_n;
    std::fill(cep.begin() + static_cast<std::ptrdiff_t>(q + 1), cep.end() - static_cast<std::ptrdiff_t>(q), 0.0f);
    for (std::size_t i = n - q; i < n; ++i) cep[i] *= inv_n;
    rfft.forward(cep, smooth);
    // The liftered cepstrum is even, so S is real up to round-off; its imaginary part is dropped.
    for (std::size_t k = 0; k < bins; ++k) half[k] *= std::exp(-smooth[k].real());
  }

  Status whiten(std::span<const float> in, std::span<float> out) noexcept {
    const std::size_t len = in.size();
    // Mean removal in double (an IAS window carries a large DC), then zero padding.
    const float mu = static_cast<float>(mean(in));
    for (std::size_t i = 0; i < len; ++i) real[i] = in[i] - mu;
    std::fill(real.begin() + static_cast<std::ptrdiff_t>(len), real.end(), 0.0f);
    // Cosine taper over the edge stretches (half a Hann window each side), as the kurtogram's.
    const std::size_t t = static_cast<std::size_t>(params.edge_taper * static_cast<double>(len));
    for (std::size_t i = 0; i < t; ++i) {
      const float w = static_cast<float>(0.5 - 0.5 * std::cos(std::numbers::pi * (static_cast<double>(i) + 0.5) / static_cast<double>(t)));
      real[i] *= w;
      real[len - 1 - i] *= w;
    }
    rfft.forward(real, half);
    const std::size_t bins = n / 2 + 1;
    // Magnitudes in double: |X|^2 of a loud float window can overflow float.
    std::complex<float>* h = half.data();
    double max_norm = 0.0;
#pragma omp simd reduction(max : max_norm)
    for (std::size_t k = 0; k < bins; ++k) {
      const double p = static_cast<double>(h[k].real()) * h[k].real() + static_cast<double>(h[k].imag()) * h[k].imag();
      max_norm = p > max_norm ? p : max_norm;
    }
    if (!(max_norm > 0.0) || !std::isfinite(max_norm)) return Status::kNumerical;
    const double floor = params.eps * std::sqrt(max_norm);
    half[0] = {};  // the removed mean's remainder: whitened, it would come back as an arbitrary DC
    if (params.lifter > 0) {
      divide_by_smooth_envelope(static_cast<float>(floor));
    } else {
#pragma omp simd
      for (std::size_t k = 0; k < bins; ++k) {
        const double mag = std::sqrt(static_cast<double>(h[k].real()) * h[k].real() + static_cast<double>(h[k].imag()) * h[k].imag());
        const float g = static_cast<float>(1.0 / (mag + floor));
        h[k] = {h[k].real() * g, h[k].imag() * g};
      }
    }
    rfft.inverse(half, real);
    // First len samples back: mean removed again (the padding's share is gone), unit RMS, both
    // measured on the untapered stretch (the tapered ends come out attenuated).
    const std::size_t lo = t, hi = len - t;
    const float* r = real.data();
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (std::size_t i = lo; i < hi; ++i) sum += r[i];
    const double m = sum / static_cast<double>(hi - lo);
    double ss = 0.0;
#pragma omp simd reduction(+ : ss)
    for (std::size_t i = lo; i < hi; ++i) {
      const double d = r[i] - m;
      ss += d * d;
    }
    const double rms = std::sqrt(ss / static_cast<double>(hi - lo));
    if (!(rms > 0.0) || !std::isfinite(rms)) return Status::kNumerical;
    const float mf = static_cast<float>(m);
    const float g = static_cast<float>(1.0 / rms);
    for (std::size_t i = 0; i < len; ++i) out[i] = (r[i] - mf) * g;
    return Status::kOk;
  }
};

CepstrumWhitening::CepstrumWhitening(std::size_t max_length, const CepstrumWhiteningParams& params) {
  if (max_length < 4) {
    throw std::invalid_argument("CepstrumWhitening: max_length " + std::to_string(max_length) + " < 4");
  }
  const std::size_t n = good_fft_size(max_length);
  validate(params, n);
  impl_ = std::make_unique<Impl>(max_length, n, params);
}
CepstrumWhitening::~CepstrumWhitening() = default;
CepstrumWhitening::CepstrumWhitening(CepstrumWhitening&&) noexcept = default;
CepstrumWhitening& CepstrumWhitening::operator=(CepstrumWhitening&&) noexcept = default;
std::size_t CepstrumWhitening::max_length() const noexcept { return impl_->max_len; }
std::size_t CepstrumWhitening::fft_size() const noexcept { return impl_->n; }
const CepstrumWhiteningParams& CepstrumWhitening::params() const noexcept { return impl_->params; }

Status CepstrumWhitening::apply(std::span<const float> in, std::span<float> out) noexcept {
  const Status st = check_signal(in, 4);
  if (st != Status::kOk) return st;
  if (in.size() > impl_->max_len) return Status::kTooLong;
  if (out.size() < in.size()) return Status::kBadArgument;
  // `in` is copied into the frame before anything is written to `out`, so they may alias.
  return impl_->whiten(in, out);
}

}  // namespace torsion::dsp
