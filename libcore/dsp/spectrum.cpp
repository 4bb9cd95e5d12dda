// SPDX-License-Identifier: Apache-2.0
#include "dsp/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "dsp/fft.hpp"
#include "dsp/statistics.hpp"

namespace torsion::dsp {

void make_window(WindowType type, std::span<float> w) noexcept {
  const std::size_t n = w.size();
  if (n == 0) return;
  if (n == 1 || type == WindowType::kRectangular) {
    std::fill(w.begin(), w.end(), 1.0f);
    return;
  }
  // Cosine-sum windows, symmetric form: w[i] = sum_k (-1)^k a_k cos(2 pi k i / (n - 1)).
  double a[5] = {1, 0, 0, 0, 0};
  switch (type) {
    case WindowType::kHann: a[0] = 0.5; a[1] = 0.5; break;
    case WindowType::kHamming: a[0] = 0.54; a[1] = 0.46; break;
    case WindowType::kBlackmanHarris: a[0] = 0.35875; a[1] = 0.48829; a[2] = 0.14128; a[3] = 0.01168; break;
    case WindowType::kFlatTop:  // scipy.signal.windows.flattop
      a[0] = 0.21557895; a[1] = 0.41663158; a[2] = 0.277263158; a[3] = 0.083578947; a[4] = 0.006947368; break;
    case WindowType::kRectangular: break;
  }
  const double step = 2.0 * std::numbers::pi / static_cast<double>(n - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = step * static_cast<double>(i);
    double v = 0.0;
    double sign = 1.0;
    for (int k = 0; k < 5; ++k, sign = -sign) v += sign * a[k] * std::cos(static_cast<double>(k) * t);
    w[i] = static_cast<float>(v);
  }
}

std::size_t order_bin(double order, std::size_t fft_size, double samples_per_rev) noexcept {
  if (!(order >= 0.0) || !(samples_per_rev > 0.0)) return 0;
  return static_cast<std::size_t>(std::llround(order * static_cast<double>(fft_size) / samples_per_rev));
}

struct Spectrum::Impl {
  std::size_t n;
  WindowType type;
  bool remove_mean;
  RealFft fft;
  std::vector<float> window;       // for full-length input
  double window_sum;
  std::vector<float> short_window;  // recomputed when the input is shorter
  std::size_t short_len = 0;
  double short_sum = 0;
  AlignedVector<float> buf;
  AlignedVector<std::complex<float>> half;

  Impl(std::size_t size, WindowType w, bool rm)
      : n(size), type(w), remove_mean(rm), fft(size), window(size), short_window(size), buf(size), half(size / 2 + 1) {
    make_window(type, window);
    window_sum = 0.0;
    for (float v : window) window_sum += v;
  }

  Status transform(std::span<const float> x, double& wsum) noexcept {
    if (x.size() > n) return Status::kTooLong;
    const Status st = check_signal(x, 4);
    if (st == Status::kConstant && !remove_mean) {
      // A constant window is a valid (DC-only) spectrum when the mean is kept.
    } else if (st != Status::kOk) {
      return st;
    }
    const float* w = window.data();
    wsum = window_sum;
    if (x.size() != n) {
      if (short_len != x.size()) {
        // Not a hot-path case in the daemon (fixed windows); no allocation, O(len) cosines.
        make_window(type, std::span<float>(short_window.data(), x.size()));
        short_sum = 0.0;
        for (std::size_t i = 0; i < x.size(); ++i) short_sum += short_window[i];
        short_len = x.size();
      }
      w = short_window.data();
      wsum = short_sum;
    }
    const float mu = remove_mean ? static_cast<float>(mean(x)) : 0.0f;
    for (std::size_t i = 0; i < x.size(); ++i) buf[i] = (x[i] - mu) * w[i];
    std::fill(buf.begin() + static_cast<std::ptrdiff_t>(x.size()), buf.end(), 0.0f);
    fft.forward(buf, half);
    return Status::kOk;
  }
};

Spectrum::Spectrum(std::size_t fft_size, WindowType window, bool remove_mean) {
  if (fft_size < 4) throw std::invalid_argument("Spectrum: fft_size " + std::to_string(fft_size) + " < 4");
  impl_ = std::make_unique<Impl>(fft_size, window, remove_mean);
}
Spectrum::~Spectrum() = default;
Spectrum::Spectrum(Spectrum&&) noexcept = default;
Spectrum& Spectrum::operator=(Spectrum&&) noexcept = default;
std::size_t Spectrum::fft_size() const noexcept { return impl_->n; }
WindowType Spectrum::window() const noexcept { return impl_->type; }

Status Spectrum::amplitude(std::span<const float> x, std::span<float> out) noexcept {
  if (out.size() < bins()) return Status::kBadArgument;
  double wsum = 0.0;
  const Status st = impl_->transform(x, wsum);
  if (st != Status::kOk) return st;
  const float scale = static_cast<float>(2.0 / wsum);
  for (std::size_t k = 0; k < bins(); ++k) out[k] = std::sqrt(std::norm(impl_->half[k])) * scale;  // no hypot: no overflow risk at float spectra
  out[0] *= 0.5f;
  if (impl_->n % 2 == 0) out[bins() - 1] *= 0.5f;
  return Status::kOk;
}

Status Spectrum::power(std::span<const float> x, std::span<float> out) noexcept {
  if (out.size() < bins()) return Status::kBadArgument;
  double wsum = 0.0;
  const Status st = impl_->transform(x, wsum);
  if (st != Status::kOk) return st;
  const float scale = static_cast<float>(2.0 / (wsum * wsum));
  for (std::size_t k = 0; k < bins(); ++k) out[k] = std::norm(impl_->half[k]) * scale;
  out[0] *= 0.5f;
  if (impl_->n % 2 == 0) out[bins() - 1] *= 0.5f;
  return Status::kOk;
}

}  // namespace torsion::dsp
