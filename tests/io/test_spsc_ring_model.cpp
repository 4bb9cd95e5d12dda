// SPDX-License-Identifier: Apache-2.0
// Issue 13, item 7: every interleaving of a small producer/consumer pair on the SPSC ring, on a
// weak memory model (weak_memory_model.hpp), so that the ordering bug an ARM core could hit is
// found here on x86. The bug: the consumer read the index the producer's eviction had moved with
// a relaxed load, paired it with an older write index, computed n = write − read < 0 and read
// slots that were never constructed. The exploration is exhaustive within the preemption bound.
#include "io/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <exception>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "weak_memory_model.hpp"

using namespace torsion::io;
using torsion::test::wmm::Model;
using torsion::test::wmm::ModelAtomic;

namespace {

// An element that knows whether it is alive: constructed and not yet destroyed. The checker runs
// one thread at a time, so a plain set is enough.
struct Cell {
  static inline std::set<const Cell*> live;
  static inline int bad_use = 0;
  std::uint64_t value = 0;

  Cell() { live.insert(this); }
  explicit Cell(std::uint64_t v) : value(v) { live.insert(this); }
  Cell(const Cell& o) : value(o.value) {
    check(o);
    live.insert(this);
  }
  Cell& operator=(const Cell& o) {
    check(o);
    check(*this);
    value = o.value;
    return *this;
  }
  ~Cell() {
    if (live.erase(this) == 0) ++bad_use;
  }
  static void check(const Cell& c) {
    if (live.count(&c) == 0) ++bad_use;
  }
};

using ModelRing = BasicSpscRing<Cell, ModelAtomic>;

// Thread switches per execution beyond the free ones. 2 covers every bug seen in review (a
// relaxed index pairing with a stale one needs one switch to the producer and one back) in ~10 s.
constexpr int kPreemptionBound = 2;

struct Scenario {
  OverrunPolicy policy = OverrunPolicy::drop_oldest;
  std::uint64_t pushes = 4;
  int pops = 3;
  std::size_t batch = 3;  // more than the capacity: a bad n reads slots that are not alive
};

std::string check_run(const Scenario& sc, ModelRing& ring, const std::vector<std::uint64_t>& got,
                      std::uint64_t evicted_reports) {
  std::vector<Cell> drain(sc.batch);
  std::vector<std::uint64_t> all = got;
  for (std::uint64_t k = 0; k <= sc.pushes; ++k) {  // bounded: a corrupt ring must not loop
    const std::size_t n = ring.pop_n(drain);
    for (std::size_t i = 0; i < n; ++i) all.push_back(drain[i].value);
    if (n == 0) break;
  }
  const RingStats st = ring.stats();
  if (Cell::bad_use != 0) return "a slot was read or destroyed while not alive";
  for (std::size_t i = 1; i < all.size(); ++i)
    if (all[i] <= all[i - 1]) return "values out of order";
  if (!all.empty() && (all.front() < 1 || all.back() > sc.pushes)) return "a value that was never pushed";
  if (st.popped != all.size()) return "popped " + std::to_string(st.popped) + ", received " + std::to_string(all.size());
  if (st.pushed + st.dropped_newest != sc.pushes) return "pushes not accounted for";
  if (st.pushed != st.popped + st.dropped_oldest) return "pushed != popped + dropped_oldest at rest";
  if (evicted_reports != st.dropped_oldest)
    return std::to_string(evicted_reports) + " pushes reported an eviction, " + std::to_string(st.dropped_oldest) +
           " evictions counted";
  return {};
}

std::uint64_t explore_ring(const Scenario& sc, int preemption_bound) {
  Model model;
  return model.explore(preemption_bound, [&](Model& m) -> std::string {
    Cell::bad_use = 0;
    std::string problem;
    {
      auto owner = std::make_unique<ModelRing>(2, sc.policy);
      ModelRing& ring = *owner;
      std::vector<std::uint64_t> got;
      std::uint64_t evicted_reports = 0;
      m.run(
          [&] {
            for (std::uint64_t v = 1; v <= sc.pushes; ++v)
              if (ring.emplace(v) == PushResult::stored_evicted_oldest) ++evicted_reports;
          },
          [&] {
            std::vector<Cell> out(sc.batch);
            for (int p = 0; p < sc.pops; ++p) {
              const std::size_t n = ring.pop_n(out);
              for (std::size_t i = 0; i < n && i < out.size(); ++i) got.push_back(out[i].value);
            }
          });
      problem = check_run(sc, ring, got, evicted_reports);
      // A corrupt ring (read index past the write index) would loop for ever in its destructor.
      if (!problem.empty()) (void)owner.release();
    }
    if (problem.empty() && !Cell::live.empty()) problem = "elements leaked or destroyed twice";
    Cell::live.clear();
    return problem;
  });
}

}  // namespace

// The checker itself finds a textbook weak-memory bug (message passing through a relaxed flag)
// and accepts the release/acquire version: it can fail, and does not cry wolf.
TEST(RingModel, CheckerFindsARelaxedMessagePassingBug) {
  for (const bool release : {false, true}) {
    Model model;
    auto execution = [&](Model& m) -> std::string {
      ModelAtomic<std::uint64_t> data(0), flag(0);
      std::uint64_t seen = 1;
      m.run(
          [&] {
            data.store(1, std::memory_order_relaxed);
            flag.store(1, release ? std::memory_order_release : std::memory_order_relaxed);
          },
          [&] {
            if (flag.load(std::memory_order_acquire) == 1) seen = data.load(std::memory_order_relaxed);
          });
      return seen == 1 ? "" : "flag seen, data not";
    };
    if (release)
      EXPECT_GT(model.explore(2, execution), 1u);
    else
      EXPECT_THROW(model.explore(2, execution), std::runtime_error);
  }
}

TEST(RingModel, Issue13DropOldestEveryInterleavingIsSafe) {
  Scenario sc;
  std::uint64_t executions = 0;
  try {
    executions = explore_ring(sc, kPreemptionBound);
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  RecordProperty("executions", std::to_string(executions));
  EXPECT_GT(executions, 1000u);  // the exploration really branched
}

TEST(RingModel, Issue13DropNewestEveryInterleavingIsSafe) {
  Scenario sc;
  sc.policy = OverrunPolicy::drop_newest;
  std::uint64_t executions = 0;
  try {
    executions = explore_ring(sc, kPreemptionBound);
  } catch (const std::exception& e) {
    FAIL() << e.what();
  }
  RecordProperty("executions", std::to_string(executions));
  EXPECT_GT(executions, 100u);
}
