// SPDX-License-Identifier: Apache-2.0
#pragma once
// Bounded lock-free single-producer single-consumer ring.
//
// One thread pushes, one thread pops; any thread may read the statistics. Capacity is a power of
// two; storage is allocated once in the constructor, elements are constructed in place on push
// and destroyed on pop (or eviction, or in the destructor), so T need not be trivially copyable.
// Indices are free-running 64-bit counters (slot = index & mask), never wrap in practice.
//
// Overrun policy when a push finds the ring full:
//  * drop_newest: the push is refused (PushResult::dropped), counted in dropped_newest.
//  * drop_oldest: the producer evicts the oldest element and stores the new one
//    (PushResult::stored_evicted_oldest), counted in dropped_oldest. To evict, the producer must
//    move the consumer's index, which SPSC rings normally never do; it is safe here because the
//    consumer *claims* its range before touching it: pop sets a claim bit in read_ with a CAS,
//    moves the elements out, then publishes read_ + n. The producer evicts only with a CAS from
//    an unclaimed read_ (r → r+1), so exactly one side wins each slot. If the consumer holds a
//    claim at that moment (it is popping the very slot the producer needs), the producer does not
//    wait: the new element is dropped and counted in dropped_newest. Every drop is counted.
// The consumer sees evictions as index gaps in its data (io::Sample::index) and in stats().
// drop_newest mode pops without any CAS (the classic two-index ring).
//
// Producer and consumer indices sit on their own cache lines (no false sharing), and each side
// caches the other's index so the shared line is read only when the ring looks full/empty.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "io/ring_config.hpp"

namespace torsion::io {

enum class PushResult : std::uint8_t {
  stored,                 // stored, nothing lost
  stored_evicted_oldest,  // stored; the oldest element was dropped (drop_oldest)
  dropped,                // not stored: ring full (drop_newest) or contended eviction (drop_oldest)
};

struct RingStats {
  std::uint64_t pushed = 0;          // elements stored
  std::uint64_t popped = 0;          // elements handed to the consumer
  std::uint64_t dropped_newest = 0;  // pushes refused
  std::uint64_t dropped_oldest = 0;  // stored elements evicted before the consumer saw them
  // At rest: pushed == popped + dropped_oldest + size.
};

// Atomic is std::atomic; tests/io/test_spsc_ring_model.cpp substitutes a weak-memory model of it
// to check every interleaving of a small producer/consumer pair.
template <class T, template <class> class Atomic = std::atomic>
class BasicSpscRing {
 public:
  // Throws std::invalid_argument unless capacity is a power of two >= 2.
  BasicSpscRing(std::size_t capacity, OverrunPolicy policy) : policy_(policy) {
    if (!is_power_of_two(capacity) || capacity < 2)
      throw std::invalid_argument("SpscRing: capacity must be a power of two >= 2, got " +
                                  std::to_string(capacity));
    capacity_ = capacity;
    mask_ = capacity - 1;
    slots_ = static_cast<T*>(::operator new(sizeof(T) * capacity, std::align_val_t{alignof(T)}));
  }
  explicit BasicSpscRing(const RingConfig& cfg) : BasicSpscRing(cfg.capacity, cfg.overrun) {}
  BasicSpscRing(const BasicSpscRing&) = delete;
  BasicSpscRing& operator=(const BasicSpscRing&) = delete;
  ~BasicSpscRing() {
    const std::uint64_t w = write_.load(std::memory_order_acquire);
    for (std::uint64_t i = read_.load(std::memory_order_acquire) & ~kClaim; i != w; ++i) slots_[i & mask_].~T();
    ::operator delete(slots_, std::align_val_t{alignof(T)});
  }

  // ---- producer side ----
  template <class... Args>
  PushResult emplace(Args&&... args) noexcept(std::is_nothrow_constructible_v<T, Args...>) {
    const std::uint64_t w = write_.load(std::memory_order_relaxed);
    PushResult result = PushResult::stored;
    if (w - cached_read_ >= capacity_) {
      cached_read_ = read_.load(std::memory_order_acquire) & ~kClaim;
      if (w - cached_read_ >= capacity_) {
        const Room room = policy_ == OverrunPolicy::drop_newest ? Room::none : evict_oldest(w);
        if (room == Room::none) {
          bump(dropped_newest_);
          return PushResult::dropped;
        }
        if (room == Room::evicted) result = PushResult::stored_evicted_oldest;
      }
    }
    ::new (static_cast<void*>(slots_ + (w & mask_))) T(std::forward<Args>(args)...);
    write_.store(w + 1, std::memory_order_release);
    bump(pushed_);
    return result;
  }
  PushResult push(const T& v) noexcept(std::is_nothrow_copy_constructible_v<T>) { return emplace(v); }
  PushResult push(T&& v) noexcept(std::is_nothrow_move_constructible_v<T>) { return emplace(std::move(v)); }

  // ---- consumer side ----
  // Moves up to out.size() of the oldest elements into out; returns how many.
  std::size_t pop_n(std::span<T> out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    std::size_t i = 0;
    return consume_n(out.size(), [&](T& v) { out[i++] = std::move(v); });
  }
  [[nodiscard]] bool try_pop(T& out) noexcept(std::is_nothrow_move_assignable_v<T>) {
    return pop_n(std::span<T>(&out, 1)) == 1;
  }
  // Zero-copy form: calls f(T&) on up to `max` of the oldest elements in place (in order), then
  // destroys them; returns how many. For large records (e.g. analysis results). f must not throw
  // and must not touch the ring.
  template <class F>
  std::size_t consume_n(std::size_t max, F&& f) noexcept {
    if (max == 0) return 0;
    // Acquire (here and on a failed claim): r may come from the producer's eviction, r → r+1,
    // which it made after publishing write_ ≥ r + capacity − 1. Reading that eviction with acquire
    // makes the write_ load below see at least that much; a relaxed read (what ARM may reorder)
    // could pair a new r with an older write_ and compute n = write_ − r < 0.
    std::uint64_t r = read_.load(std::memory_order_acquire);
    for (;;) {
      if (r >= cached_write_) {  // >=: evictions may have moved r past a stale cached_write_
        cached_write_ = write_.load(std::memory_order_acquire);
        if (r >= cached_write_) return 0;  // never trust r ≤ write_ without the ordering above
      }
      if (policy_ == OverrunPolicy::drop_newest) break;
      // Claim [r, ...): the producer cannot evict while the claim bit is set.
      if (read_.compare_exchange_weak(r, r | kClaim, std::memory_order_acquire, std::memory_order_acquire)) break;
      // r now holds the producer's eviction result; retry against it.
    }
    const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(cached_write_ - r, max));
    for (std::size_t i = 0; i < n; ++i) {
      T& slot = slots_[(r + i) & mask_];
      f(slot);
      slot.~T();
    }
    read_.store(r + n, std::memory_order_release);
    popped_.store(popped_.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
    return n;
  }

  // ---- any thread ----
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] OverrunPolicy policy() const noexcept { return policy_; }
  // Approximate when called while the other side runs.
  [[nodiscard]] std::size_t size_approx() const noexcept {
    const std::uint64_t r = read_.load(std::memory_order_acquire) & ~kClaim;
    const std::uint64_t w = write_.load(std::memory_order_acquire);
    return w > r ? static_cast<std::size_t>(w - r) : 0;
  }
  [[nodiscard]] RingStats stats() const noexcept {
    return {pushed_.load(std::memory_order_relaxed), popped_.load(std::memory_order_relaxed),
            dropped_newest_.load(std::memory_order_relaxed), dropped_oldest_.load(std::memory_order_relaxed)};
  }

 private:
  static constexpr std::uint64_t kClaim = std::uint64_t{1} << 63;
  static constexpr std::size_t kCacheLine = 64;

  // Single-writer counter: a plain load + store is enough and avoids a locked RMW.
  static void bump(Atomic<std::uint64_t>& c) noexcept {
    c.store(c.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }

  // What evict_oldest found: the slot for write index w is free because the oldest element was
  // evicted, or because the consumer popped meanwhile (nothing lost), or it is not free (the
  // consumer holds a claim on it).
  enum class Room : std::uint8_t { evicted, popped_meanwhile, none };

  // Ring is full at write index w: try to take the oldest slot (index w − capacity) from the
  // consumer.
  Room evict_oldest(std::uint64_t w) noexcept {
    std::uint64_t r = read_.load(std::memory_order_acquire);
    if (r & kClaim) return Room::none;  // consumer is popping the slot we need: do not wait
    if (w - r < capacity_) {
      cached_read_ = r;
      return Room::popped_meanwhile;
    }
    if (!read_.compare_exchange_strong(r, r + 1, std::memory_order_acq_rel, std::memory_order_acquire)) {
      if (r & kClaim) return Room::none;
      cached_read_ = r;
      return w - r < capacity_ ? Room::popped_meanwhile : Room::none;
    }
    slots_[r & mask_].~T();
    cached_read_ = r + 1;
    bump(dropped_oldest_);
    return Room::evicted;
  }

  // Read-mostly configuration.
  alignas(kCacheLine) T* slots_ = nullptr;
  std::size_t capacity_ = 0;
  std::uint64_t mask_ = 0;
  OverrunPolicy policy_;
  // Producer line.
  alignas(kCacheLine) Atomic<std::uint64_t> write_{0};
  std::uint64_t cached_read_ = 0;
  Atomic<std::uint64_t> pushed_{0};
  Atomic<std::uint64_t> dropped_newest_{0};
  Atomic<std::uint64_t> dropped_oldest_{0};
  // Consumer line.
  alignas(kCacheLine) Atomic<std::uint64_t> read_{0};
  std::uint64_t cached_write_ = 0;
  Atomic<std::uint64_t> popped_{0};
};

template <class T>
using SpscRing = BasicSpscRing<T>;

}  // namespace torsion::io
