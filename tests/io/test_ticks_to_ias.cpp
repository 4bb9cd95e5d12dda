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
