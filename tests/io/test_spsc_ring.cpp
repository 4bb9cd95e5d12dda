// SPDX-License-Identifier: Apache-2.0
// SPSC ring, single-threaded: element lifetimes, order, both overrun policies with exact counts.
#include "io/spsc_ring.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "io/sample.hpp"
#include "lifetime_tracker.hpp"

using namespace torsion::io;
using torsion::test::Tracked;

namespace {

class Ring : public ::testing::TestWithParam<OverrunPolicy> {
 protected:
  void SetUp() override { Tracked::reset(); }
  void TearDown() override {
    EXPECT_EQ(Tracked::alive(), 0) << "leaked elements";
    EXPECT_EQ(Tracked::bad_destroy.load(), 0) << "double destruction";
    EXPECT_EQ(Tracked::bad_use.load(), 0) << "use after destruction";
  }
};

}  // namespace

TEST(RingBasics, RefusesCapacitiesThatAreNotPowersOfTwo) {
  EXPECT_THROW(SpscRing<int>(0, OverrunPolicy::drop_newest), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1, OverrunPolicy::drop_newest), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(1000, OverrunPolicy::drop_newest), std::invalid_argument);
  EXPECT_NO_THROW(SpscRing<int>(1024, OverrunPolicy::drop_newest));
  RingConfig cfg;
  cfg.capacity = 8;
  SpscRing<Sample> r(cfg);
  EXPECT_EQ(r.capacity(), 8u);
  EXPECT_EQ(r.policy(), OverrunPolicy::drop_oldest);
}

TEST_P(Ring, KeepsFifoOrderAndConstructsEachElementOnce) {
  SpscRing<Tracked> r(16, GetParam());
  Tracked out;
  for (std::uint64_t round = 0; round < 50; ++round) {
    for (std::uint64_t i = 0; i < 10; ++i) EXPECT_EQ(r.emplace(round * 10 + i), PushResult::stored);
    EXPECT_EQ(r.size_approx(), 10u);
    for (std::uint64_t i = 0; i < 10; ++i) {
      ASSERT_TRUE(r.try_pop(out));
      EXPECT_EQ(out.value, round * 10 + i);
    }
    EXPECT_FALSE(r.try_pop(out));
  }
  const RingStats s = r.stats();
  EXPECT_EQ(s.pushed, 500u);
  EXPECT_EQ(s.popped, 500u);
  EXPECT_EQ(s.dropped_newest + s.dropped_oldest, 0u);
  EXPECT_EQ(Tracked::alive(), 1);  // only `out`
}

TEST_P(Ring, DestructorDestroysWhatIsLeft) {
  {
    SpscRing<Tracked> r(8, GetParam());
    for (std::uint64_t i = 0; i < 5; ++i) (void)r.emplace(i);
    Tracked out;
    ASSERT_TRUE(r.try_pop(out));
    EXPECT_EQ(Tracked::alive(), 5);  // 4 in the ring + out
  }
  EXPECT_EQ(Tracked::alive(), 0);
}

TEST_P(Ring, PopNMovesABatchAcrossTheWrap) {
  SpscRing<Tracked> r(8, GetParam());
  std::vector<Tracked> out(8);
  std::uint64_t next_in = 0, next_out = 0;
  for (int round = 0; round < 20; ++round) {
    for (int i = 0; i < 6; ++i) (void)r.emplace(next_in++);
    const std::size_t n = r.pop_n(out);
    ASSERT_EQ(n, 6u);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(out[i].value, next_out++);
  }
  EXPECT_EQ(r.pop_n(out), 0u);
}

TEST_P(Ring, OverrunDropsExactlyTheExcessByPolicy) {
  SpscRing<Tracked> r(16, GetParam());
  for (std::uint64_t i = 0; i < 16 + 5; ++i) {
    const PushResult res = r.emplace(i);
    if (i < 16) EXPECT_EQ(res, PushResult::stored);
    else if (GetParam() == OverrunPolicy::drop_newest) EXPECT_EQ(res, PushResult::dropped);
    else EXPECT_EQ(res, PushResult::stored_evicted_oldest);
  }
  const RingStats s = r.stats();
  EXPECT_EQ(Tracked::alive(), 16);
  std::vector<std::uint64_t> got;
  Tracked out;
  while (r.try_pop(out)) got.push_back(out.value);
  ASSERT_EQ(got.size(), 16u);
  if (GetParam() == OverrunPolicy::drop_newest) {
    EXPECT_EQ(s.dropped_newest, 5u);
    EXPECT_EQ(s.dropped_oldest, 0u);
    EXPECT_EQ(s.pushed, 16u);
    for (std::uint64_t i = 0; i < 16; ++i) EXPECT_EQ(got[i], i);  // the oldest kept
  } else {
    EXPECT_EQ(s.dropped_oldest, 5u);
    EXPECT_EQ(s.dropped_newest, 0u);
    EXPECT_EQ(s.pushed, 21u);
    for (std::uint64_t i = 0; i < 16; ++i) EXPECT_EQ(got[i], i + 5);  // the freshest kept
  }
  const RingStats e = r.stats();
  EXPECT_EQ(e.pushed, e.popped + e.dropped_oldest);
}

TEST_P(Ring, RepeatedOverrunsStayConsistent) {
  SpscRing<Tracked> r(4, GetParam());
  std::uint64_t pushed = 0;
  Tracked out;
  std::uint64_t last = 0;
  bool have_last = false;
  for (int round = 0; round < 100; ++round) {
    for (int i = 0; i < 7; ++i) (void)r.emplace(pushed++);
    for (int i = 0; i < 3 && r.try_pop(out); ++i) {
      if (have_last) {
        EXPECT_GT(out.value, last);
      }
      last = out.value;
      have_last = true;
    }
  }
  while (r.try_pop(out)) {
    EXPECT_GT(out.value, last);
    last = out.value;
  }
  const RingStats s = r.stats();
  EXPECT_EQ(s.pushed + s.dropped_newest, pushed);
  EXPECT_EQ(s.pushed, s.popped + s.dropped_oldest);
  EXPECT_EQ(s.popped, 301u);  // 3 per round + the 1 left at the end
  // Round 1 overfills by 3, every later round by 4 (1 left + 7 pushed into 4 slots).
  EXPECT_EQ(s.dropped_newest + s.dropped_oldest, 3u + 99u * 4u);
}

TEST_P(Ring, ConsumeNWorksInPlaceWithoutCopies) {
  SpscRing<Tracked> r(8, GetParam());
  for (std::uint64_t i = 0; i < 6; ++i) (void)r.emplace(i);
  const std::int64_t constructed = Tracked::constructed.load();
  std::vector<std::uint64_t> seen;
  EXPECT_EQ(r.consume_n(4, [&](Tracked& t) { seen.push_back(t.value); }), 4u);
  EXPECT_EQ(Tracked::constructed.load(), constructed);  // no copy, no move
  EXPECT_EQ(seen, (std::vector<std::uint64_t>{0, 1, 2, 3}));
  EXPECT_EQ(Tracked::alive(), 2);
  EXPECT_EQ(r.consume_n(10, [&](Tracked& t) { seen.push_back(t.value); }), 2u);
  EXPECT_EQ(r.consume_n(10, [&](Tracked&) {}), 0u);
  EXPECT_EQ(r.stats().popped, 6u);
}

INSTANTIATE_TEST_SUITE_P(Policies, Ring, ::testing::Values(OverrunPolicy::drop_newest, OverrunPolicy::drop_oldest),
                         [](const auto& param_info) { return std::string(to_string(param_info.param)); });

TEST(RingConfigParse, ReadsAndValidates) {
  auto parse = [](const char* text, RingConfig& cfg) {
    const auto j = nlohmann::json::parse(text);
    torsion::config::Problems p;
    torsion::config::ObjectReader r(j, "/ring", p);
    parse_ring_config(r, cfg);
    return p;
  };
  RingConfig cfg;
  EXPECT_TRUE(parse(R"({"capacity": 1024, "overrun": "drop_newest"})", cfg).empty());
  EXPECT_EQ(cfg.capacity, 1024u);
  EXPECT_EQ(cfg.overrun, OverrunPolicy::drop_newest);
  const auto p = parse(R"({"capacity": 1000, "overrun": "block", "x": 1})", cfg);
  ASSERT_EQ(p.size(), 3u) << p.format("t");
  EXPECT_EQ(p.list()[0].pointer, "/ring/capacity");
  EXPECT_EQ(p.list()[1].pointer, "/ring/overrun");
  EXPECT_EQ(p.list()[2].pointer, "/ring/x");
}
