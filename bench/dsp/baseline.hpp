// SPDX-License-Identifier: Apache-2.0
#pragma once
// The straightforward implementation a user would write first: direct-form loops in double,
// FFTW plans made inside every call, full-length transforms per band. Same steps and parameters
// as the library's kernels; bench_dsp reports the ratio.

#include <cstddef>
#include <span>
#include <vector>

namespace torsion::dsp::baseline {

// Yule-Walker AR fit: direct autocorrelation sums, Levinson. Returns a[0..p].
std::vector<double> ar_fit(std::span<const float> x, int order);
// Direct-form prediction-error filter, one output at a time.
std::vector<float> ar_filter(std::span<const float> x, const std::vector<double>& a);
// MED (Endo & Randall), direct-form loops, dense R, Gaussian elimination each iteration.
std::vector<float> med(std::span<const float> x, int length, int iterations);
// Fast kurtogram by masking the full spectrum for every band and a full-length inverse FFT
// (plan made per call). Returns the best band's SK.
double kurtogram(std::span<const float> x, int max_level);
// Squared-envelope spectrum of a band: plans per call, full complex transforms.
std::vector<float> squared_envelope_spectrum(std::span<const float> x, double low, double high);
// Hann amplitude spectrum, plan per call.
std::vector<float> amplitude_spectrum(std::span<const float> x);

}  // namespace torsion::dsp::baseline
