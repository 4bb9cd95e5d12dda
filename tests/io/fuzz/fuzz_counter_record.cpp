// SPDX-License-Identifier: Apache-2.0
// libFuzzer target: the counter-card record decoder never crashes, whatever the bytes and chunking.
// The first input byte picks the chunk size and whether a header is expected.
#include <cstdint>
#include <cstdlib>

#include "io/counter_record.hpp"

using namespace torsion::io;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::size_t chunk = 1 + (data[0] & 0x3F);
  CounterStreamDecoder dec((data[0] & 0x80) != 0);
  std::uint64_t records = 0;
  for (std::size_t pos = 1; pos < size; pos += chunk) {
    const std::size_t n = size - pos < chunk ? size - pos : chunk;
    if (!dec.feed(std::span<const std::uint8_t>(data + pos, n), [&](const CounterRecord&) { ++records; })) break;
  }
  if (records != dec.stats().records) std::abort();
  return 0;
}
