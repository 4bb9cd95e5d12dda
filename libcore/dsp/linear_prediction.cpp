// SPDX-License-Identifier: Apache-2.0
#include "dsp/linear_prediction.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "dsp/fft.hpp"
#include "dsp/kernels.hpp"
#include "dsp/statistics.hpp"

namespace torsion::dsp {
namespace {

constexpr int kMaxArOrder = static_cast<int>(detail::kMaxCenteredTaps) - 1;  // bounds the filter's stack buffer

bool params_ok(const ArFitParams& p) noexcept {
  if (p.auto_order) {
    return p.min_order >= 1 && p.max_order >= p.min_order && p.order_step >= 1 && p.max_order <= kMaxArOrder;
  }
  return p.order >= 1 && p.order <= kMaxArOrder;
}

// One order step of the Levinson recursion, shared by Yule-Walker and Burg: with reflection
// coefficient k, a_m[i] = a_(m-1)[i] + k a_(m-1)[m-i] for 0 < i < m, and a_m[m] = k; in place,
// pairing the coefficients from both ends.
void raise_order(double* a, int m, double k) noexcept {
  for (int i = 1, j = m - 1; i <= j; ++i, --j) {
    const double ai = a[i];
    const double aj = a[j];
    a[i] = ai + k * aj;
    if (i != j) a[j] = aj + k * ai;
  }
  a[m] = k;
}

}  // namespace

void validate(const ArFitParams& p) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("ArFitParams: " + what); };
  if (p.auto_order) {
    if (p.min_order < 1) bad("min_order " + std::to_string(p.min_order) + " < 1");
    if (p.max_order < p.min_order) bad("max_order " + std::to_string(p.max_order) + " < min_order " + std::to_string(p.min_order));
    if (p.max_order > kMaxArOrder) bad("max_order " + std::to_string(p.max_order) + " > " + std::to_string(kMaxArOrder));
    if (p.order_step < 1) bad("order_step " + std::to_string(p.order_step) + " < 1");
  } else {
    if (p.order < 1) bad("order " + std::to_string(p.order) + " < 1");
    if (p.order > kMaxArOrder) bad("order " + std::to_string(p.order) + " > " + std::to_string(kMaxArOrder));
  }
}

// ---------------------------------------------------------------------------------------------
Status levinson_durbin(std::span<const double> r, std::span<double> a, double& error_power,
                       std::span<double> reflection) noexcept {
  if (r.empty()) return Status::kBadArgument;
  const std::size_t p = r.size() - 1;
  if (a.size() < p + 1 || (!reflection.empty() && reflection.size() < p)) return Status::kBadArgument;
  if (!(r[0] > 0.0) || !std::isfinite(r[0])) return Status::kNumerical;
  a[0] = 1.0;
  double e = r[0];
  for (std::size_t m = 1; m <= p; ++m) {
    double acc = r[m];
    for (std::size_t i = 1; i < m; ++i) acc += a[i] * r[m - i];
    const double k = -acc / e;
    if (!(std::fabs(k) < 1.0)) return Status::kNumerical;
    for (std::size_t i = 1, j = m - 1; i <= j; ++i, --j) {
      const double ai = a[i];
      const double aj = a[j];
      a[i] = ai + k * aj;
      if (i != j) a[j] = aj + k * ai;
      if (j == 0) break;
    }
    a[m] = k;
    if (!reflection.empty()) reflection[m - 1] = k;
    e *= (1.0 - k * k);
  }
  error_power = e;
  return Status::kOk;
}

// ---------------------------------------------------------------------------------------------
ArModel::ArModel(int max_order) : max_order_(max_order) {
  if (max_order < 1 || max_order > kMaxArOrder) {
    throw std::invalid_argument("ArModel: max_order " + std::to_string(max_order) + " outside 1.." +
                                std::to_string(kMaxArOrder));
  }
  a_.assign(static_cast<std::size_t>(max_order) + 1, 0.0);
  af_.assign(static_cast<std::size_t>(max_order) + 1, 0.0f);
  a_[0] = 1.0;
}

Status ArModel::set(std::span<const double> a, double noise_variance) noexcept {
  if (a.size() < 2 || a.size() > a_.size() || a[0] != 1.0) return Status::kBadArgument;
  for (double v : a) {
    if (!std::isfinite(v)) return Status::kBadArgument;
  }
  const std::size_t p = a.size() - 1;
  std::copy(a.begin(), a.end(), a_.begin());
  for (std::size_t j = 0; j <= p; ++j) af_[j] = static_cast<float>(a[p - j]);  // reversed for the kernel
  order_ = static_cast<int>(p);
  noise_variance_ = noise_variance;
  fit_kurtosis_ = std::numeric_limits<double>::quiet_NaN();
  return Status::kOk;
}

Status ArModel::filter(std::span<const float> x, std::span<float> residual, std::size_t& written) const noexcept {
  written = 0;
  if (order_ <= 0) return Status::kNotFitted;
  const std::size_t p = static_cast<std::size_t>(order_);
  if (x.size() <= p) return Status::kTooShort;
  const std::size_t count = x.size() - p;
  if (residual.size() < count) return Status::kBadArgument;
  // The window mean is removed on the way: IAS carries a large DC (the speed) that would
  // otherwise eat the float digits of the residual.
  const float mu = static_cast<float>(dsp::mean(x));
  detail::fir_correlate_centered(x.data(), mu, af_.data(), p + 1, residual.data(), count);
  written = count;
  return Status::kOk;
}

// ---------------------------------------------------------------------------------------------
struct ArFitter::Impl {
  std::size_t max_window;
  int max_order;
  RealFftD fft;
  AlignedVector<double> xd;
  AlignedVector<std::complex<double>> spec;
  std::vector<double> r;
  std::vector<double> table;  // (max_order + 1)^2: coefficients at every order, row m = a of order m
  std::vector<double> err;    // error power at every order
  std::vector<double> f, b;   // Burg's forward and backward errors
  std::vector<float> resid;   // order search residual
  ArModel trial;

  Impl(std::size_t w, int p)
      : max_window(w), max_order(p), fft(good_fft_size(w + static_cast<std::size_t>(p) + 1)),
        xd(fft.size()), spec(fft.bins()), r(static_cast<std::size_t>(p) + 1),
        table(static_cast<std::size_t>(p + 1) * static_cast<std::size_t>(p + 1)), err(static_cast<std::size_t>(p) + 1),
        f(w), b(w), resid(w), trial(p) {}

  double* row(int m) { return table.data() + static_cast<std::size_t>(m) * static_cast<std::size_t>(max_order + 1); }

  Status yule_walker(std::span<const float> x, int p);
  Status burg(std::span<const float> x, double mu, int p);
};

ArFitter::ArFitter(std::size_t max_window, int max_order) {
  if (max_order < 1 || max_order > kMaxArOrder) {
    throw std::invalid_argument("ArFitter: max_order " + std::to_string(max_order) + " outside 1.." +
                                std::to_string(kMaxArOrder));
  }
  if (max_window <= static_cast<std::size_t>(max_order) + 1) {
    throw std::invalid_argument("ArFitter: max_window " + std::to_string(max_window) + " must exceed max_order + 1 = " +
                                std::to_string(max_order + 1));
  }
  impl_ = std::make_unique<Impl>(max_window, max_order);
}

ArFitter::~ArFitter() = default;

Status ArFitter::autocorrelation(std::span<const float> x, std::span<double> out) noexcept {
  Impl& s = *impl_;
  if (x.empty()) return Status::kEmpty;
  if (x.size() > s.max_window) return Status::kTooLong;
  if (out.empty() || out.size() > static_cast<std::size_t>(s.max_order) + 1 || out.size() > x.size()) {
    return Status::kBadArgument;
  }
  const double mu = mean(x);
  std::fill(s.xd.begin(), s.xd.end(), 0.0);
  for (std::size_t i = 0; i < x.size(); ++i) s.xd[i] = static_cast<double>(x[i]) - mu;
  s.fft.forward(s.xd, s.spec);
  for (auto& c : s.spec) c = std::complex<double>(std::norm(c), 0.0);
  s.fft.inverse(s.spec, s.xd);
  // Unnormalised inverse: divide by the FFT size; biased estimate: divide by N.
  const double scale = 1.0 / (static_cast<double>(s.fft.size()) * static_cast<double>(x.size()));
  for (std::size_t k = 0; k < out.size(); ++k) out[k] = s.xd[k] * scale;
  return Status::kOk;
}

Status ArFitter::Impl::yule_walker(std::span<const float> x, int p) {
  (void)x;
  // Levinson-Durbin, recording the coefficients of every order on the way.
  double* a = row(p);  // scratch: the final row holds the running coefficients
  a[0] = 1.0;
  double e = r[0];
  if (!(e > 0.0)) return Status::kNumerical;
  err[0] = e;
  for (int m = 1; m <= p; ++m) {
    double acc = r[static_cast<std::size_t>(m)];
    for (int i = 1; i < m; ++i) acc += a[i] * r[static_cast<std::size_t>(m - i)];
    const double k = -acc / e;
    if (!(std::fabs(k) < 1.0)) return Status::kNumerical;
    raise_order(a, m, k);
    e *= (1.0 - k * k);
    err[static_cast<std::size_t>(m)] = e;
    if (m < p) std::copy(a, a + m + 1, row(m));
  }
  return Status::kOk;
}

Status ArFitter::Impl::burg(std::span<const float> x, double mu, int p) {
  const std::size_t n = x.size();
  double e = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    f[i] = b[i] = static_cast<double>(x[i]) - mu;
    e += f[i] * f[i];
  }
  e /= static_cast<double>(n);
  if (!(e > 0.0)) return Status::kNumerical;
  double* a = row(p);
  a[0] = 1.0;
  err[0] = e;
  for (int m = 1; m <= p; ++m) {
    const std::size_t mm = static_cast<std::size_t>(m);
    double num = 0.0;
    double den = 0.0;
#pragma omp simd reduction(+ : num, den)
    for (std::size_t i = mm; i < n; ++i) {
      num += f[i] * b[i - 1];
      den += f[i] * f[i] + b[i - 1] * b[i - 1];
    }
    if (!(den > 0.0)) return Status::kNumerical;
    const double k = -2.0 * num / den;
    if (!(std::fabs(k) < 1.0)) return Status::kNumerical;
    // f_m[i] = f[i] + k b[i-1];  b_m[i] = b[i-1] + k f[i]; descending so b[i-1] is still old.
    for (std::size_t i = n - 1; i >= mm; --i) {
      const double fi = f[i];
      const double bi1 = b[i - 1];
      f[i] = fi + k * bi1;
      b[i] = bi1 + k * fi;
    }
    raise_order(a, m, k);
    e *= (1.0 - k * k);
    err[mm] = e;
    if (m < p) std::copy(a, a + m + 1, row(m));
  }
  return Status::kOk;
}

Status ArFitter::fit(std::span<const float> x, const ArFitParams& params, ArModel& model) noexcept {
  Impl& s = *impl_;
  if (!params_ok(params)) return Status::kBadArgument;
  const int p = params.auto_order ? params.max_order : params.order;
  if (p > s.max_order || p > model.max_order()) return Status::kBadArgument;
  const Status chk = check_signal(x, static_cast<std::size_t>(p) + 2);
  if (chk != Status::kOk) return chk;
  if (x.size() > s.max_window) return Status::kTooLong;

  const double mu = mean(x);
  Status st;
  if (params.method == ArMethod::kYuleWalker) {
    st = autocorrelation(x, std::span<double>(s.r.data(), static_cast<std::size_t>(p) + 1));
    if (st != Status::kOk) return st;
    st = s.yule_walker(x, p);
  } else {
    st = s.burg(x, mu, p);
  }
  if (st != Status::kOk) return st;

  int best = p;
  double best_kurt = std::numeric_limits<double>::quiet_NaN();
  if (params.auto_order) {
    best_kurt = -std::numeric_limits<double>::infinity();
    for (int m = params.min_order; m <= params.max_order; m += params.order_step) {
      s.trial.set(std::span<const double>(s.row(m), static_cast<std::size_t>(m) + 1), s.err[static_cast<std::size_t>(m)]);
      std::size_t written = 0;
      if (s.trial.filter(x, s.resid, written) != Status::kOk) continue;
      const double k = kurtosis(std::span<const float>(s.resid.data(), written));
      if (std::isfinite(k) && k > best_kurt) {
        best_kurt = k;
        best = m;
      }
    }
    if (!std::isfinite(best_kurt)) return Status::kNumerical;
  }
  const Status set_st = model.set(std::span<const double>(s.row(best), static_cast<std::size_t>(best) + 1),
                                  s.err[static_cast<std::size_t>(best)]);
  if (set_st != Status::kOk) return Status::kNumerical;
  model.mean_ = mu;
  model.fit_kurtosis_ = best_kurt;
  return Status::kOk;
}

}  // namespace torsion::dsp
