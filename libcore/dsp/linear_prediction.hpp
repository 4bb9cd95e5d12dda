// SPDX-License-Identifier: Apache-2.0
#pragma once
// Linear prediction: an autoregressive (AR) model of the window and its prediction-error filter.
// The residual e[n] = x[n] + sum_{k=1..p} a_k x[n-k] keeps what the model cannot predict - the
// impulses of a bearing fault - and removes the deterministic gear-mesh and shaft lines (paper
// Section 4.2; Sawalhi & Randall, MSSP 21 (2007) 2616).
//
// Method (docs/dsp.md): the default is Yule-Walker (autocorrelation method, biased estimate,
// solved by the Levinson-Durbin recursion). It costs O(N log N + p^2) - the autocorrelation comes
// from one double-precision FFT - gives every order up to p in one recursion (which the order
// search needs), and its filter is always minimum-phase. Burg is offered for short windows where
// the biased autocorrelation smears lines; it costs O(N p) and is slower at N = 65,536, p = 100.
// The fit is in double; the filter runs in float with the window mean removed first.
//
// Order: fixed, or chosen in [min_order, max_order] (step order_step) as the order whose
// residual has the highest kurtosis (Sawalhi & Randall). The search filters once per candidate,
// so it belongs at baseline teach-in, not in every window.
//
// Use: an ArFitter (workspace, built once for a maximum window and order) fits an ArModel; the
// model can be refitted each window or fitted once on a healthy baseline and held.

#include <cstddef>
#include <memory>
#include <span>
#include <vector>

#include "dsp/status.hpp"

namespace torsion::dsp {

enum class ArMethod { kYuleWalker, kBurg };

struct ArFitParams {
  ArMethod method = ArMethod::kYuleWalker;
  bool auto_order = false;  // false: use `order`; true: search [min_order, max_order]
  int order = 100;
  int min_order = 10;
  int max_order = 100;
  int order_step = 5;
};

// Throws std::invalid_argument naming the field if a value is out of range (orders >= 1,
// min_order <= max_order, order_step >= 1).
void validate(const ArFitParams& p);

// An AR model: a[0] = 1, a[1..p]. Capacity for max_order is reserved at construction, so
// refitting never allocates.
class ArModel {
 public:
  explicit ArModel(int max_order = 100);

  bool fitted() const noexcept { return order_ > 0; }
  int order() const noexcept { return order_; }
  int max_order() const noexcept { return max_order_; }
  // a[0..order], a[0] == 1 (prediction-error filter taps).
  std::span<const double> coefficients() const noexcept { return {a_.data(), static_cast<std::size_t>(order_) + 1}; }
  double noise_variance() const noexcept { return noise_variance_; }  // final prediction-error power
  double mean() const noexcept { return mean_; }                      // mean of the window it was fitted on
  // Residual kurtosis seen at fit time (the order search's objective; NaN if not computed).
  double fit_kurtosis() const noexcept { return fit_kurtosis_; }

  // Sets the taps by hand: a[0] must be 1, a.size()-1 <= max_order. kBadArgument otherwise.
  Status set(std::span<const double> a, double noise_variance = 0.0) noexcept;
  void clear() noexcept { order_ = 0; }

  // Prediction-error filter over one window: subtracts the window's own mean, then writes the
  // x.size() - order() valid residual samples (those with a full history inside the window)
  // to residual[0 ..). Returns their count through `written`. Allocates nothing.
  // Status: kNotFitted, kTooShort (x.size() <= order), kBadArgument (residual too small), kOk.
  // Non-finite input is not checked here (the residual then carries it); call check_signal first.
  Status filter(std::span<const float> x, std::span<float> residual, std::size_t& written) const noexcept;

 private:
  friend class ArFitter;
  int max_order_;
  int order_ = 0;
  double noise_variance_ = 0;
  double mean_ = 0;
  double fit_kurtosis_ = 0;
  std::vector<double> a_;  // max_order + 1
  std::vector<float> af_;  // float taps reversed for the FIR kernel, max_order + 1
};

// Fitting workspace: one per analysis thread.
class ArFitter {
 public:
  // max_window: the longest window fit() will see; max_order: the highest order it may fit.
  // Plans the autocorrelation FFT here. Throws std::invalid_argument if max_order < 1 or
  // max_window <= max_order.
  ArFitter(std::size_t max_window, int max_order);
  ~ArFitter();
  ArFitter(const ArFitter&) = delete;
  ArFitter& operator=(const ArFitter&) = delete;

  // Fits `model` to x (model.max_order() must cover the order asked for). Allocates nothing.
  // Status: check_signal()'s (min size: order + 2), kTooLong, kBadArgument, kNumerical, kOk.
  // On failure `model` is left as it was.
  Status fit(std::span<const float> x, const ArFitParams& params, ArModel& model) noexcept;

  // Biased autocorrelation r[0..lags] (sum over the window / N, mean removed) via FFT in double.
  // Exposed for tests and for MED. out.size() must be > lags and lags <= max_order.
  Status autocorrelation(std::span<const float> x, std::span<double> out) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Levinson-Durbin on r[0..p]: writes a[0..p] (a[0] = 1) and returns the final error power
// through `error_power`; kNumerical if r[0] <= 0 or a reflection coefficient reaches |k| >= 1.
// `reflection` (size >= p) receives k_1..k_p if not empty. Allocates nothing.
Status levinson_durbin(std::span<const double> r, std::span<double> a, double& error_power,
                       std::span<double> reflection = {}) noexcept;

// Direct-form FIR, "valid" part only: y[n] = sum_{k=0..m-1} h[k] x[n + m - 1 - k] for
// n = 0 .. x.size() - m. Blocked and vectorised (the kernel behind ArModel::filter and Med).
// Requires 1 <= m <= 1024, x.size() >= m and y.size() >= x.size() - m + 1; returns false otherwise.
bool fir_valid(std::span<const float> x, std::span<const float> h, std::span<float> y) noexcept;

}  // namespace torsion::dsp
