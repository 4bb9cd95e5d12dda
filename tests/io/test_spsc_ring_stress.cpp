// SPDX-License-Identifier: Apache-2.0
// Two-thread stress of the SPSC ring (label "tsan": run under TORSION_SANITIZE=thread).
// The producer pushes a strictly increasing sequence; the consumer must see a strictly increasing
// subsequence, and every missing value must be accounted for by a drop counter.
#include "io/spsc_ring.hpp"

#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "io/sample.hpp"
#include "lifetime_tracker.hpp"

using namespace torsion::io;
using torsion::test::Tracked;

namespace {

struct Outcome {
  std::uint64_t received = 0;
  std::uint64_t order_errors = 0;
  std::uint64_t evicted_reports = 0;  // pushes that returned stored_evicted_oldest
  RingStats stats;
};

template <class T, class Make, class ValueOf>
Outcome stress(std::size_t capacity, OverrunPolicy policy, std::uint64_t n, bool slow_consumer, Make make,
               ValueOf value_of) {
  SpscRing<T> ring(capacity, policy);
  std::atomic<bool> done{false};
  Outcome o;
  std::thread consumer([&] {
    std::vector<T> batch(37);
    std::uint64_t last = 0;
    bool have_last = false;
    std::uint64_t spins = 0;
    for (;;) {
      const bool finished = done.load(std::memory_order_acquire);
      const std::size_t got = ring.pop_n(batch);
      for (std::size_t i = 0; i < got; ++i) {
        const std::uint64_t v = value_of(batch[i]);
        if (have_last && v <= last) ++o.order_errors;
        last = v;
        have_last = true;
      }
      o.received += got;
      if (got == 0 && finished) break;
      // Yield when idle: the machine may have fewer free cores than threads.
      if (got == 0 || (slow_consumer && (++spins % 8) == 0)) std::this_thread::yield();
    }
  });
  for (std::uint64_t i = 1; i <= n; ++i) {
    if (policy == OverrunPolicy::drop_newest && !slow_consumer) {
      // Back-pressure variant: retry until stored, so nothing should be lost.
      while (ring.emplace(make(i)) == PushResult::dropped) std::this_thread::yield();
    } else {
      if (ring.emplace(make(i)) == PushResult::stored_evicted_oldest) ++o.evicted_reports;
    }
  }
  done.store(true, std::memory_order_release);
  consumer.join();
  o.stats = ring.stats();
  return o;
}

Sample make_sample(std::uint64_t i) {
  Sample s;
  s.index = i;
  s.value = static_cast<double>(i);
  return s;
}

}  // namespace

TEST(RingStress, LosslessWithBackPressure) {
  const std::uint64_t n = 1'000'000;
  const Outcome o = stress<Sample>(1024, OverrunPolicy::drop_newest, n, false, make_sample,
                                   [](const Sample& s) { return s.index; });
  EXPECT_EQ(o.order_errors, 0u);
  EXPECT_EQ(o.received, n);
  EXPECT_EQ(o.stats.pushed, n);
  EXPECT_EQ(o.stats.popped, n);
}

TEST(RingStress, DropNewestAccountsForEveryLoss) {
  const std::uint64_t n = 2'000'000;
  const Outcome o = stress<Sample>(256, OverrunPolicy::drop_newest, n, true, make_sample,
                                   [](const Sample& s) { return s.index; });
  EXPECT_EQ(o.order_errors, 0u);
  EXPECT_EQ(o.received, o.stats.popped);
  EXPECT_EQ(o.stats.pushed + o.stats.dropped_newest, n);
  EXPECT_EQ(o.stats.dropped_oldest, 0u);
  EXPECT_EQ(o.stats.pushed, o.stats.popped);
}

TEST(RingStress, DropOldestAccountsForEveryLoss) {
  const std::uint64_t n = 2'000'000;
  const Outcome o = stress<Sample>(64, OverrunPolicy::drop_oldest, n, true, make_sample,
                                   [](const Sample& s) { return s.index; });
  EXPECT_EQ(o.order_errors, 0u);
  EXPECT_EQ(o.received, o.stats.popped);
  EXPECT_EQ(o.stats.pushed + o.stats.dropped_newest, n);
  EXPECT_EQ(o.stats.pushed, o.stats.popped + o.stats.dropped_oldest);
  EXPECT_GT(o.stats.dropped_oldest, 0u);  // the slow consumer really was overrun
  EXPECT_EQ(o.evicted_reports, o.stats.dropped_oldest);  // issue 13: no eviction reported that did not happen
}

TEST(RingStress, LifetimesSurviveConcurrentEviction) {
  Tracked::reset();
  {
    const std::uint64_t n = 500'000;
    const Outcome o = stress<Tracked>(32, OverrunPolicy::drop_oldest, n, true,
                                      [](std::uint64_t i) { return Tracked(i); },
                                      [](const Tracked& t) { return t.value; });
    EXPECT_EQ(o.order_errors, 0u);
    EXPECT_EQ(o.stats.pushed + o.stats.dropped_newest, n);
    EXPECT_EQ(o.stats.pushed, o.stats.popped + o.stats.dropped_oldest);
    EXPECT_EQ(o.evicted_reports, o.stats.dropped_oldest);
  }
  EXPECT_EQ(Tracked::alive(), 0);
  EXPECT_EQ(Tracked::bad_destroy.load(), 0);
  EXPECT_EQ(Tracked::bad_use.load(), 0);
}
