// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-trend's time arguments and its time column.
//
// parse_time accepts
//   ISO-8601: 2026-12-18, 2026-12-18T16:10, 2026-12-18T16:10:05, 2026-12-18T16:10:05.250 (a space
//             may replace the T), each with an optional zone: Z, +01:00, -0330; no zone is UTC;
//   relative: now, or -N followed by s, m, h, d or w (-90s, -2h, -7d): that long before `now_ns`.
// Anything else throws std::invalid_argument saying what is accepted.

#include <cstdint>
#include <string>
#include <string_view>

namespace torsion::tools::trend {

[[nodiscard]] std::int64_t parse_time(std::string_view text, std::int64_t now_ns);

// "2026-12-18T16:10:05.250Z" (UTC, milliseconds).
[[nodiscard]] std::string format_time(std::int64_t t_ns);

[[nodiscard]] std::int64_t realtime_now_ns() noexcept;

}  // namespace torsion::tools::trend
