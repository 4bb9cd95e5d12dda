// SPDX-License-Identifier: Apache-2.0
#pragma once
// Counts the allocations of a test binary: replaces the global operator new / delete. Include it
// in ONE translation unit of a test binary (it defines the replacements), then compare
// torsion::testing::allocations() before and after the call that must not allocate.

#include <atomic>
#include <cstdlib>
#include <new>

namespace torsion::testing {
inline std::atomic<long> g_allocations{0};
inline long allocations() noexcept { return g_allocations.load(std::memory_order_relaxed); }
}  // namespace torsion::testing

// GCC flags free() in a replaced operator delete as mismatched; it is the matching pair here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  torsion::testing::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop
