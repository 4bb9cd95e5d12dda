// SPDX-License-Identifier: Apache-2.0
#include <algorithm>

#include "dsp/kernels.hpp"
#include "dsp/linear_prediction.hpp"

namespace torsion::dsp {
namespace detail {
namespace {
// Outputs per block: the block of y and the x it reads (block + m) stay in L1.
constexpr std::size_t kBlock = 1024;
}  // namespace

TORSION_DSP_CLONES
void fir_correlate(const float* x, const float* g, std::size_t m, float* y, std::size_t count) noexcept {
  for (std::size_t i0 = 0; i0 < count; i0 += kBlock) {
    const std::size_t nb = std::min(kBlock, count - i0);
    float* __restrict yb = y + i0;
    const float* __restrict xb = x + i0;
#pragma omp simd
    for (std::size_t i = 0; i < nb; ++i) yb[i] = 0.0f;
    std::size_t j = 0;
    // Eight (then four) taps per sweep: one load/store of y per eight multiply-adds.
    for (; j + 8 <= m; j += 8) {
      const float c0 = g[j], c1 = g[j + 1], c2 = g[j + 2], c3 = g[j + 3];
      const float c4 = g[j + 4], c5 = g[j + 5], c6 = g[j + 6], c7 = g[j + 7];
      const float* __restrict x0 = xb + j;
#pragma omp simd
      for (std::size_t i = 0; i < nb; ++i) {
        yb[i] += (c0 * x0[i] + c1 * x0[i + 1] + c2 * x0[i + 2] + c3 * x0[i + 3]) +
                 (c4 * x0[i + 4] + c5 * x0[i + 5] + c6 * x0[i + 6] + c7 * x0[i + 7]);
      }
    }
    for (; j + 4 <= m; j += 4) {
      const float c0 = g[j], c1 = g[j + 1], c2 = g[j + 2], c3 = g[j + 3];
      const float* __restrict x0 = xb + j;
#pragma omp simd
      for (std::size_t i = 0; i < nb; ++i) {
        yb[i] += c0 * x0[i] + c1 * x0[i + 1] + c2 * x0[i + 2] + c3 * x0[i + 3];
      }
    }
    for (; j < m; ++j) {
      const float c = g[j];
      const float* __restrict x0 = xb + j;
#pragma omp simd
      for (std::size_t i = 0; i < nb; ++i) yb[i] += c * x0[i];
    }
  }
}

TORSION_DSP_CLONES
void cross_lags(const float* u, const float* x, std::size_t count, std::size_t lags, double* b) noexcept {
  for (std::size_t j = 0; j < lags; ++j) b[j] = 0.0;
  for (std::size_t i0 = 0; i0 < count; i0 += kBlock) {
    const std::size_t nb = std::min(kBlock, count - i0);
    const float* __restrict ub = u + i0;
    const float* __restrict xb = x + i0;
    std::size_t j = 0;
    for (; j + 8 <= lags; j += 8) {
      float a0 = 0, a1 = 0, a2 = 0, a3 = 0, a4 = 0, a5 = 0, a6 = 0, a7 = 0;
      const float* __restrict x0 = xb + j;
#pragma omp simd reduction(+ : a0, a1, a2, a3, a4, a5, a6, a7)
      for (std::size_t i = 0; i < nb; ++i) {
        const float v = ub[i];
        a0 += v * x0[i];
        a1 += v * x0[i + 1];
        a2 += v * x0[i + 2];
        a3 += v * x0[i + 3];
        a4 += v * x0[i + 4];
        a5 += v * x0[i + 5];
        a6 += v * x0[i + 6];
        a7 += v * x0[i + 7];
      }
      b[j] += a0;
      b[j + 1] += a1;
      b[j + 2] += a2;
      b[j + 3] += a3;
      b[j + 4] += a4;
      b[j + 5] += a5;
      b[j + 6] += a6;
      b[j + 7] += a7;
    }
    for (; j + 4 <= lags; j += 4) {
      float a0 = 0, a1 = 0, a2 = 0, a3 = 0;
      const float* __restrict x0 = xb + j;
#pragma omp simd reduction(+ : a0, a1, a2, a3)
      for (std::size_t i = 0; i < nb; ++i) {
        const float v = ub[i];
        a0 += v * x0[i];
        a1 += v * x0[i + 1];
        a2 += v * x0[i + 2];
        a3 += v * x0[i + 3];
      }
      b[j] += a0;
      b[j + 1] += a1;
      b[j + 2] += a2;
      b[j + 3] += a3;
    }
    for (; j < lags; ++j) {
      float a = 0;
      const float* __restrict x0 = xb + j;
#pragma omp simd reduction(+ : a)
      for (std::size_t i = 0; i < nb; ++i) a += ub[i] * x0[i];
      b[j] += a;
    }
  }
}

TORSION_DSP_CLONES
void cube_and_moments(const float* y, float* u, std::size_t count, double& s2, double& s4) noexcept {
  double t2 = 0.0;
  double t4 = 0.0;
  for (std::size_t i0 = 0; i0 < count; i0 += kBlock) {
    const std::size_t nb = std::min(kBlock, count - i0);
    const float* __restrict yb = y + i0;
    float* __restrict ub = u + i0;
    float a2 = 0.0f;
    float a4 = 0.0f;
#pragma omp simd reduction(+ : a2, a4)
    for (std::size_t i = 0; i < nb; ++i) {
      const float v = yb[i];
      const float v2 = v * v;
      a2 += v2;
      a4 += v2 * v2;
      ub[i] = v2 * v;
    }
    t2 += a2;
    t4 += a4;
  }
  s2 = t2;
  s4 = t4;
}

void fir_correlate_centered(const float* x, float offset, const float* g, std::size_t m, float* y,
                            std::size_t count) noexcept {
  constexpr std::size_t kOuter = 2048;
  alignas(64) float buf[kOuter + kMaxCenteredTaps];
  for (std::size_t i0 = 0; i0 < count; i0 += kOuter) {
    const std::size_t nb = std::min(kOuter, count - i0);
    const std::size_t need = nb + m - 1;
#pragma omp simd
    for (std::size_t i = 0; i < need; ++i) buf[i] = x[i0 + i] - offset;
    fir_correlate(buf, g, m, y + i0, nb);
  }
}

}  // namespace detail

bool fir_valid(std::span<const float> x, std::span<const float> h, std::span<float> y) noexcept {
  const std::size_t m = h.size();
  if (m == 0 || x.size() < m) return false;
  const std::size_t count = x.size() - m + 1;
  if (y.size() < count) return false;
  // Correlation form wants the reversed response; m is small (<= a few hundred), so reverse
  // into a stack buffer in chunks would complicate; use a fixed upper bound instead.
  constexpr std::size_t kMaxTaps = 1024;
  if (m > kMaxTaps) return false;
  float g[kMaxTaps];
  for (std::size_t j = 0; j < m; ++j) g[j] = h[m - 1 - j];
  detail::fir_correlate(x.data(), g, m, y.data(), count);
  return true;
}

}  // namespace torsion::dsp
