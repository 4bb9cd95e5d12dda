// SPDX-License-Identifier: Apache-2.0
// torsion-canplay, run as a process. On the host its candump -L log is decoded with the codec and
// compared with the virtual gearbox and encoder run here (the oracle); in the guest it sends on
// vcan0 and the socketcan plugin must receive exactly that stream.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/pipeline/plugin_loader.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "socketcan/frame_sink.hpp"
#include "io/can_codec.hpp"
#include "io/counter_record.hpp"
#include "model/gearbox_simulator.hpp"
#include "stream_sources.hpp"
#include "vcan_env.hpp"

namespace {

namespace io = torsion::io;
using nlohmann::json;
using namespace std::chrono_literals;

std::string tmp_path(const std::string& name) {
  const char* dir = std::getenv("TMPDIR");
  return std::string(dir != nullptr && *dir != '\0' ? dir : "/tmp") + "/torsion-canplay-test-" +
         std::to_string(::getpid()) + "-" + name;
}

// Runs canplay with `args`; returns its exit status, stdout in `out`.
int canplay(const std::string& args, std::string* out = nullptr) {
  const std::string cmd = std::string(TORSION_CANPLAY_EXE) + " " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  std::string text;
  char buf[4096];
  while (const std::size_t n = std::fread(buf, 1, sizeof buf, p)) text.append(buf, n);
  const int st = ::pclose(p);
  if (out != nullptr) *out = text;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

std::vector<io::CanFrame> read_log(const std::string& path) {
  std::vector<io::CanFrame> frames;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    io::CanFrame f;
    EXPECT_TRUE(torsion::plugins::socketcan::parse_candump_line(line, f)) << line;
    frames.push_back(f);
  }
  return frames;
}

struct Decoded {
  std::vector<io::Sample> samples;
  io::CanDecodeStats stats;
};

Decoded decode(const std::vector<io::CanFrame>& frames, io::CanPayload payload = io::CanPayload::ticks) {
  io::CanMapping m;
  io::CanChannelMap c;
  c.can_id = 0x120;
  c.payload = payload;
  m.channels.push_back(c);
  io::CanDecoder d(m);
  Decoded out;
  io::Sample buf[io::kCanMaxSamplesPerFrame];
  for (const auto& f : frames) {
    const auto r = d.decode(f, 0, buf);
    out.samples.insert(out.samples.end(), buf, buf + r.count);
  }
  out.stats = d.stats();
  return out;
}

// The oracle: the paper's gearbox and the virtual encoder, driven here directly.
std::vector<std::uint32_t> oracle_ticks(const std::string& fault, std::uint64_t seed, double seconds,
                                        double* static_speed_rad_s = nullptr) {
  torsion::model::GearboxSimulator sim(torsion::model::GearboxConfig{}, torsion::canplay::fault_from_name(fault), seed);
  if (static_speed_rad_s != nullptr) *static_speed_rad_s = sim.stats().static_speed_rad_s;
  torsion::encoder::EncoderConfig enc;  // as torsion-canplay configures it by default
  enc.edge_jitter_s = torsion::encoder::kTypicalEdgeJitterS;
  enc.edge_jitter_seed = seed;
  torsion::encoder::VirtualEncoder venc(enc);
  std::vector<torsion::model::CarrierSample> s(1000);
  std::vector<std::uint32_t> ticks;
  for (bool done = false; !done;) {
    sim.produce(s);
    for (const auto& c : s) {
      venc.push(torsion::encoder::CarrierState{c.t_s, c.angle_rad, c.speed_rad_s}, [&](const torsion::encoder::EncoderEdge& e) {
        if (e.t_s <= seconds) ticks.push_back(e.ticks);
        else done = true;
      });
    }
  }
  return ticks;
}

// ---------------------------------------------------------------- host
TEST(CanplayLog, CandumpLinesRoundTrip) {
  io::CanFrame f;
  f.id = 0x120;
  f.len = 3;
  f.data[0] = 0x01;
  f.data[1] = 0xAB;
  f.data[2] = 0xFF;
  EXPECT_EQ(torsion::plugins::socketcan::candump_line(f, "vcan0", 1'500'000'000), "(1.500000) vcan0 120#01ABFF");
  f.flags = io::kCanExtended | io::kCanFd | io::kCanBrs;
  f.id = 0x18FF0001;
  f.len = 12;
  const std::string line = torsion::plugins::socketcan::candump_line(f, "can1", 0);
  EXPECT_EQ(line, "(0.000000) can1 18FF0001##101ABFF000000000000000000");
  io::CanFrame back;
  ASSERT_TRUE(torsion::plugins::socketcan::parse_candump_line(line, back));
  EXPECT_EQ(back.id, f.id);
  EXPECT_EQ(back.flags, f.flags);
  EXPECT_EQ(back.len, 12U);
  EXPECT_EQ(back.data[1], 0xABU);
  EXPECT_FALSE(torsion::plugins::socketcan::parse_candump_line("(0.0) can0 120#0", back));      // odd digits
  EXPECT_FALSE(torsion::plugins::socketcan::parse_candump_line("(0.0) can0 120#001122334455667788", back));  // 9 bytes
  EXPECT_FALSE(torsion::plugins::socketcan::parse_candump_line("(0.0) can0 120##1001122334455667788", back));  // FD len 9
  EXPECT_FALSE(torsion::plugins::socketcan::parse_candump_line("garbage", back));
}

TEST(CanplayLog, SimulatedClassicStreamIsTheVirtualEncodersTicks) {
  const std::string log = tmp_path("classic.log");
  ASSERT_EQ(canplay("--log " + log + " --rate max --seconds 0.25 --fault inner --seed 7"), 0);
  const auto frames = read_log(log);
  std::remove(log.c_str());
  const auto d = decode(frames);
  const auto expect = oracle_ticks("inner", 7, 0.25);
  ASSERT_EQ(d.samples.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) {
    ASSERT_EQ(d.samples[i].index, i);
    ASSERT_EQ(d.samples[i].value, static_cast<double>(expect[i])) << "edge " << i;
  }
  EXPECT_EQ(d.stats.rejected_total(), 0U);
  EXPECT_EQ(d.stats.sequence_jumps, 0U);
  for (const auto& f : frames) {
    EXPECT_EQ(f.flags & io::kCanFd, 0U);
    EXPECT_LE(f.len, 8U);
  }
  // The paper's 21.9 k edges/s fit a classic bus by batching: 4 edges per 8-byte frame.
  EXPECT_LE(frames.size(), expect.size() / 4 + 2);
}

TEST(CanplayLog, FdStreamCarriesUpTo50EdgesPerFrame) {
  const std::string log = tmp_path("fd.log");
  ASSERT_EQ(canplay("--log " + log + " --fd --brs --rate max --seconds 0.2 --seed 3"), 0);
  const auto frames = read_log(log);
  std::remove(log.c_str());
  const auto d = decode(frames);
  const auto expect = oracle_ticks("none", 3, 0.2);
  ASSERT_EQ(d.samples.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) ASSERT_EQ(d.samples[i].value, static_cast<double>(expect[i]));
  for (const auto& f : frames) {
    EXPECT_EQ(f.flags & (io::kCanFd | io::kCanBrs), io::kCanFd | io::kCanBrs);
  }
  EXPECT_LE(frames.size(), expect.size() / 50 + 2);
  EXPECT_EQ(d.stats.latch_mismatches, 0U);
}

TEST(CanplayLog, DropEveryMakesSequenceGapsTheDecoderFinds) {
  const std::string log = tmp_path("drop.log");
  ASSERT_EQ(canplay("--log " + log + " --rate max --count 100 --drop-every 10"), 0);
  const auto frames = read_log(log);
  std::remove(log.c_str());
  EXPECT_EQ(frames.size(), 90U);  // --count counts frames left out too
  const auto d = decode(frames);
  EXPECT_EQ(d.stats.sequence_jumps, 9U);   // frames 10, 20, ..., 90 (100 is the last: unseen)
  EXPECT_EQ(d.stats.lost_samples, 9U * 4U);
}

TEST(CanplayLog, IasPayloadsCarryTheSimulatedSpeed) {
  const std::string log = tmp_path("ias.log");
  ASSERT_EQ(canplay("--log " + log + " --payload ias_f32 --rate max --seconds 0.05"), 0);
  const auto d = decode(read_log(log), io::CanPayload::ias_f32);
  std::remove(log.c_str());
  torsion::model::GearboxSimulator sim(torsion::model::GearboxConfig{}, torsion::model::FaultConfig{}, 1);
  std::vector<torsion::model::CarrierSample> s(d.samples.size());
  sim.produce(s);
  ASSERT_GT(d.samples.size(), 500U);
  for (std::size_t i = 0; i < s.size(); ++i) {
    ASSERT_EQ(d.samples[i].index, i);
    ASSERT_NEAR(d.samples[i].value, s[i].speed_rad_s, 1e-6 * s[i].speed_rad_s);
  }
}

TEST(CanplayLog, RecordedCounterStreamIsPlayedWithItsGaps) {
  const std::string rec = tmp_path("rec.tcnt");
  const std::string log = tmp_path("rec.log");
  {
    std::ofstream out(rec, std::ios::binary);
    std::array<std::uint8_t, io::kCounterHeaderSize> h{};
    io::encode_counter_header(io::CounterStreamHeader{}, h);
    out.write(reinterpret_cast<const char*>(h.data()), h.size());
    std::uint32_t seq = 0;
    for (int i = 0; i < 200; ++i) {
      if (i == 100) seq += 5;  // the card lost 5 edges here
      io::CounterRecord r;
      r.kind = io::CounterKind::ticks;
      r.sequence = seq++;
      r.value = 3600 + static_cast<std::uint32_t>(i % 7);
      std::array<std::uint8_t, io::kCounterRecordSize> b{};
      io::encode_counter_record(r, b);
      out.write(reinterpret_cast<const char*>(b.data()), b.size());
    }
  }
  ASSERT_EQ(canplay("--log " + log + " --ticks-file " + rec + " --rate max"), 0);
  const auto d = decode(read_log(log));
  std::remove(rec.c_str());
  std::remove(log.c_str());
  ASSERT_EQ(d.samples.size(), 200U);
  EXPECT_EQ(d.stats.lost_samples, 5U);
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(d.samples[i].value, 3600.0 + static_cast<double>(i % 7));
    EXPECT_EQ(d.samples[i].index, i < 100 ? i : i + 5);
    EXPECT_EQ((d.samples[i].flags & io::kSampleGapBefore) != 0, i == 100);
  }
}

TEST(CanplayLog, RecordingPlaysBackAsTheSameStream) {
  const std::string rec = tmp_path("sim.tcnt");
  const std::string log = tmp_path("sim.log");
  ASSERT_EQ(canplay("--record " + rec + " --seconds 0.1 --fault ball --seed 5 --rate max"), 0);
  ASSERT_EQ(canplay("--log " + log + " --ticks-file " + rec + " --rate max"), 0);
  const auto d = decode(read_log(log));
  std::remove(rec.c_str());
  std::remove(log.c_str());
  const auto expect = oracle_ticks("ball", 5, 0.1);
  ASSERT_EQ(d.samples.size(), expect.size());
  for (std::size_t i = 0; i < expect.size(); ++i) ASSERT_EQ(d.samples[i].value, static_cast<double>(expect[i]));
  EXPECT_EQ(d.stats.sequence_jumps, 0U);
}

TEST(CanplayLog, RealTimePaceFollowsTheStreamClock) {
  const std::string log = tmp_path("rt.log");
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(canplay("--log " + log + " --seconds 0.3"), 0);
  const auto wall = std::chrono::steady_clock::now() - t0;
  std::remove(log.c_str());
  EXPECT_GE(wall, 280ms) << "real-time mode must not run ahead of the stream";
}

TEST(CanplayCli, RefusesBadArguments) {
  std::string out;
  EXPECT_NE(canplay("--log /dev/null --id 0x800 --count 1", &out), 0);
  EXPECT_NE(out.find("11-bit"), std::string::npos) << out;
  EXPECT_NE(canplay("--log /dev/null --fault bogus --count 1", &out), 0);
  EXPECT_NE(canplay("--count 1", &out), 0) << "needs --interface or --log";
  EXPECT_NE(canplay("--log /dev/null --rate max", &out), 0) << "unbounded simulation at max rate";
  EXPECT_NE(out.find("--seconds"), std::string::npos) << out;
  EXPECT_NE(canplay("--log /dev/null --ticks-file /nonexistent --rate max", &out), 0);
}

TEST(CanplayCli, NoCanOnThisKernelIsAClearError) {
  std::string why;
  if (torsion::testing::vcan_interface(why)) GTEST_SKIP() << "this kernel has CAN";
  std::string out;
  EXPECT_EQ(canplay("-i vcan0 --count 1", &out), 1);
  EXPECT_NE(out.find("PF_CAN"), std::string::npos) << out;
}

// ---------------------------------------------------------------- guest: canplay → vcan0 → plugin
json plugin_options(const std::string& ifname) {
  return json{{"interface", ifname},
              {"fd", true},
              {"can", {{"channels", json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ticks"}}})}}},
              {"channels", json::array({{{"name", "carrier"}}})}};
}

void play_and_receive(const std::string& ifname, const std::string& args, double seconds, const std::string& fault,
                      std::uint64_t seed) {
  auto module = torsion::daemon::pipeline::PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "socketcan");
  torsion::daemon::pipeline::SourceInstance src(module, "can0", plugin_options(ifname), "/sources/0/options");
  ASSERT_EQ(src.start(), TORSION_SOURCE_OK) << src.last_error();
  std::string out;
  // As fast as the bus allows: the plugin's 4 MiB socket queue holds the whole burst.
  ASSERT_EQ(canplay("-i " + ifname + " " + args + " --seconds " + std::to_string(seconds) + " --fault " + fault +
                        " --seed " + std::to_string(seed) + " --rate max --json",
                    &out),
            0)
      << out;
  std::vector<torsion_sample> got;
  torsion_sample buf[1024];
  for (;;) {
    std::size_t n = 0;
    const auto rc = src.read(buf, std::size(buf), n, 300);
    ASSERT_TRUE(rc == TORSION_SOURCE_OK || rc == TORSION_SOURCE_TIMEOUT) << src.last_error();
    if (n == 0) break;
    got.insert(got.end(), buf, buf + n);
  }
  const auto summary = json::parse(out.substr(out.find('{')));
  double static_speed = 0.0;
  const auto expect = oracle_ticks(fault, seed, seconds, &static_speed);
  ASSERT_EQ(got.size(), expect.size());
  EXPECT_EQ(summary["samples"].get<std::size_t>(), expect.size());
  torsion_source_stats st{};
  st.struct_size = sizeof st;
  ASSERT_EQ(src.stats(st), TORSION_SOURCE_OK);
  EXPECT_EQ(st.samples_lost, 0U);
  EXPECT_EQ(st.errors, 0U);
  torsion::encoder::IasFromTicks ias(torsion::encoder::EncoderConfig{});
  double mean = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].sequence, i);
    ASSERT_EQ(got[i].value, static_cast<double>(expect[i]));
    mean += ias.push_ticks(static_cast<std::uint32_t>(got[i].value)).speed_rad_s;
  }
  mean /= static_cast<double>(got.size());
  EXPECT_NEAR(mean, static_speed, 0.02 * static_speed);
  (void)src.stop();
}

TEST(CanplayOnVcan, ClassicStreamArrivesWhole) {
  TORSION_REQUIRE_VCAN(ifname);
  play_and_receive(ifname, "", 0.1, "inner", 11);
}

TEST(CanplayOnVcan, FdStreamArrivesWhole) {
  TORSION_REQUIRE_VCAN(ifname);
  play_and_receive(ifname, "--fd --brs", 0.1, "outer", 12);
}

}  // namespace
