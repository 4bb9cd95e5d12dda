// SPDX-License-Identifier: Apache-2.0
#pragma once
// The two clocks of the pipeline, as int64 nanoseconds (atomics store them as plain integers).

#include <chrono>
#include <cstdint>

namespace torsion::daemon::pipeline {

inline std::int64_t steady_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
inline std::int64_t realtime_ns() noexcept {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace torsion::daemon::pipeline
