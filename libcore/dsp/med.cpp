// SPDX-License-Identifier: Apache-2.0
#include "dsp/med.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>
#include <string>
#include <vector>

#include "dsp/fft.hpp"
#include "dsp/kernels.hpp"
#include "dsp/statistics.hpp"

namespace torsion::dsp {
namespace {

constexpr int kMaxMedLength = static_cast<int>(detail::kMaxCenteredTaps);
constexpr int kDirectUpTo = 64;  // kAuto: direct products up to this length (bench/dsp)

bool params_ok(const MedParams& p, int max_len) noexcept {
  return p.filter_length >= 2 && p.filter_length <= max_len && p.max_iterations >= 1 && p.tolerance >= 0.0 &&
         std::isfinite(p.tolerance);
}

// In-place Cholesky of the leading n x n block of a (row stride ld); false if not positive definite.
bool cholesky(double* a, std::size_t n, std::size_t ld) noexcept {
  for (std::size_t j = 0; j < n; ++j) {
    double d = a[j * ld + j];
    for (std::size_t k = 0; k < j; ++k) d -= a[j * ld + k] * a[j * ld + k];
    if (!(d > 0.0)) return false;
    const double ljj = std::sqrt(d);
    a[j * ld + j] = ljj;
    for (std::size_t i = j + 1; i < n; ++i) {
      double s = a[i * ld + j];
      for (std::size_t k = 0; k < j; ++k) s -= a[i * ld + k] * a[j * ld + k];
      a[i * ld + j] = s / ljj;
    }
  }
  return true;
}

// Solves L L^T x = b in place (b becomes x).
void cholesky_solve(const double* l, std::size_t n, std::size_t ld, double* b) noexcept {
  for (std::size_t i = 0; i < n; ++i) {
    double s = b[i];
    for (std::size_t k = 0; k < i; ++k) s -= l[i * ld + k] * b[k];
    b[i] = s / l[i * ld + i];
  }
  for (std::size_t i = n; i-- > 0;) {
    double s = b[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= l[k * ld + i] * b[k];
    b[i] = s / l[i * ld + i];
  }
}

}  // namespace

void validate(const MedParams& p) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("MedParams: " + what); };
  if (p.filter_length < 2) bad("filter_length " + std::to_string(p.filter_length) + " < 2");
  if (p.filter_length > kMaxMedLength) bad("filter_length " + std::to_string(p.filter_length) + " > " + std::to_string(kMaxMedLength));
  if (p.max_iterations < 1) bad("max_iterations " + std::to_string(p.max_iterations) + " < 1");
  if (!(p.tolerance >= 0.0) || !std::isfinite(p.tolerance)) bad("tolerance " + std::to_string(p.tolerance) + " must be finite and >= 0");
}

struct Med::Impl {
  std::size_t max_window;
  std::size_t max_len;
  std::vector<float> xc;      // mean-removed window
  AlignedVector<float> y;     // filter output (valid part); FFT mode: nfft long
  AlignedVector<float> u;     // y^3
  std::vector<double> rmat;   // max_len^2, then its Cholesky factor
  std::vector<double> b;      // cross-correlation, then the new taps
  std::vector<float> g;       // taps in correlation form: y[i] = sum_j g[j] x[i + j]
  std::vector<float> held;    // the designed filter, correlation form
  std::vector<float> held_h;  // the same in convolution form, for filter()
  std::size_t held_len = 0;
  // FFT mode
  RealFft fft;
  AlignedVector<float> pad;
  AlignedVector<std::complex<float>> xspec, spec;

  Impl(std::size_t w, std::size_t l)
      : max_window(w), max_len(l), xc(w), y(good_fft_size(w + l)), u(good_fft_size(w + l)), rmat(l * l), b(l), g(l),
        held(l), held_h(l), fft(good_fft_size(w + l)), pad(fft.size()), xspec(fft.bins()), spec(fft.bins()) {}

  // y[0..count) from g (length m), u = y^3, and returns sum y^2, sum y^4.
  void correlate(std::size_t n, std::size_t m, bool use_fft, double& s2, double& s4) noexcept;
  void cross(std::size_t n, std::size_t m, bool use_fft) noexcept;  // b from u
};

void Med::Impl::correlate(std::size_t n, std::size_t m, bool use_fft, double& s2, double& s4) noexcept {
  const std::size_t count = n - m + 1;
  if (use_fft) {
    // y = IFFT(conj(G) X) / nfft: circular correlation, no wrap for i < count since nfft >= n + m.
    std::fill(pad.begin(), pad.end(), 0.0f);
    std::copy(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(m), pad.begin());
    fft.forward(pad, spec);
    for (std::size_t k = 0; k < spec.size(); ++k) spec[k] = std::conj(spec[k]) * xspec[k];
    fft.inverse(spec, y);
    const float scale = 1.0f / static_cast<float>(fft.size());
    for (std::size_t i = 0; i < count; ++i) y[i] *= scale;
  } else {
    detail::fir_correlate(xc.data(), g.data(), m, y.data(), count);
  }
  detail::cube_and_moments(y.data(), u.data(), count, s2, s4);
}

void Med::Impl::cross(std::size_t n, std::size_t m, bool use_fft) noexcept {
  const std::size_t count = n - m + 1;  // u = y^3 was filled by correlate()
  if (use_fft) {
    std::fill(u.begin() + static_cast<std::ptrdiff_t>(count), u.end(), 0.0f);
    fft.forward(u, spec);
    for (std::size_t k = 0; k < spec.size(); ++k) spec[k] = std::conj(spec[k]) * xspec[k];
    fft.inverse(spec, pad);
    const double scale = 1.0 / static_cast<double>(fft.size());
    for (std::size_t j = 0; j < m; ++j) b[j] = static_cast<double>(pad[j]) * scale;
  } else {
    detail::cross_lags(u.data(), xc.data(), count, m, b.data());
  }
}

Med::Med(std::size_t max_window, int max_filter_length) {
  if (max_filter_length < 2 || max_filter_length > kMaxMedLength) {
    throw std::invalid_argument("Med: max_filter_length " + std::to_string(max_filter_length) + " outside 2.." +
                                std::to_string(kMaxMedLength));
  }
  if (max_window < 2 * static_cast<std::size_t>(max_filter_length)) {
    throw std::invalid_argument("Med: max_window " + std::to_string(max_window) + " < 2 * max_filter_length " +
                                std::to_string(2 * max_filter_length));
  }
  impl_ = std::make_unique<Impl>(max_window, static_cast<std::size_t>(max_filter_length));
}

Med::~Med() = default;
Med::Med(Med&&) noexcept = default;
Med& Med::operator=(Med&&) noexcept = default;

std::size_t Med::max_window() const noexcept { return impl_->max_window; }
int Med::max_filter_length() const noexcept { return static_cast<int>(impl_->max_len); }
bool Med::designed() const noexcept { return impl_->held_len > 0; }
std::span<const float> Med::filter() const noexcept { return {impl_->held_h.data(), impl_->held_len}; }

Status Med::set_filter(std::span<const float> f) noexcept {
  Impl& s = *impl_;
  if (f.size() < 2 || f.size() > s.max_len) return Status::kBadArgument;
  for (float v : f) {
    if (!std::isfinite(v)) return Status::kBadArgument;
  }
  const std::size_t m = f.size();
  for (std::size_t j = 0; j < m; ++j) {
    s.held_h[j] = f[j];
    s.held[j] = f[m - 1 - j];
  }
  s.held_len = m;
  return Status::kOk;
}

Status Med::apply(std::span<const float> x, std::span<float> y, std::size_t& written) const noexcept {
  written = 0;
  const Impl& s = *impl_;
  if (s.held_len == 0) return Status::kNotFitted;
  const std::size_t m = s.held_len;
  if (x.size() < m) return Status::kTooShort;
  const std::size_t count = x.size() - m + 1;
  if (y.size() < count) return Status::kBadArgument;
  detail::fir_correlate_centered(x.data(), static_cast<float>(mean(x)), s.held.data(), m, y.data(), count);
  written = count;
  return Status::kOk;
}

MedResult Med::design(std::span<const float> x, const MedParams& params, std::span<float> yout) noexcept {
  Impl& s = *impl_;
  MedResult res;
  if (!params_ok(params, static_cast<int>(s.max_len))) {
    res.status = Status::kBadArgument;
    return res;
  }
  const std::size_t m = static_cast<std::size_t>(params.filter_length);
  res.status = check_signal(x, 2 * m);
  if (res.status != Status::kOk) return res;
  if (x.size() > s.max_window) {
    res.status = Status::kTooLong;
    return res;
  }
  const std::size_t n = x.size();
  const std::size_t count = n - m + 1;
  if (!yout.empty() && yout.size() < count) {
    res.status = Status::kBadArgument;
    return res;
  }
  const bool use_fft = params.correlation == MedCorrelation::kFft ||
                       (params.correlation == MedCorrelation::kAuto && params.filter_length > kDirectUpTo);

  const float mu = static_cast<float>(mean(x));
  for (std::size_t i = 0; i < n; ++i) s.xc[i] = x[i] - mu;
  res.kurtosis_in = kurtosis(x);

  // R_jk = sum_{i<count} x[i+j] x[i+k] exactly over the valid outputs (Endo & Randall's matrix,
  // Toeplitz up to edge terms): first row by the cross-lag kernel or by FFT, then the recursion
  // R_{j,j+d} = R_{j-1,j-1+d} + x[count-1+j] x[count-1+j+d] - x[j-1] x[j-1+d].
  if (use_fft) {
    std::fill(s.pad.begin(), s.pad.end(), 0.0f);
    std::copy(s.xc.begin(), s.xc.begin() + static_cast<std::ptrdiff_t>(n), s.pad.begin());
    s.fft.forward(s.pad, s.xspec);
    // R_0d = sum_{i<count} x[i] x[i+d] = full autocorrelation at lag d minus its tail.
    for (std::size_t k = 0; k < s.spec.size(); ++k) s.spec[k] = std::complex<float>(std::norm(s.xspec[k]), 0.0f);
    s.fft.inverse(s.spec, s.y);
    const double scale = 1.0 / static_cast<double>(s.fft.size());
    for (std::size_t d = 0; d < m; ++d) {
      double full = static_cast<double>(s.y[d]) * scale;
      for (std::size_t i = count; i + d < n; ++i) full -= static_cast<double>(s.xc[i]) * s.xc[i + d];
      s.b[d] = full;
    }
  } else {
    detail::cross_lags(s.xc.data(), s.xc.data(), count, m, s.b.data());
  }
  double* r = s.rmat.data();
  const std::size_t ld = s.max_len;
  for (std::size_t d = 0; d < m; ++d) r[d] = r[d * ld] = s.b[d];
  for (std::size_t j = 1; j < m; ++j) {
    for (std::size_t d = 0; j + d < m; ++d) {
      const double v = r[(j - 1) * ld + (j - 1 + d)] +
                       static_cast<double>(s.xc[count - 1 + j]) * s.xc[count - 1 + j + d] -
                       static_cast<double>(s.xc[j - 1]) * s.xc[j - 1 + d];
      r[j * ld + j + d] = v;
      r[(j + d) * ld + j] = v;
    }
  }
  // A whisker of diagonal loading keeps R invertible for (nearly) rank-deficient windows, e.g. a
  // pure tone, without moving the solution for real data (1e-9 of the signal power).
  const double load = 1e-9 * r[0];
  for (std::size_t j = 0; j < m; ++j) r[j * ld + j] += load;
  if (!cholesky(r, m, ld)) {
    res.status = Status::kNumerical;
    return res;
  }

  // Start: unit impulse at the centre tap (deterministic).
  std::fill(s.g.begin(), s.g.end(), 0.0f);
  s.g[m / 2] = 1.0f;
  double s2 = 0.0, s4 = 0.0;
  s.correlate(n, m, use_fft, s2, s4);
  double obj = s4 / (s2 * s2);
  for (int it = 1; it <= params.max_iterations; ++it) {
    s.cross(n, m, use_fft);
    cholesky_solve(r, m, ld, s.b.data());  // Endo & Randall eq. 12 (the s2/s4 factor drops out in the normalisation)
    double norm = 0.0;
    for (std::size_t j = 0; j < m; ++j) norm += s.b[j] * s.b[j];
    norm = std::sqrt(norm);
    if (!(norm > 0.0) || !std::isfinite(norm)) {
      res.status = Status::kNumerical;
      return res;
    }
    for (std::size_t j = 0; j < m; ++j) s.g[j] = static_cast<float>(s.b[j] / norm);
    s.correlate(n, m, use_fft, s2, s4);
    const double next = s4 / (s2 * s2);
    res.iterations = it;
    if (!std::isfinite(next)) {
      res.status = Status::kNumerical;
      return res;
    }
    const bool done = std::fabs(next - obj) <= params.tolerance * std::fabs(obj);
    obj = next;
    if (done) {
      res.converged = true;
      break;
    }
  }
  res.kurtosis_out = kurtosis(std::span<const float>(s.y.data(), count));
  for (std::size_t j = 0; j < m; ++j) {
    s.held[j] = s.g[j];
    s.held_h[j] = s.g[m - 1 - j];
  }
  s.held_len = m;
  if (!yout.empty()) std::copy(s.y.begin(), s.y.begin() + static_cast<std::ptrdiff_t>(count), yout.begin());
  res.status = Status::kOk;
  return res;
}

}  // namespace torsion::dsp
