// SPDX-License-Identifier: Apache-2.0
#pragma once
// Ring sizing and overrun policy (a channel's "ring" block):
//   { "capacity": 262144,          // elements, a power of two in [2, 2^30]
//     "overrun": "drop_oldest" }   // drop_oldest | drop_newest

#include <cstddef>
#include <string_view>

#include "config/json_reader.hpp"

namespace torsion::io {

enum class OverrunPolicy {
  drop_newest,  // a push into a full ring is refused (the new element is dropped)
  drop_oldest,  // a push into a full ring evicts the oldest element (freshest data kept)
};

struct RingConfig {
  std::size_t capacity = 262144;
  OverrunPolicy overrun = OverrunPolicy::drop_oldest;
};

void parse_ring_config(config::ObjectReader& r, RingConfig& out);

[[nodiscard]] std::string_view to_string(OverrunPolicy p) noexcept;
[[nodiscard]] constexpr bool is_power_of_two(std::size_t n) noexcept { return n != 0 && (n & (n - 1)) == 0; }

}  // namespace torsion::io
