// SPDX-License-Identifier: Apache-2.0
#pragma once
// Internal vectorised kernels shared by linear prediction and MED (not a public interface).
// Both are cloned for AVX-512, AVX2 and baseline x86-64 and picked at load time (ifunc), so the
// library stays portable and still uses the wide units where they exist.

#include <cstddef>

// Clones a hot function for AVX-512, AVX2 and baseline x86-64 (ifunc dispatch at load time).
// Not under ThreadSanitizer: GCC instruments the ifunc resolver, which the dynamic loader runs
// while relocating, before the TSan runtime is initialised — the program dies in
// `moments [clone .resolver]` before main (seen in test_pipeline_e2e).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define TORSION_DSP_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TORSION_DSP_CLONES
#endif

namespace torsion::dsp::detail {

// y[i] = sum_{j=0..m-1} g[j] x[i + j] for i in [0, count): correlation form of the FIR (g is the
// reversed impulse response). x must hold count + m - 1 samples.
void fir_correlate(const float* x, const float* g, std::size_t m, float* y, std::size_t count) noexcept;

// As fir_correlate, on x - offset (the offset is removed block by block through a stack buffer,
// so a large DC does not eat the float digits). m <= kMaxCenteredTaps.
inline constexpr std::size_t kMaxCenteredTaps = 1024;
void fir_correlate_centered(const float* x, float offset, const float* g, std::size_t m, float* y,
                            std::size_t count) noexcept;

// b[j] = sum_{i=0..count-1} u[i] x[i + j] for j in [0, lags): float products, block sums in
// double. x must hold count + lags - 1 samples.
void cross_lags(const float* u, const float* x, std::size_t count, std::size_t lags, double* b) noexcept;

// u[i] = y[i]^3 and s2 = sum y^2, s4 = sum y^4 in one pass (float within 1024-sample blocks,
// double across): the MED objective and the next iteration's input.
void cube_and_moments(const float* y, float* u, std::size_t count, double& s2, double& s4) noexcept;

}  // namespace torsion::dsp::detail
