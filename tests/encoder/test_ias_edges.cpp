// SPDX-License-Identifier: Apache-2.0
// Missing, extra and outlying edges are flagged (never interpolated), the angle index stays aligned.
#include "encoder/ias_from_ticks.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

using namespace torsion::encoder;

namespace {

// Tick counts of a steady carrier with a little quantisation/line-error jitter (±0.5 %).
std::vector<std::uint32_t> steady_counts(std::size_t n, std::uint32_t mean = 3650, unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> jitter(-18, 18);
  std::vector<std::uint32_t> v(n);
  for (auto& c : v) c = static_cast<std::uint32_t>(static_cast<int>(mean) + jitter(rng));
  return v;
}

struct Run {
  std::vector<IasSample> out;
  IasStats stats;
};

Run feed(const std::vector<std::uint32_t>& counts, EncoderConfig cfg = {}) {
  IasFromTicks ias(cfg);
  Run r;
  for (std::uint32_t c : counts) r.out.push_back(ias.push_ticks(c));
  r.stats = ias.stats();
  return r;
}

}  // namespace

TEST(IasEdges, CleanStreamHasNoFlagsAfterWarmup) {
  const auto r = feed(steady_counts(1000));
  for (std::size_t i = 0; i < r.out.size(); ++i) {
    EXPECT_EQ(r.out[i].flags & ~kIasWarmup, 0u) << i;
    EXPECT_EQ(r.out[i].angle_index, i + 1);
    EXPECT_EQ((r.out[i].flags & kIasWarmup) != 0, i < 5);  // median_length 9: 5 warm-up samples
  }
}

TEST(IasEdges, MissingEdgeIsFlaggedAndTheAngleIndexSkipsTheLostLine) {
  auto counts = steady_counts(400);
  const auto clean = feed(counts);
  // Edge after sample 200 missed: counts 200 and 201 arrive as one.
  std::vector<std::uint32_t> bad(counts.begin(), counts.begin() + 200);
  bad.push_back(counts[200] + counts[201]);
  bad.insert(bad.end(), counts.begin() + 202, counts.end());
  const auto r = feed(bad);
  const IasSample& m = r.out[200];
  EXPECT_TRUE(m.flags & kIasMissingEdge);
  EXPECT_EQ(m.ticks, counts[200] + counts[201]);
  // Never interpolated: the sample carries its own eq. 40 value (half the true speed).
  EXPECT_DOUBLE_EQ(m.speed_rad_s, 2 * std::numbers::pi * 80e6 / (5000.0 * m.ticks));
  EXPECT_EQ(m.angle_index, clean.out[201].angle_index);
  for (std::size_t i = 201; i < r.out.size(); ++i) {
    EXPECT_EQ(r.out[i].angle_index, clean.out[i + 1].angle_index);
    EXPECT_EQ(r.out[i].flags & kIasBadMask, 0u);
  }
  EXPECT_EQ(r.stats.missing_edges, 1u);

  // Three edges missing in a row: k = 4.
  std::vector<std::uint32_t> bad3(counts.begin(), counts.begin() + 100);
  bad3.push_back(counts[100] + counts[101] + counts[102] + counts[103]);
  const auto r3 = feed(bad3);
  EXPECT_TRUE(r3.out[100].flags & kIasMissingEdge);
  EXPECT_EQ(r3.out[100].angle_index, clean.out[103].angle_index);
  EXPECT_EQ(r3.stats.missing_edges, 3u);
}

TEST(IasEdges, ExtraEdgeFragmentsAreFlaggedAndAdvanceByOneLine) {
  auto counts = steady_counts(400);
  const auto clean = feed(counts);
  std::vector<std::uint32_t> bad(counts.begin(), counts.begin() + 150);
  const std::uint32_t first = counts[150] * 45 / 100;
  bad.push_back(first);
  bad.push_back(counts[150] - first);
  bad.insert(bad.end(), counts.begin() + 151, counts.end());
  const auto r = feed(bad);
  EXPECT_TRUE(r.out[150].flags & kIasExtraEdge);
  EXPECT_TRUE(r.out[151].flags & kIasExtraEdge);
  EXPECT_EQ(r.out[151].angle_index, clean.out[150].angle_index);
  for (std::size_t i = 152; i < r.out.size(); ++i) {
    EXPECT_EQ(r.out[i].angle_index, clean.out[i - 1].angle_index);
    EXPECT_EQ(r.out[i].flags & kIasBadMask, 0u);
  }
  EXPECT_EQ(r.stats.extra_edges, 2u);
}

TEST(IasEdges, OutliersZeroCountsAndWrapAroundAreHandled) {
  auto counts = steady_counts(100);
  counts[50] = counts[50] * 135 / 100;  // 35 % long, not a multiple
  counts[70] = 0;
  const auto r = feed(counts);
  EXPECT_TRUE(r.out[50].flags & kIasOutlier);
  EXPECT_EQ(r.out[50].angle_index, r.out[49].angle_index + 1);
  EXPECT_TRUE(r.out[70].flags & kIasZeroTicks);
  EXPECT_EQ(r.out[70].speed_rad_s, 0.0);
  EXPECT_EQ(r.stats.outliers, 1u);
  EXPECT_EQ(r.stats.zero_ticks, 1u);
}

TEST(IasEdges, GenuineSpeedStepIsRelearnedAfterOneMedianLength) {
  auto counts = steady_counts(100, 3650);
  const auto slower = steady_counts(100, 4930, 2);  // 35 % longer counts: beyond tolerance, not ×2
  counts.insert(counts.end(), slower.begin(), slower.end());
  const auto r = feed(counts);
  std::size_t flagged = 0;
  for (std::size_t i = 100; i < 200; ++i)
    if (r.out[i].flags & kIasBadMask) ++flagged;
  EXPECT_EQ(flagged, 9u);  // the first median_length counts after the step
  EXPECT_TRUE(r.out[108].flags & kIasRelearned);
  EXPECT_EQ(r.stats.relearns, 1u);
  for (std::size_t i = 109; i < 200; ++i) EXPECT_EQ(r.out[i].flags & kIasBadMask, 0u) << i;
}

TEST(IasEdges, MarkGapAdvancesAngleAndTimeAndFlagsTheNextSample) {
  EncoderConfig cfg;
  IasFromTicks ias(cfg);
  for (std::uint32_t c : steady_counts(20)) (void)ias.push_ticks(c);
  const IasSample before = ias.push_ticks(3650);
  ias.mark_gap(100, 100 * 3650);
  const IasSample after = ias.push_ticks(3650);
  EXPECT_EQ(after.angle_index, before.angle_index + 101);
  EXPECT_NEAR(after.t_s - before.t_s, 101 * 3650 / 80e6, 1e-12);
  EXPECT_TRUE(after.flags & kIasGapBefore);
  EXPECT_EQ(after.flags & kIasBadMask, 0u);  // the count itself is fine
  EXPECT_EQ(ias.stats().gaps, 1u);
}

// Latched form across a loss: the difference spanning lost+1 lines is time only, counted once.
// The gap lasts longer than the 32-bit counter period in the last case: the caller's elapsed
// ticks over the lost lines resolve the wrap-around the latch difference alone cannot.
TEST(IasEdges, LatchAfterGapAdvancesTheAngleOnceAndKeepsTheTime) {
  for (const std::uint64_t lost : {1ull, 7ull, 100ull, 2'000'000ull}) {
    for (const bool elapsed_known : {false, true}) {
      if (lost == 2'000'000ull && !elapsed_known) continue;  // 7.3e9 ticks: beyond one counter period
      IasFromTicks ias(EncoderConfig{});
      std::uint32_t latch = 0xFFFF0000u;  // wraps during the run
      IasSample s;
      ASSERT_FALSE(ias.push_latch(latch, s));
      IasSample before;
      for (std::uint32_t c : steady_counts(30)) {
        latch += c;
        ASSERT_TRUE(ias.push_latch(latch, before));
      }
      const std::uint64_t span = (lost + 1) * 3650;  // the lost lines and the one closing the gap
      latch += static_cast<std::uint32_t>(span);
      ias.mark_gap(lost, elapsed_known ? lost * 3650 : 0);
      EXPECT_FALSE(ias.push_latch(latch, s)) << lost;  // no eq. 40 sample spans several lines
      latch += 3650;
      IasSample after;
      ASSERT_TRUE(ias.push_latch(latch, after));
      EXPECT_EQ(after.angle_index, before.angle_index + lost + 2) << lost;
      EXPECT_NEAR(after.t_s - before.t_s, static_cast<double>(span + 3650) / 80e6, 1e-9) << lost;
      EXPECT_TRUE(after.flags & kIasGapBefore);
      EXPECT_EQ(after.flags & kIasBadMask, 0u) << lost;
      EXPECT_NEAR(after.speed_rad_s, 2 * std::numbers::pi * 80e6 / (5000.0 * 3650), 1e-9);
      EXPECT_EQ(ias.stats().missing_edges, 0u);
      EXPECT_EQ(ias.stats().outliers, 0u);
    }
  }
}

TEST(IasEdges, RestartLatchDropsTheReference) {
  IasFromTicks ias(EncoderConfig{});
  IasSample s;
  std::uint32_t latch = 1000;
  ASSERT_FALSE(ias.push_latch(latch, s));
  for (std::uint32_t c : steady_counts(20)) ASSERT_TRUE(ias.push_latch(latch += c, s));
  const IasSample before = s;
  ias.restart_latch();
  EXPECT_FALSE(ias.push_latch(latch - 50 * 3650, s));  // a stale latch: only the new reference
  ASSERT_TRUE(ias.push_latch(latch - 49 * 3650, s));
  EXPECT_EQ(s.ticks, 3650u);
  EXPECT_EQ(s.angle_index, before.angle_index + 1);
  EXPECT_NEAR(s.t_s - before.t_s, 3650 / 80e6, 1e-12);
}

TEST(IasEdges, BatchFormMatchesSingleCalls) {
  const auto counts = steady_counts(300);
  const auto single = feed(counts);
  IasFromTicks ias(EncoderConfig{});
  std::vector<IasSample> out(counts.size());
  ASSERT_EQ(ias.push_ticks(counts, out), counts.size());
  for (std::size_t i = 0; i < counts.size(); ++i) {
    EXPECT_EQ(out[i].speed_rad_s, single.out[i].speed_rad_s);
    EXPECT_EQ(out[i].flags, single.out[i].flags);
  }
}
