// SPDX-License-Identifier: Apache-2.0
#include "dsp/status.hpp"

#include <cmath>

#include "dsp/kernels.hpp"

namespace torsion::dsp {

const char* to_string(Status s) noexcept {
  switch (s) {
    case Status::kOk: return "ok";
    case Status::kEmpty: return "empty";
    case Status::kTooShort: return "too_short";
    case Status::kTooLong: return "too_long";
    case Status::kNonFinite: return "non_finite";
    case Status::kConstant: return "constant";
    case Status::kBadArgument: return "bad_argument";
    case Status::kNotFitted: return "not_fitted";
    case Status::kNumerical: return "numerical";
  }
  return "unknown";
}

TORSION_DSP_CLONES
Status check_signal(std::span<const float> x, std::size_t min_size) noexcept {
  if (x.empty()) return Status::kEmpty;
  if (x.size() < min_size) return Status::kTooShort;
  // x - x is 0 for finite x and NaN for NaN/inf: one branch-free reduction finds both.
  float probe = 0.0f;
  float lo = x[0];
  float hi = x[0];
  const float* p = x.data();
#pragma omp simd reduction(+ : probe) reduction(min : lo) reduction(max : hi)
  for (std::size_t i = 0; i < x.size(); ++i) {
    const float v = p[i];
    probe += v - v;
    lo = v < lo ? v : lo;
    hi = v > hi ? v : hi;
  }
  if (!std::isfinite(probe)) return Status::kNonFinite;
  if (!(hi > lo)) return Status::kConstant;
  return Status::kOk;
}

}  // namespace torsion::dsp
