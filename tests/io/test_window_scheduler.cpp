// SPDX-License-Identifier: Apache-2.0
#include "io/window_scheduler.hpp"

#include <vector>

#include <gtest/gtest.h>

using namespace torsion::io;

namespace {

Sample at(std::uint64_t index, std::uint32_t flags = 0) {
  Sample s;
  s.index = index;
  s.timestamp_ns = static_cast<std::int64_t>(index) * 1000;
  s.value = static_cast<double>(index);
  s.flags = flags;
  return s;
}

struct Emitted {
  std::vector<float> first_values;  // first value of each window
  std::vector<WindowInfo> info;
  std::vector<std::size_t> sizes;
};

Emitted run(WindowScheduler& ws, const std::vector<Sample>& in) {
  Emitted e;
  ws.push_all(in, [&](const Window& w) {
    e.first_values.push_back(w.values.front());
    e.info.push_back(w.info);
    e.sizes.push_back(w.values.size());
    // Contents are the consecutive samples of the window.
    if (w.info.flags == 0) {
      for (std::size_t i = 1; i < w.values.size(); ++i) EXPECT_EQ(w.values[i], w.values[i - 1] + 1.0f);
    }
  });
  return e;
}

std::vector<Sample> stream(std::uint64_t from, std::uint64_t to) {
  std::vector<Sample> v;
  for (std::uint64_t i = from; i < to; ++i) v.push_back(at(i));
  return v;
}

// Samples 0..599 with 230..239 lost.
std::vector<Sample> stream_losing_230_to_239() {
  auto in = stream(0, 230);
  const auto tail = stream(240, 600);
  in.insert(in.end(), tail.begin(), tail.end());
  return in;
}

// The first index of every window emitted.
std::vector<std::uint64_t> starts_of(const Emitted& e) {
  std::vector<std::uint64_t> starts;
  for (const auto& i : e.info) starts.push_back(i.first_index);
  return starts;
}

}  // namespace

TEST(WindowScheduler, SamplesWithHop) {
  WindowConfig cfg{100, 40, WindowUnit::samples, GapPolicy::skip};
  WindowScheduler ws(cfg);
  const auto e = run(ws, stream(0, 1000));
  // Windows start at 0, 40, 80, … while start + 100 <= 1000.
  ASSERT_EQ(e.info.size(), (1000 - 100) / 40 + 1);
  for (std::size_t k = 0; k < e.info.size(); ++k) {
    EXPECT_EQ(e.first_values[k], static_cast<float>(k * 40));
    EXPECT_EQ(e.info[k].first_index, k * 40);
    EXPECT_EQ(e.info[k].last_index, k * 40 + 99);
    EXPECT_EQ(e.info[k].sequence, k);
    EXPECT_EQ(e.info[k].first_timestamp_ns, static_cast<std::int64_t>(k * 40 * 1000));
    EXPECT_EQ(e.sizes[k], 100u);
    EXPECT_EQ(e.info[k].flags, 0u);
  }
  EXPECT_EQ(ws.stats().windows_emitted, e.info.size());
}

TEST(WindowScheduler, NonOverlappingAndByRevolutions) {
  WindowConfig cfg{2.5, 1.25, WindowUnit::revolutions, GapPolicy::skip};
  WindowScheduler ws(cfg, 5000.0);  // angle-domain IAS: R samples per revolution
  EXPECT_EQ(ws.length_samples(), 12500u);
  EXPECT_EQ(ws.hop_samples(), 6250u);
  const auto e = run(ws, stream(0, 50000));
  ASSERT_EQ(e.info.size(), (50000 - 12500) / 6250 + 1);
  EXPECT_DOUBLE_EQ(e.info[0].revolutions, 2.5);
  EXPECT_EQ(e.info[3].first_index, 3u * 6250u);

  WindowScheduler tumbling({64, 64, WindowUnit::samples, GapPolicy::skip});
  EXPECT_EQ(run(tumbling, stream(0, 640)).info.size(), 10u);
  EXPECT_THROW(WindowScheduler({2, 1, WindowUnit::revolutions, GapPolicy::skip}), std::invalid_argument);
  EXPECT_THROW(WindowScheduler({10, 20, WindowUnit::samples, GapPolicy::skip}), std::invalid_argument);
  EXPECT_THROW(WindowScheduler({10.5, 2, WindowUnit::samples, GapPolicy::skip}), std::invalid_argument);
}

TEST(WindowScheduler, SkipPolicyDropsWindowsHoldingAGapAndRestarts) {
  WindowScheduler ws({100, 50, WindowUnit::samples, GapPolicy::skip});
  const auto e = run(ws, stream_losing_230_to_239());
  // Before the gap: windows at 0, 50, 100 (ends 199); 150 and 200 were under way (fill 80 after
  // the shift at 199 + 30) -> 2 skipped. After: restart at 240: windows at 240, 290, … <= 500.
  const std::vector<std::uint64_t> expect{0, 50, 100, 240, 290, 340, 390, 440, 490};
  EXPECT_EQ(starts_of(e), expect);
  EXPECT_EQ(ws.stats().windows_skipped, 2u);
  EXPECT_EQ(ws.stats().gaps, 1u);
  EXPECT_EQ(ws.stats().lost_samples, 10u);
  EXPECT_EQ(ws.stats().samples_discarded, 80u);
  for (const auto& i : e.info) EXPECT_EQ(i.flags, 0u);
}

// A staggered channel's windows start `stagger` samples later, at the start and again after a
// restart, and the stagger stays below one hop (the daemon spreads N channels over a hop).
TEST(WindowScheduler, StaggerHoldsTheWindowsBackAtTheStartAndAfterARestart) {
  WindowScheduler ws({100, 50, WindowUnit::samples, GapPolicy::skip});
  ws.set_stagger(20);
  EXPECT_EQ(ws.samples_to_next_window(), 120u);  // what an idle analysis thread waits for
  {
    WindowScheduler probe({100, 50, WindowUnit::samples, GapPolicy::skip});
    probe.set_stagger(20);
    std::size_t pushed = 0;
    for (const Sample& x : stream(0, 120)) {
      ++pushed;
      if (probe.push(x)) break;
      EXPECT_EQ(probe.samples_to_next_window(), 120u - pushed);
    }
    EXPECT_EQ(pushed, 120u);
    EXPECT_EQ(probe.samples_to_next_window(), 50u);  // one hop after a window
  }
  const auto e = run(ws, stream_losing_230_to_239());
  const std::vector<std::uint64_t> expect{20, 70, 120, 260, 310, 360, 410, 460};
  EXPECT_EQ(starts_of(e), expect);
  // 20 held back at the start, 20 after the restart, and the 60 under way at the gap.
  EXPECT_EQ(ws.stats().samples_discarded, 20u + 20u + 60u);

  WindowScheduler wide({100, 50, WindowUnit::samples, GapPolicy::skip});
  wide.set_stagger(500);  // clamped to hop - 1
  const auto w = run(wide, stream(0, 200));
  ASSERT_FALSE(w.info.empty());
  EXPECT_EQ(w.info.front().first_index, 49u);
}

TEST(WindowScheduler, SkipPolicyDiscardsBadSamples) {
  WindowScheduler ws({100, 100, WindowUnit::samples, GapPolicy::skip});
  auto in = stream(0, 400);
  in[150].flags = kSampleMissingEdge;
  const auto e = run(ws, in);
  std::vector<std::uint64_t> starts;
  for (const auto& i : e.info) starts.push_back(i.first_index);
  // Window 100..199 is lost; accumulation restarts at 151 (after the bad sample).
  EXPECT_EQ(starts, (std::vector<std::uint64_t>{0, 151, 251}));
  EXPECT_EQ(ws.stats().windows_skipped, 1u);
  EXPECT_EQ(ws.stats().bad_samples, 1u);
}

TEST(WindowScheduler, FlagPolicyMarksEveryWindowHoldingTheDefect) {
  WindowScheduler ws({100, 25, WindowUnit::samples, GapPolicy::flag});
  auto in = stream(0, 300);
  const auto tail = stream(305, 600);  // 5 lost between 299 and 305
  in.insert(in.end(), tail.begin(), tail.end());
  in[400].flags = kSampleExtraEdge;
  const std::uint64_t bad_index = in[400].index;
  const auto e = run(ws, in);
  std::size_t flagged = 0;
  for (const auto& i : e.info) {
    // Window covers buffered samples [first, last]; the gap lies between 299 and 305.
    const bool has_gap = i.first_index <= 299 && i.last_index >= 305;
    const bool has_bad = i.first_index <= bad_index && i.last_index >= bad_index;
    EXPECT_EQ((i.flags & kWindowGap) != 0, has_gap) << i.first_index;
    EXPECT_EQ((i.flags & kWindowBadSample) != 0, has_bad) << i.first_index;
    if (has_gap) {
      EXPECT_EQ(i.lost_samples, 5u);
    }
    if (has_bad) {
      EXPECT_EQ(i.bad_samples, 1u);
    }
    if (i.flags) ++flagged;
  }
  EXPECT_EQ(ws.stats().windows_flagged, flagged);
  EXPECT_EQ(ws.stats().windows_skipped, 0u);
  // Windows of 100 at hop 25: 3 hold the gap between two samples, 4 hold the bad sample.
  EXPECT_EQ(flagged, 7u);
  // Nothing is filled in: 595 samples in, windows of exactly 100 values each.
  EXPECT_EQ(e.info.size(), (595 - 100) / 25 + 1);
}

TEST(WindowScheduler, DisorderAndResetAreCounted) {
  WindowScheduler ws({10, 10, WindowUnit::samples, GapPolicy::skip});
  for (std::uint64_t i = 0; i < 5; ++i) (void)ws.push(at(i));
  (void)ws.push(at(3));  // went backwards
  EXPECT_EQ(ws.stats().disorders, 1u);
  EXPECT_EQ(ws.stats().windows_skipped, 1u);
  ws.reset();
  EXPECT_EQ(ws.stats().windows_skipped, 2u);
  bool emitted = false;
  for (std::uint64_t i = 1000; i < 1010; ++i) emitted = ws.push(at(i));  // no gap after reset
  EXPECT_TRUE(emitted);
  EXPECT_EQ(ws.stats().gaps, 0u);
}

TEST(WindowConfigParse, ReadsAndReports) {
  auto parse = [](const char* text, WindowConfig& cfg) {
    const auto j = nlohmann::json::parse(text);
    torsion::config::Problems p;
    torsion::config::ObjectReader r(j, "/w", p);
    parse_window_config(r, cfg);
    return p;
  };
  WindowConfig cfg;
  EXPECT_TRUE(parse(R"({"length": 8, "hop": 2.5, "unit": "revolutions", "gap_policy": "flag"})", cfg).empty());
  EXPECT_EQ(cfg.unit, WindowUnit::revolutions);
  EXPECT_EQ(cfg.gap_policy, GapPolicy::flag);
  EXPECT_EQ(cfg.hop, 2.5);
  cfg = {};
  const auto p = parse(R"({"length": 100.5, "hop": 200, "unit": "degrees"})", cfg);
  EXPECT_GE(p.size(), 3u) << p.format("t");
}
