// SPDX-License-Identifier: Apache-2.0
#include "io/ring_config.hpp"

#include <string>

namespace torsion::io {

void parse_ring_config(config::ObjectReader& r, RingConfig& out) {
  r.optional("capacity", out.capacity, config::Range::closed(2, static_cast<double>(std::size_t{1} << 30)));
  if (r.has("capacity") && !is_power_of_two(out.capacity))
    r.report("capacity", "must be a power of two, got " + std::to_string(out.capacity));
  r.optional_enum("overrun", out.overrun,
                  {{"drop_oldest", OverrunPolicy::drop_oldest}, {"drop_newest", OverrunPolicy::drop_newest}});
  r.finish();
}

std::string_view to_string(OverrunPolicy p) noexcept {
  return p == OverrunPolicy::drop_oldest ? "drop_oldest" : "drop_newest";
}

}  // namespace torsion::io
