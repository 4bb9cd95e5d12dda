// SPDX-License-Identifier: Apache-2.0
#pragma once
// An element type that counts constructions and destructions and detects use after destruction
// and double destruction (a magic word set by every constructor and cleared by the destructor).

#include <atomic>
#include <cstdint>

namespace torsion::test {

struct Tracked {
  static constexpr std::uint64_t kAlive = 0x600DF00D600DF00Dull;
  static inline std::atomic<std::int64_t> constructed{0};
  static inline std::atomic<std::int64_t> destroyed{0};
  static inline std::atomic<std::int64_t> bad_destroy{0};  // destroyed twice or never constructed
  static inline std::atomic<std::int64_t> bad_use{0};      // copied/moved/assigned from a dead object

  std::uint64_t magic = kAlive;
  std::uint64_t value = 0;

  Tracked() noexcept { constructed.fetch_add(1, std::memory_order_relaxed); }
  explicit Tracked(std::uint64_t v) noexcept : value(v) { constructed.fetch_add(1, std::memory_order_relaxed); }
  Tracked(const Tracked& o) noexcept : value(o.value) {
    check(o);
    constructed.fetch_add(1, std::memory_order_relaxed);
  }
  Tracked(Tracked&& o) noexcept : value(o.value) {
    check(o);
    constructed.fetch_add(1, std::memory_order_relaxed);
  }
  Tracked& operator=(const Tracked& o) noexcept {
    check(o);
    check(*this);
    value = o.value;
    return *this;
  }
  Tracked& operator=(Tracked&& o) noexcept {
    check(o);
    check(*this);
    value = o.value;
    return *this;
  }
  ~Tracked() {
    if (magic != kAlive) bad_destroy.fetch_add(1, std::memory_order_relaxed);
    magic = 0xDEADDEADDEADDEADull;
    destroyed.fetch_add(1, std::memory_order_relaxed);
  }
  static void check(const Tracked& o) noexcept {
    if (o.magic != kAlive) bad_use.fetch_add(1, std::memory_order_relaxed);
  }
  static std::int64_t alive() noexcept { return constructed.load() - destroyed.load(); }
  static void reset() noexcept {
    constructed = 0;
    destroyed = 0;
    bad_destroy = 0;
    bad_use = 0;
  }
};

}  // namespace torsion::test
