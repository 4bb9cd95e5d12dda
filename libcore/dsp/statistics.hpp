// SPDX-License-Identifier: Apache-2.0
#pragma once
// Descriptive statistics of one window. Samples are float; every sum is accumulated in double
// (a 65,536-sample window of IAS has a large mean and small fluctuations, where float sums lose
// the digits that kurtosis needs). Two passes: the mean, then centred moments.
//
// Scalar functions return a quiet NaN on bad input (empty, non-finite, or - for the ones that
// divide by the spread - constant); moments() says which with its Status.

#include <cstddef>
#include <span>

#include "dsp/status.hpp"

namespace torsion::dsp {

struct Moments {
  Status status = Status::kEmpty;
  std::size_t count = 0;
  double mean = 0;
  double rms = 0;           // sqrt(mean(x^2)), about zero (includes the mean)
  double std_dev = 0;       // population standard deviation, sqrt(mean((x - mean)^2))
  double peak_abs = 0;      // max |x - mean|
  double crest_factor = 0;  // peak_abs / std_dev: the AC crest factor (for IAS the DC is the speed)
  double skewness = 0;      // mean((x - mean)^3) / std_dev^3
  double kurtosis = 0;      // mean((x - mean)^4) / std_dev^4, normalised: Gaussian = 3 (not excess)
};

// Everything above in two passes. status: kEmpty, kNonFinite, kConstant (then mean/rms are set,
// the ratios are NaN), else kOk.
Moments moments(std::span<const float> x) noexcept;
Moments moments(std::span<const double> x) noexcept;

double mean(std::span<const float> x) noexcept;
double mean(std::span<const double> x) noexcept;
double rms(std::span<const float> x) noexcept;  // about zero
double rms(std::span<const double> x) noexcept;
double crest_factor(std::span<const float> x) noexcept;  // max|x - mean| / std_dev
double crest_factor(std::span<const double> x) noexcept;
double kurtosis(std::span<const float> x) noexcept;  // normalised 4th moment, Gaussian = 3
double kurtosis(std::span<const double> x) noexcept;

}  // namespace torsion::dsp
