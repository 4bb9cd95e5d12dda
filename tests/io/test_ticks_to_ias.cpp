// SPDX-License-Identifier: Apache-2.0
// End to end in libcore: virtual encoder -> CAN frames (with a lost frame) -> decoder -> IAS
// (eq. 40) -> window scheduler by revolutions.
#include "io/ticks_to_ias.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "can_test_util.hpp"
#include "encoder/virtual_encoder.hpp"
#include "io/can_codec.hpp"
#include "io/window_scheduler.hpp"

using namespace torsion;
using namespace torsion::io;

TEST(TicksToIas, CanStreamWithLossBecomesAlignedAngleDomainIas) {
  encoder::EncoderConfig cfg;
  cfg.lines_per_rev = 1000;
  encoder::VirtualEncoder venc(cfg);
  std::vector<encoder::EncoderEdge> edges;
  const double w = 27.5;
  for (int i = 0; i <= 20000; ++i) {
    const double t = i * 1e-4;
    venc.push({t, w * t, w}, edges);
  }
  ASSERT_GT(edges.size(), 8000u);
  const CanMapping m = test::standard_mapping();
  CanTickEncoder cenc(m.channels[1]);  // FD: the decoder knows the ticks spanned by a loss
  std::vector<CanFrame> frames;
  CanFrame f;
  for (const auto& e : edges)
    if (cenc.push(e.ticks, f)) frames.push_back(f);
  if (cenc.flush(f)) frames.push_back(f);
  frames.erase(frames.begin() + 40);  // one FD frame (50 edges) lost

  CanDecoder dec(m);
  TicksToIas conv(cfg);
  std::vector<Sample> ticks(kCanMaxSamplesPerFrame), ias(kCanMaxSamplesPerFrame), all;
  for (const CanFrame& fr : frames) {
    const CanDecodeResult r = dec.decode(fr, 1'000'000'000, ticks);
    ASSERT_TRUE(r.accepted);
    const std::size_t n = conv.convert(std::span(ticks.data(), r.count), ias, r.gap_elapsed_ticks);
    all.insert(all.end(), ias.begin(), ias.begin() + static_cast<std::ptrdiff_t>(n));
  }
  ASSERT_EQ(all.size(), edges.size() - 50);
  // Edge 0's count runs from the counter start (the wire format does not mark it): skip it. After
  // it, every IAS sample is eq. 40 of its count and the angle index equals the encoder's edge
  // index, across the loss.
  for (std::size_t i = 1; i < all.size(); ++i) {
    const std::size_t e = i < 2000 ? i : i + 50;
    ASSERT_EQ(all[i].index, edges[e].edge_index) << i;
    EXPECT_NEAR(all[i].value, w, encoder::quantisation_bound_rad_s(w, 1000, 80e6) * 1.001);
    EXPECT_EQ(all[i].kind, SampleKind::ias);
    EXPECT_EQ((all[i].flags & kSampleGapBefore) != 0, i == 2000);
  }
  // Time survives the loss too: FD carried the elapsed ticks.
  EXPECT_NEAR(static_cast<double>(all[2000].timestamp_ns - 1'000'000'000) * 1e-9, edges[2050].t_s, 2e-8);

  // Windows of 2 revolutions, hop 1: the window spanning the loss is skipped.
  WindowScheduler ws({2, 1, WindowUnit::revolutions, GapPolicy::skip}, 1000);
  std::size_t windows = 0;
  ws.push_all(std::span<const Sample>(all).subspan(1), [&](const Window& win) {
    ++windows;
    EXPECT_EQ(win.values.size(), 2000u);
    EXPECT_EQ(win.info.last_index - win.info.first_index, 1999u);
  });
  EXPECT_EQ(ws.stats().gaps, 1u);
  EXPECT_EQ(ws.stats().lost_samples, 50u);
  EXPECT_GT(windows, 4u);
}

namespace {

// Latch samples of a steady carrier (as the counter-card plugin delivers them), counter starting
// near 2^32 so it wraps during the run.
std::vector<encoder::EncoderEdge> steady_edges(const encoder::EncoderConfig& cfg, double w, int n_samples) {
  encoder::VirtualEncoder venc(cfg, 0xFFF00000u);
  std::vector<encoder::EncoderEdge> edges;
  for (int i = 0; i <= n_samples; ++i) {
    const double t = i * 1e-4;
    venc.push({t, w * t, w}, edges);
  }
  return edges;
}

Sample latch_sample(const encoder::EncoderEdge& e) {
  Sample s;
  s.index = e.edge_index;
  s.timestamp_ns = 1'000'000'000;
  s.value = e.latch;
  s.kind = SampleKind::latch;
  return s;
}

}  // namespace

// Regression: a loss in the latch form was counted twice — mark_gap(lost) advanced the angle, then
// the latch difference spanning lost+1 lines was flagged missing_edge and advanced it again.
TEST(TicksToIas, LatchGapIsCountedOnce) {
  encoder::EncoderConfig cfg;
  cfg.lines_per_rev = 1000;
  const double w = 27.5;
  const auto edges = steady_edges(cfg, w, 20000);
  ASSERT_GT(edges.size(), 8000u);
  constexpr std::size_t kGapAt = 3000, kLost = 37;
  std::vector<Sample> in;
  for (std::size_t e = 0; e < edges.size(); ++e)
    if (e < kGapAt || e >= kGapAt + kLost) in.push_back(latch_sample(edges[e]));
  in[kGapAt].flags |= kSampleGapBefore;  // as a source reports a loss it saw

  TicksToIas conv(cfg);
  std::vector<Sample> out(in.size());
  // In two calls, the second starting right at the gap (the first sample of a batch).
  std::size_t n = conv.convert(std::span(in.data(), kGapAt), out);
  n += conv.convert(std::span(in).subspan(kGapAt), std::span(out).subspan(n));
  // Latch 0 is the reference; the latch after the gap spans kLost + 1 lines: time only.
  ASSERT_EQ(n, in.size() - 2);
  EXPECT_EQ(conv.ias().stats().missing_edges, 0u);
  EXPECT_EQ(conv.ias().stats().outliers, 0u);
  EXPECT_EQ(conv.ias().stats().gaps, 1u);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t e = i + 1 < kGapAt ? i + 1 : i + 2 + kLost;
    ASSERT_EQ(out[i].index, edges[e].edge_index) << i;
    EXPECT_EQ(out[i].flags & kSampleBadMask, 0u) << i;
    EXPECT_EQ((out[i].flags & kSampleGapBefore) != 0, e == kGapAt + kLost + 1) << i;
    EXPECT_NEAR(out[i].value, w, encoder::quantisation_bound_rad_s(w, 1000, 80e6) * 1.001) << i;
    // The counter's time base, anchored at latch 0, survives the loss (and the wrap-around).
    EXPECT_NEAR(static_cast<double>(out[i].timestamp_ns - 1'000'000'000) * 1e-9, edges[e].t_s - edges[0].t_s, 2e-8)
        << i;
  }
  // The window scheduler sees one gap of kLost + 1 samples (the spanning latch gives none).
  WindowScheduler ws({2, 1, WindowUnit::revolutions, GapPolicy::skip}, 1000);
  ws.push_all(std::span<const Sample>(out.data(), n), [](const Window&) {});
  EXPECT_EQ(ws.stats().gaps, 1u);
  EXPECT_EQ(ws.stats().lost_samples, kLost + 1);
}

// A source restart (sequence back to 0, the counter restarted elsewhere) must not make a latch
// difference spanning back in time (a count near 2^32 ticks: a 53 s jump of the time base); the
// reference restarts at the first latch after it and the next sample is marked.
TEST(TicksToIas, LatchSequenceRestartRestartsTheReference) {
  encoder::EncoderConfig cfg;
  cfg.lines_per_rev = 1000;
  const double w = 27.5;
  const auto first = steady_edges(cfg, w, 5000);
  encoder::VirtualEncoder venc(cfg, 0x12345678u);
  std::vector<encoder::EncoderEdge> second;
  for (int i = 0; i <= 5000; ++i) venc.push({i * 1e-4, w * i * 1e-4, w}, second);
  std::vector<Sample> in;
  for (const auto& e : first) in.push_back(latch_sample(e));
  for (const auto& e : second) in.push_back(latch_sample(e));

  TicksToIas conv(cfg);
  std::vector<Sample> out(in.size());
  const std::size_t n = conv.convert(in, out);
  ASSERT_EQ(n, in.size() - 2);  // latch 0 of each run is a reference only
  EXPECT_EQ(conv.ias().stats().outliers, 0u);
  EXPECT_EQ(conv.ias().stats().extra_edges, 0u);
  const double line_ns = 2 * std::numbers::pi / 1000 / w * 1e9;  // 228 µs
  for (std::size_t i = 1; i < n; ++i) {
    EXPECT_EQ(out[i].index, out[i - 1].index + 1) << i;
    EXPECT_NEAR(static_cast<double>(out[i].timestamp_ns - out[i - 1].timestamp_ns), line_ns, 0.05 * line_ns) << i;
    EXPECT_EQ((out[i].flags & kSampleGapBefore) != 0, i == first.size() - 1) << i;
  }
}
