// SPDX-License-Identifier: Apache-2.0
// The socketcan source plugin, loaded through the daemon's real plugin loader. Option validation,
// channel description and the ABI run on the host; everything that needs frames runs where vcan0
// exists (the QEMU guest) and skips elsewhere.
#include <gtest/gtest.h>

#include <linux/can.h>

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <set>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/pipeline/plugin_loader.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "io/can_codec.hpp"
#include "socketcan/frame_convert.hpp"
#include "vcan_env.hpp"

namespace {

namespace pl = torsion::daemon::pipeline;
namespace io = torsion::io;
namespace enc = torsion::encoder;
using nlohmann::json;
using namespace std::chrono_literals;

std::shared_ptr<pl::PluginModule> module() {
  static auto m = pl::PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "socketcan");
  return m;
}

json options_for(const std::string& ifname, bool fd_channel = false, const std::string& payload = "ticks") {
  return json{{"interface", ifname},
              {"fd", true},
              {"reopen", {{"initial_s", 0.02}, {"max_s", 0.2}}},
              {"can", {{"channels", json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", payload}, {"fd", fd_channel}}})}}},
              {"channels", json::array({{{"name", "carrier"}, {"lines_per_rev", 5000}, {"counter_clock_hz", 80e6},
                                         {"nominal_rate_hz", 22000}}})}};
}

// Problems (pointers) of a create() that must fail.
std::vector<std::string> problem_pointers(const json& options) {
  try {
    pl::SourceInstance s(module(), "can0", options, "/sources/0/options");
  } catch (const pl::PluginError& e) {
    std::vector<std::string> out;
    for (const auto& p : e.problems()) out.push_back(p.pointer);
    return out;
  }
  ADD_FAILURE() << "create() accepted " << options.dump();
  return {};
}

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

std::uint64_t counter(const torsion_source_stats& st, const std::string& name) {
  for (std::uint32_t i = 0; i < st.counter_count; ++i) {
    if (name == st.counters[i].name) return st.counters[i].value;
  }
  ADD_FAILURE() << "no counter " << name;
  return 0;
}

// ---------------------------------------------------------------- host: conversion, options, ABI
TEST(SocketCanFrameConvert, RoundTripsEveryFrameKindTheCodecMakes) {
  // Property: random valid frames survive codec → kernel → codec unchanged.
  std::uint32_t state = 12345;
  const auto rnd = [&] { return state = state * 1664525U + 1013904223U; };
  static constexpr std::uint8_t kFdLens[] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64};
  for (int i = 0; i < 5000; ++i) {
    io::CanFrame f;
    const bool ext = rnd() % 2 == 0;
    const bool fd = rnd() % 2 == 0;
    f.flags = static_cast<std::uint8_t>((ext ? io::kCanExtended : 0) | (fd ? io::kCanFd : 0) |
                                        (fd && rnd() % 2 == 0 ? io::kCanBrs : 0));
    f.id = rnd() % (ext ? 0x20000000U : 0x800U);
    f.len = fd ? kFdLens[rnd() % 16] : static_cast<std::uint8_t>(rnd() % 9);
    for (std::size_t b = 0; b < f.len; ++b) f.data[b] = static_cast<std::uint8_t>(rnd());
    canfd_frame k{};
    bool is_fd = false;
    ASSERT_TRUE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
    EXPECT_EQ(is_fd, fd);
    EXPECT_EQ((k.can_id & CAN_EFF_FLAG) != 0, ext);
    const io::CanFrame back = torsion::plugins::socketcan::from_kernel(k, is_fd);
    ASSERT_EQ(back.id, f.id);
    ASSERT_EQ(back.flags, f.flags);
    ASSERT_EQ(back.len, f.len);
    ASSERT_EQ(0, std::memcmp(back.data, f.data, f.len));
  }
}

TEST(SocketCanFrameConvert, RefusesWhatTheKernelWouldRefuse) {
  canfd_frame k{};
  bool is_fd = false;
  io::CanFrame f;
  f.len = 9;  // classic > 8
  EXPECT_FALSE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
  f.flags = io::kCanFd;
  f.len = 13;  // not an FD size
  EXPECT_FALSE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
  f = {};
  f.id = 0x800;  // 12 bits in an 11-bit frame
  EXPECT_FALSE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
  f.flags = io::kCanExtended;
  f.id = 0x20000000;
  EXPECT_FALSE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
  f = {};
  f.flags = io::kCanFd | io::kCanRtr;  // FD has no remote frames
  EXPECT_FALSE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
}

TEST(SocketCanFrameConvert, KernelFlagsBecomeCodecFlags) {
  canfd_frame k{};
  k.can_id = 0x123 | CAN_RTR_FLAG;
  EXPECT_EQ(torsion::plugins::socketcan::from_kernel(k, false).flags, io::kCanRtr);
  k.can_id = CAN_ERR_FLAG | 0x40;
  const auto e = torsion::plugins::socketcan::from_kernel(k, false);
  EXPECT_EQ(e.flags, io::kCanError);
  EXPECT_EQ(e.id, 0x40U);
  k = {};
  k.len = 200;  // a corrupt length never reads past the payload
  EXPECT_EQ(torsion::plugins::socketcan::from_kernel(k, true).len, 64U);
  EXPECT_EQ(torsion::plugins::socketcan::from_kernel(k, false).len, 8U);
}

TEST(SocketCanPlugin, LoadsThroughTheDaemonLoaderAndDescribesItsChannels) {
  const auto m = module();
  EXPECT_STREQ(m->api().name, "socketcan");
  json o = options_for("vcan0");
  o["can"]["channels"].push_back({{"id", 0x18FF0001}, {"extended", true}, {"channel", 1}, {"payload", "ias_f32"}});
  o["channels"].push_back({{"name", "ias"}});
  pl::SourceInstance s(m, "can0", o, "/sources/0/options");
  ASSERT_EQ(s.channels().size(), 2U);
  EXPECT_EQ(s.channels()[0].name, "carrier");
  EXPECT_EQ(s.channels()[0].kind, TORSION_CHANNEL_ENCODER_TICKS);
  EXPECT_EQ(s.channels()[0].lines_per_rev, 5000U);
  EXPECT_DOUBLE_EQ(s.channels()[0].counter_clock_hz, 80e6);
  EXPECT_DOUBLE_EQ(s.channels()[0].nominal_rate_hz, 22000.0);
  EXPECT_EQ(s.channels()[1].kind, TORSION_CHANNEL_IAS);
  EXPECT_EQ(s.channels()[1].lines_per_rev, 0U);
  EXPECT_EQ(s.channels()[0].clock, TORSION_CLOCK_MONOTONIC);
}

TEST(SocketCanPlugin, DefaultChannelNamesWhenNoneAreListed) {
  json o = options_for("vcan0");
  o.erase("channels");
  pl::SourceInstance s(module(), "can0", o, "/sources/0/options");
  ASSERT_EQ(s.channels().size(), 1U);
  EXPECT_EQ(s.channels()[0].name, "ch0");
}

TEST(SocketCanPlugin, ReportsEveryOptionProblemWithItsPointer) {
  json o = options_for("vcan0");
  o.erase("interface");
  o["fd"] = false;                              // but the mapping below says FD
  o["can"]["channels"][0]["fd"] = true;
  o["reopen"] = {{"initial_s", 5.0}, {"max_s", 1.0}};
  o["bogus"] = 1;
  o["channels"][0]["lines_per_rev"] = 0;
  const auto p = problem_pointers(o);
  EXPECT_TRUE(contains(p, "/sources/0/options/interface")) << ::testing::PrintToString(p);
  EXPECT_TRUE(contains(p, "/sources/0/options/fd")) << ::testing::PrintToString(p);
  EXPECT_TRUE(contains(p, "/sources/0/options/reopen/initial_s")) << ::testing::PrintToString(p);
  EXPECT_TRUE(contains(p, "/sources/0/options/bogus")) << ::testing::PrintToString(p);
  EXPECT_TRUE(contains(p, "/sources/0/options/channels/0/lines_per_rev")) << ::testing::PrintToString(p);
}

TEST(SocketCanPlugin, RejectsBadMappingsAndUnmappedChannels) {
  json o = options_for("an-interface-name-too-long");
  o["can"]["channels"][0]["id"] = "0x800";      // > 11 bits
  o["channels"].push_back({{"name", "orphan"}});  // channel 1: no CAN id maps it
  const auto p = problem_pointers(o);
  EXPECT_TRUE(contains(p, "/sources/0/options/interface")) << ::testing::PrintToString(p);
  EXPECT_TRUE(contains(p, "/sources/0/options/channels")) << ::testing::PrintToString(p);
  bool id_problem = false;
  for (const auto& s : p) id_problem |= s.rfind("/sources/0/options/can/channels/0", 0) == 0;
  EXPECT_TRUE(id_problem) << ::testing::PrintToString(p);
  json missing = options_for("vcan0");
  missing.erase("can");
  EXPECT_TRUE(contains(problem_pointers(missing), "/sources/0/options/can"));
}

TEST(SocketCanPlugin, StartWithoutKernelCanIsAnIoErrorWithTheReason) {
  std::string why;
  if (torsion::testing::vcan_interface(why)) GTEST_SKIP() << "this kernel has CAN";
  const int s = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (s >= 0) {
    ::close(s);
    GTEST_SKIP() << "PF_CAN works here";
  }
  pl::SourceInstance src(module(), "can0", options_for("vcan0"), "/sources/0/options");
  EXPECT_EQ(src.start(), TORSION_SOURCE_E_IO);
  EXPECT_NE(src.last_error().find("PF_CAN"), std::string::npos) << src.last_error();
}

// ---------------------------------------------------------------- guest: frames through the kernel
// Edges of a carrier turning at ω(t) = ω0 (1 + a sin 2π f_m t), from the virtual encoder.
std::vector<enc::EncoderEdge> synthetic_edges(double seconds, enc::EncoderConfig cfg = {}) {
  enc::VirtualEncoder venc(cfg, 123456789U);
  std::vector<enc::EncoderEdge> edges;
  const double w0 = 2 * std::numbers::pi * 4.4;  // the paper's carrier speed: 21.9 k edges/s
  const double a = 0.02;
  const double fm = 13.0;
  const double fs = 50000.0;
  for (std::size_t i = 0; i <= static_cast<std::size_t>(seconds * fs); ++i) {
    const double t = static_cast<double>(i) / fs;
    const double w = w0 * (1 + a * std::sin(2 * std::numbers::pi * fm * t));
    const double th = w0 * t - w0 * a / (2 * std::numbers::pi * fm) * (std::cos(2 * std::numbers::pi * fm * t) - 1);
    venc.push(enc::CarrierState{t, th, w}, edges);
  }
  return edges;
}

// Sends frames in small bursts and reads what the plugin delivers after each, so the test does
// not depend on the socket queue size.
class Bench {
 public:
  Bench(const std::string& ifname, const json& options)
      : src_(module(), "can0", options, "/sources/0/options"), tx_(ifname) {
    EXPECT_EQ(src_.start(), TORSION_SOURCE_OK) << src_.last_error();
  }
  ~Bench() { (void)src_.stop(); }
  void send(const io::CanFrame& f) {
    canfd_frame k{};
    bool is_fd = false;
    ASSERT_TRUE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
    tx_.send_raw(k, is_fd);
    if (++unread_ >= 32) drain(0ms);
  }
  // Reads until nothing arrives for `quiet`.
  void drain(std::chrono::milliseconds quiet = 150ms) {
    torsion_sample buf[512];
    for (;;) {
      std::size_t n = 0;
      const auto rc = src_.read(buf, std::size(buf), n, static_cast<std::uint32_t>(std::max(quiet, 20ms).count()));
      ASSERT_TRUE(rc == TORSION_SOURCE_OK || rc == TORSION_SOURCE_TIMEOUT) << rc << " " << src_.last_error();
      samples.insert(samples.end(), buf, buf + n);
      if (n == 0) break;
    }
    unread_ = 0;
  }
  torsion_source_stats stats() const {
    torsion_source_stats st{};
    EXPECT_EQ(src_.stats(st), TORSION_SOURCE_OK);
    return st;
  }
  pl::SourceInstance& source() { return src_; }
  std::vector<torsion_sample> samples;

 private:
  pl::SourceInstance src_;
  torsion::testing::CanSender tx_;
  int unread_ = 0;
};

// Encodes and sends `edges`; with drop_every, every Nth frame is left out. Returns the sequence
// numbers (edge indices) of the edges in the frames left out, found by decoding those frames.
std::set<std::uint64_t> send_edges(Bench& bench, const std::vector<enc::EncoderEdge>& edges,
                                   const io::CanChannelMap& map, std::uint64_t drop_every = 0) {
  io::CanTickEncoder encoder(map);
  io::CanMapping all;
  all.channels.push_back(map);
  io::CanDecoder oracle(all);  // decodes every frame, sent or not, to learn what was left out
  std::set<std::uint64_t> left_out;
  io::Sample decoded[io::kCanMaxSamplesPerFrame];
  io::CanFrame f;
  std::uint64_t frame_no = 0;
  const auto emit = [&](bool may_drop) {
    const auto r = oracle.decode(f, 0, decoded);
    if (may_drop && drop_every != 0 && ++frame_no % drop_every == 0) {
      for (std::size_t j = 0; j < r.count; ++j) left_out.insert(decoded[j].index);
    } else {
      bench.send(f);
    }
  };
  for (const auto& e : edges) {
    if (encoder.push(e.ticks, f)) emit(true);
  }
  if (encoder.flush(f)) emit(true);
  bench.drain();
  return left_out;
}

void expect_ticks_and_ias_match(const std::vector<torsion_sample>& got, const std::vector<enc::EncoderEdge>& edges) {
  ASSERT_EQ(got.size(), edges.size());
  enc::EncoderConfig cfg;
  enc::IasFromTicks from_can(cfg);
  enc::IasFromTicks from_edges(cfg);  // the host-side oracle: the same eq. 40 on the edges directly
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sequence, i);
    ASSERT_EQ(got[i].channel, 0U);
    ASSERT_EQ(got[i].flags, 0U) << "sample " << i;
    ASSERT_EQ(got[i].value, static_cast<double>(edges[i].ticks)) << "sample " << i;
    const auto a = from_can.push_ticks(static_cast<std::uint32_t>(got[i].value));
    const auto b = from_edges.push_ticks(edges[i].ticks);
    ASSERT_EQ(a.speed_rad_s, b.speed_rad_s);
    // and eq. 40 written out: ω = 2π f / (R n)
    ASSERT_NEAR(a.speed_rad_s, 2 * std::numbers::pi * 80e6 / (5000.0 * edges[i].ticks), 1e-9);
  }
  for (std::size_t i = 1; i < got.size(); ++i) ASSERT_GE(got[i].timestamp_ns, got[i - 1].timestamp_ns);
}

TEST(SocketCanPluginOnVcan, ClassicTickFramesGiveTheIasOfTheEncoder) {
  TORSION_REQUIRE_VCAN(ifname);
  const auto edges = synthetic_edges(0.1);
  Bench bench(ifname, options_for(ifname));
  io::CanChannelMap map;
  map.can_id = 0x120;
  send_edges(bench, edges, map);
  expect_ticks_and_ias_match(bench.samples, edges);
  const auto st = bench.stats();
  EXPECT_EQ(st.samples_out, edges.size());
  EXPECT_EQ(st.samples_lost, 0U);
  EXPECT_EQ(counter(st, "frames"), (edges.size() + 3) / 4);
}

TEST(SocketCanPluginOnVcan, FdTickFramesGiveTheIasOfTheEncoder) {
  TORSION_REQUIRE_VCAN(ifname);
  const auto edges = synthetic_edges(0.1);
  Bench bench(ifname, options_for(ifname, true));
  io::CanChannelMap map;
  map.can_id = 0x120;
  map.fd = true;
  map.brs = true;
  send_edges(bench, edges, map);
  expect_ticks_and_ias_match(bench.samples, edges);
  const auto st = bench.stats();
  EXPECT_LE(counter(st, "frames"), edges.size() / 40 + 2) << "FD frames batch up to 50 edges";
  EXPECT_EQ(counter(st, "latch_mismatch"), 0U);
}

TEST(SocketCanPluginOnVcan, SequenceGapsAreFlaggedAndCounted) {
  TORSION_REQUIRE_VCAN(ifname);
  const auto edges = synthetic_edges(0.05);
  Bench bench(ifname, options_for(ifname));
  io::CanChannelMap map;
  map.can_id = 0x120;
  const auto left_out = send_edges(bench, edges, map, 10);  // every 10th frame never arrives
  const auto& got = bench.samples;
  ASSERT_FALSE(got.empty());
  std::uint64_t lost = 0;
  std::uint64_t flagged = 0;
  for (std::size_t i = 1; i < got.size(); ++i) {
    const std::uint64_t jump = got[i].sequence - got[i - 1].sequence - 1;
    lost += jump;
    if (jump > 0) {
      EXPECT_TRUE(got[i].flags & TORSION_SAMPLE_GAP_BEFORE) << "sample after a hole at " << got[i].sequence;
      ++flagged;
    } else {
      EXPECT_FALSE(got[i].flags & TORSION_SAMPLE_GAP_BEFORE);
    }
    // Each delivered sample still carries its own edge's count.
    EXPECT_EQ(got[i].value, static_cast<double>(edges[got[i].sequence].ticks));
  }
  // The oracle: every edge not left out arrives; a hole is flagged on the sample after it.
  ASSERT_FALSE(left_out.empty());
  EXPECT_EQ(got.size(), edges.size() - left_out.size());
  std::uint64_t expect_flagged = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(left_out.count(got[i].sequence), 0U);
    if (i > 0 && left_out.count(got[i].sequence - 1) != 0) ++expect_flagged;
  }
  EXPECT_EQ(flagged, expect_flagged);
  EXPECT_EQ(lost + (edges.size() - 1 - got.back().sequence), left_out.size()) << "only a trailing hole goes unseen";
  EXPECT_EQ(bench.stats().samples_lost, lost);
  EXPECT_EQ(counter(bench.stats(), "sequence_gap"), lost);
}

TEST(SocketCanPluginOnVcan, BadFramesOnAMappedIdAreCountedAndOthersFilteredByTheKernel) {
  TORSION_REQUIRE_VCAN(ifname);
  Bench bench(ifname, options_for(ifname));
  io::CanFrame f;
  f.id = 0x120;
  f.len = 2;  // a tick frame needs at least 5 bytes
  bench.send(f);
  f.id = 0x121;  // not mapped: the kernel filter keeps it away entirely
  f.len = 8;
  bench.send(f);
  f.id = 0x120;  // a remote request on the mapped id: the filter passes data frames only
  f.flags = io::kCanRtr;
  f.len = 0;
  bench.send(f);
  f = {};
  f.id = 0x120;  // a tick frame whose count is impossible (n_1 = 0)
  f.len = 5;
  bench.send(f);
  bench.drain();
  EXPECT_TRUE(bench.samples.empty());
  const auto st = bench.stats();
  EXPECT_EQ(counter(st, "bad_length"), 1U);
  EXPECT_EQ(counter(st, "impossible_count"), 1U);
  EXPECT_EQ(counter(st, "unknown_id"), 0U);
  EXPECT_EQ(counter(st, "not_data"), 0U);
  EXPECT_EQ(counter(st, "frames"), 2U);
  EXPECT_EQ(st.errors, 2U);
}

TEST(SocketCanPluginOnVcan, IasFramesClassicAndFd) {
  TORSION_REQUIRE_VCAN(ifname);
  json o = options_for(ifname, false, "ias_f32");
  o["can"]["channels"].push_back({{"id", "0x121"}, {"channel", 1}, {"payload", "ias_i16"}, {"fd", true},
                                  {"scale_rad_s", 1e-3}});
  o["channels"].push_back({{"name", "ias_fd"}});
  Bench bench(ifname, o);
  io::CanChannelMap classic;
  classic.can_id = 0x120;
  classic.payload = io::CanPayload::ias_f32;
  io::CanChannelMap fd = classic;
  fd.can_id = 0x121;
  fd.channel = 1;
  fd.payload = io::CanPayload::ias_i16;
  fd.fd = true;
  io::CanIasEncoder ec(classic);
  io::CanIasEncoder ef(fd);
  io::CanFrame f;
  constexpr std::size_t kN = 300;
  for (std::size_t i = 0; i < kN; ++i) {
    const double w = 27.6 + 0.5 * std::sin(static_cast<double>(i) * 0.1);
    if (ec.push(i, w, f)) bench.send(f);
    if (ef.push(i, w, f)) bench.send(f);
  }
  if (ec.flush(f)) bench.send(f);
  if (ef.flush(f)) bench.send(f);
  bench.drain();
  std::vector<torsion_sample> ch[2];
  for (const auto& s : bench.samples) ch[s.channel].push_back(s);
  ASSERT_EQ(ch[0].size(), kN);
  ASSERT_EQ(ch[1].size(), kN);
  for (std::size_t i = 0; i < kN; ++i) {
    const double w = 27.6 + 0.5 * std::sin(static_cast<double>(i) * 0.1);
    EXPECT_EQ(ch[0][i].sequence, i);
    EXPECT_NEAR(ch[0][i].value, w, 1e-5 * w);  // float32
    EXPECT_EQ(ch[1][i].sequence, i);
    EXPECT_NEAR(ch[1][i].value, w, 0.5e-3 + 1e-9);  // 1 mrad/s steps
  }
}

TEST(SocketCanPluginOnVcan, InterfaceDownAndUpIsSurvivedAndTheOutageIsMeasured) {
  TORSION_REQUIRE_VCAN(ifname);
  const auto edges = synthetic_edges(0.06);
  Bench bench(ifname, options_for(ifname));
  io::CanChannelMap map;
  map.can_id = 0x120;
  io::CanTickEncoder encoder(map);
  io::CanFrame f;
  const std::size_t third = edges.size() / 3;
  std::size_t i = 0;
  for (; i < third; ++i) {
    if (encoder.push(edges[i].ticks, f)) bench.send(f);
  }
  if (encoder.flush(f)) bench.send(f);
  bench.drain();
  const std::size_t before = bench.samples.size();
  EXPECT_EQ(before, third);

  torsion::testing::set_link_up(ifname, false);
  bench.drain(300ms);  // the plugin notices, closes, retries with backoff
  EXPECT_EQ(counter(bench.stats(), "link_down"), 1U);
  // While the link is down the sender cannot send: its edges are lost on the wire.
  const std::size_t outage = third;
  if (encoder.skip(outage, 0, f)) bench.send(f);
  i += outage;
  torsion::testing::set_link_up(ifname, true);
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (counter(bench.stats(), "reopens") == 0 && std::chrono::steady_clock::now() < until) bench.drain(50ms);
  ASSERT_EQ(counter(bench.stats(), "reopens"), 1U);

  torsion::testing::CanSender tx(ifname);  // a fresh sender: the old socket saw the link go down
  for (; i < edges.size(); ++i) {
    if (encoder.push(edges[i].ticks, f)) {
      canfd_frame k{};
      bool is_fd = false;
      ASSERT_TRUE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
      tx.send_raw(k, is_fd);
      bench.drain(0ms);
    }
  }
  if (encoder.flush(f)) {
    canfd_frame k{};
    bool is_fd = false;
    ASSERT_TRUE(torsion::plugins::socketcan::to_kernel(f, k, is_fd));
    tx.send_raw(k, is_fd);
  }
  bench.drain();
  const auto& got = bench.samples;
  ASSERT_EQ(got.size(), edges.size() - outage);
  const auto& first_after = got[before];
  EXPECT_EQ(first_after.sequence, before + outage);
  EXPECT_TRUE(first_after.flags & TORSION_SAMPLE_GAP_BEFORE);
  EXPECT_EQ(bench.stats().samples_lost, outage);
  for (const auto& s : got) EXPECT_EQ(s.value, static_cast<double>(edges[s.sequence].ticks));
}

}  // namespace
