// SPDX-License-Identifier: Apache-2.0
#include "dsp/envelope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dsp/fft.hpp"
#include "dsp/statistics.hpp"

namespace torsion::dsp {

namespace {
bool band_ok(Band b) noexcept { return b.low >= 0.0 && b.high <= 0.5 && b.low < b.high; }
}  // namespace

struct Envelope::Impl {
  std::size_t n;
  RealFft rfft;
  ComplexFft cfft;
  AlignedVector<float> real;
  AlignedVector<std::complex<float>> half;
  AlignedVector<std::complex<float>> z;

  explicit Impl(std::size_t size) : n(size), rfft(size), cfft(size), real(size), half(size / 2 + 1), z(size) {}

  // Analytic signal of the padded frame into z[0..n); returns the input check's status.
  Status analytic_frame(std::span<const float> x, Band band) noexcept {
    const Status st = check_signal(x, 4);
    if (st != Status::kOk) return st;
    if (x.size() > n) return Status::kTooLong;
    if (!band_ok(band)) return Status::kBadArgument;
    const float mu = static_cast<float>(mean(x));
    for (std::size_t i = 0; i < x.size(); ++i) real[i] = x[i] - mu;
    std::fill(real.begin() + static_cast<std::ptrdiff_t>(x.size()), real.end(), 0.0f);
    rfft.forward(real, half);
    // One-sided spectrum, doubled (DC and Nyquist once), masked to the band; the 1/n of the
    // inverse transform folded in.
    const double nd = static_cast<double>(n);
    const std::size_t k_lo = static_cast<std::size_t>(std::ceil(band.low * nd - 1e-9));
    const std::size_t k_hi = std::min(n / 2, static_cast<std::size_t>(std::floor(band.high * nd + 1e-9)));
    const float two_over_n = static_cast<float>(2.0 / nd);
    const float one_over_n = static_cast<float>(1.0 / nd);
    std::fill(z.begin(), z.end(), std::complex<float>{});
    for (std::size_t k = k_lo; k <= k_hi; ++k) {
      const bool edge = k == 0 || (n % 2 == 0 && k == n / 2);
      z[k] = half[k] * (edge ? one_over_n : two_over_n);
    }
    cfft.inverse(z, z);
    return Status::kOk;
  }
};

Envelope::Envelope(std::size_t fft_size) {
  if (fft_size < 4) throw std::invalid_argument("Envelope: fft_size " + std::to_string(fft_size) + " < 4");
  impl_ = std::make_unique<Impl>(fft_size);
}
Envelope::~Envelope() = default;
Envelope::Envelope(Envelope&&) noexcept = default;
Envelope& Envelope::operator=(Envelope&&) noexcept = default;
std::size_t Envelope::fft_size() const noexcept { return impl_->n; }

Status Envelope::analytic(std::span<const float> x, std::span<std::complex<float>> z, Band band) noexcept {
  if (z.size() < x.size()) return Status::kBadArgument;
  const Status st = impl_->analytic_frame(x, band);
  if (st != Status::kOk) return st;
  std::copy(impl_->z.begin(), impl_->z.begin() + static_cast<std::ptrdiff_t>(x.size()), z.begin());
  return Status::kOk;
}

Status Envelope::envelope(std::span<const float> x, std::span<float> env, Band band) noexcept {
  if (env.size() < x.size()) return Status::kBadArgument;
  const Status st = impl_->analytic_frame(x, band);
  if (st != Status::kOk) return st;
  for (std::size_t i = 0; i < x.size(); ++i) env[i] = std::sqrt(std::norm(impl_->z[i]));  // not std::abs: hypot is 5x slower
  return Status::kOk;
}

Status Envelope::squared_envelope(std::span<const float> x, std::span<float> sq_env, Band band) noexcept {
  if (sq_env.size() < x.size()) return Status::kBadArgument;
  const Status st = impl_->analytic_frame(x, band);
  if (st != Status::kOk) return st;
  for (std::size_t i = 0; i < x.size(); ++i) sq_env[i] = std::norm(impl_->z[i]);
  return Status::kOk;
}

Status Envelope::squared_envelope_spectrum(std::span<const float> x, std::span<float> spectrum, Band band,
                                           std::span<float> sq_env) noexcept {
  Impl& s = *impl_;
  if (spectrum.size() < bins() || (!sq_env.empty() && sq_env.size() < x.size())) return Status::kBadArgument;
  const Status st = s.analytic_frame(x, band);
  if (st != Status::kOk) return st;
  const std::size_t len = x.size();
  double sum = 0.0;
  for (std::size_t i = 0; i < len; ++i) {
    const float e = std::norm(s.z[i]);
    s.real[i] = e;
    sum += e;
  }
  if (!sq_env.empty()) std::copy(s.real.begin(), s.real.begin() + static_cast<std::ptrdiff_t>(len), sq_env.begin());
  const float mu = static_cast<float>(sum / static_cast<double>(len));
  for (std::size_t i = 0; i < len; ++i) s.real[i] -= mu;
  std::fill(s.real.begin() + static_cast<std::ptrdiff_t>(len), s.real.end(), 0.0f);
  s.rfft.forward(s.real, s.half);
  const float two_over_len = static_cast<float>(2.0 / static_cast<double>(len));
  for (std::size_t k = 0; k < bins(); ++k) spectrum[k] = std::sqrt(std::norm(s.half[k])) * two_over_len;
  spectrum[0] *= 0.5f;
  if (s.n % 2 == 0) spectrum[bins() - 1] *= 0.5f;
  return Status::kOk;
}

}  // namespace torsion::dsp
