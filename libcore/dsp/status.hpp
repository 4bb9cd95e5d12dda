// SPDX-License-Identifier: Apache-2.0
#pragma once
// Outcome of a dsp kernel call on one window. Hot-path calls never throw: they return a Status
// (or a result struct carrying one) and leave outputs unspecified unless the status is kOk.
// Set-up (constructors, parameter checks) throws std::invalid_argument with the full context.

#include <cstddef>
#include <cstdint>
#include <span>

namespace torsion::dsp {

enum class Status : std::uint8_t {
  kOk = 0,
  kEmpty,        // the input span has no samples
  kTooShort,     // fewer samples than the kernel needs (e.g. <= AR order, < MED filter length)
  kTooLong,      // more samples than the object was built for
  kNonFinite,    // a NaN or an infinity in the input
  kConstant,     // zero variance: kurtosis, AR fits and MED are undefined
  kBadArgument,  // an output span too small, a band outside 0..0.5, an order above the built maximum
  kNotFitted,    // a held model/filter was asked to filter before one was fitted or set
  kNumerical,    // a factorisation or recursion broke down (singular Toeplitz matrix, |k| >= 1)
};

// Short lower-case name ("ok", "too_short", ...), for logs and JSON.
const char* to_string(Status s) noexcept;

// The common input check: kEmpty, kTooShort (size < min_size), kNonFinite, kConstant, else kOk.
// One pass, no allocation.
Status check_signal(std::span<const float> x, std::size_t min_size = 1) noexcept;

}  // namespace torsion::dsp
