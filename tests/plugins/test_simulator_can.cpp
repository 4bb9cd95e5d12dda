// SPDX-License-Identifier: Apache-2.0
// The simulator source's CAN output ("can" options), through the real loader: option problems with
// JSON pointers; the opening error on a host without CAN (this one) is reported and the daemon's
// pipeline keeps its other sources; and the frames, written as a candump -L log, decode with
// io::CanDecoder to exactly the samples the plugin delivered directly (bit for bit).
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "daemon/pipeline/plugin_loader.hpp"
#include "io/can_codec.hpp"
#include "pipeline_test_util.hpp"
#include "socketcan/frame_sink.hpp"

using torsion::daemon::pipeline::PluginError;
using torsion::daemon::pipeline::PluginModule;
using torsion::daemon::pipeline::SourceInstance;
using namespace torsion::daemon::pipeline::testing;
namespace pl = torsion::daemon::pipeline;
namespace io = torsion::io;
using namespace std::chrono_literals;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

SourceInstance make(const json& options) {
  return SourceInstance(PluginModule::load(TORSION_PLUGIN_BUILD_DIR, "simulator"), "sim", options,
                        "/sources/0/options", TORSION_SOURCE_DIR);
}

std::set<std::string> pointers_of(const PluginError& e) {
  std::set<std::string> p;
  for (const auto& x : e.problems()) p.insert(x.pointer);
  return p;
}

std::uint64_t counter(const SourceInstance& s, const std::string& name) {
  torsion_source_stats st{};
  EXPECT_EQ(s.stats(st), TORSION_SOURCE_OK);
  for (std::uint32_t i = 0; i < st.counter_count; ++i)
    if (name == st.counters[i].name) return st.counters[i].value;
  ADD_FAILURE() << "no counter " << name;
  return 0;
}

std::vector<torsion_sample> read_n(SourceInstance& s, std::size_t want, std::chrono::milliseconds timeout) {
  std::vector<torsion_sample> all;
  std::vector<torsion_sample> buf(4096);
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (all.size() < want && std::chrono::steady_clock::now() < end) {
    std::size_t n = 0;
    const std::int32_t rc = s.read(buf.data(), std::min(buf.size(), want - all.size()), n, 20);
    all.insert(all.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    if (rc != TORSION_SOURCE_OK && rc != TORSION_SOURCE_TIMEOUT) break;
  }
  return all;
}

fs::path temp_file(const std::string& tag) {
  return fs::temp_directory_path() / ("torsion-simcan-" + tag + "-" + std::to_string(::getpid()) + ".log");
}

// Can this host open a PF_CAN socket? (This one cannot: the kernel has no CAN.)
bool host_has_can(std::string& why) {
  const int fd = ::socket(PF_CAN, SOCK_RAW, 1 /* CAN_RAW */);
  if (fd < 0) {
    why = std::strerror(errno);
    return false;
  }
  ::close(fd);
  return true;
}

json sim_options(const json& can, bool emit_ias = false) {
  return {{"mode", "free_running"}, {"fault", "inner"}, {"seed", 3}, {"emit_ias", emit_ias}, {"can", can}};
}

// Decodes every line of a candump -L log; fails the test on a malformed line or a rejected frame.
std::vector<io::Sample> decode_log(const fs::path& path, const io::CanMapping& mapping, io::CanDecodeStats& stats) {
  io::CanDecoder dec(mapping);
  std::ifstream in(path);
  std::string line;
  std::vector<io::Sample> out;
  std::vector<io::Sample> buf(io::kCanMaxSamplesPerFrame);
  std::size_t lines = 0;
  while (std::getline(in, line)) {
    io::CanFrame f;
    EXPECT_TRUE(torsion::plugins::socketcan::parse_candump_line(line, f)) << line;
    const io::CanDecodeResult r = dec.decode(f, 0, buf);
    EXPECT_TRUE(r.accepted) << line << ": " << io::to_string(r.reason);
    out.insert(out.end(), buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(r.count));
    ++lines;
  }
  EXPECT_GT(lines, 0U) << path;
  stats = dec.stats();
  return out;
}

io::CanMapping mapping_of(const json& channels) {
  torsion::config::Problems problems;
  const json doc = {{"channels", channels}};
  torsion::config::ObjectReader r(doc, "", problems);
  io::CanMapping m;
  io::parse_can_mapping(r, m);
  EXPECT_TRUE(problems.empty());
  return m;
}

}  // namespace

// ---- options ----

TEST(SimulatorCan, OptionProblemsAreReportedWithPointers) {
  const json can = {{"deliver", "yes"},
                    {"batch_timeout_ms", 0.0},
                    {"queue_frames", 3},
                    {"bogus", 1},
                    {"channels", json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ias_f32"}},
                                              {{"id", "0x121"}, {"channel", 1}, {"payload", "ias_f32"}},
                                              {{"id", "0x122"}, {"channel", 2}, {"payload", "ticks"}},
                                              {{"id", "0xZZ"}, {"channel", 3}}})}};
  try {
    (void)make(sim_options(can));
    FAIL() << "accepted";
  } catch (const PluginError& e) {
    const auto p = pointers_of(e);
    const std::string c = "/sources/0/options/can";
    EXPECT_TRUE(p.count(c)) << e.what();  // neither interface nor log
    EXPECT_TRUE(p.count(c + "/deliver")) << e.what();
    EXPECT_TRUE(p.count(c + "/batch_timeout_ms")) << e.what();
    EXPECT_TRUE(p.count(c + "/queue_frames")) << e.what();
    EXPECT_TRUE(p.count(c + "/bogus")) << e.what();
    EXPECT_TRUE(p.count(c + "/channels/0/payload")) << e.what();  // channel 0 is edges
    EXPECT_TRUE(p.count(c + "/channels/1/channel")) << e.what();  // IAS without emit_ias
    EXPECT_TRUE(p.count(c + "/channels/2/channel")) << e.what();  // no channel 2
    EXPECT_TRUE(p.count(c + "/channels/3/id")) << e.what();       // from io::parse_can_mapping
  }
}

TEST(SimulatorCan, MoreOptionProblems) {
  const auto expect_problem = [](const json& options, const std::string& pointer) {
    try {
      (void)make(options);
      ADD_FAILURE() << "accepted " << options.dump();
    } catch (const PluginError& e) {
      EXPECT_TRUE(pointers_of(e).count(pointer)) << e.what();
    }
  };
  const json ticks = json::array({{{"id", 288}, {"channel", 0}}});
  expect_problem(sim_options({{"log", "/dev/null"}}), "/sources/0/options/can/channels");
  expect_problem(sim_options({{"log", "/dev/null"}, {"channels", json::array()}}), "/sources/0/options/can/channels");
  expect_problem(sim_options({{"interface", "an-interface-name-too-long"}, {"channels", ticks}}),
                 "/sources/0/options/can/interface");
  expect_problem(sim_options({{"log", "/dev/null"}, {"channels", ticks}, {"busy_timeout_ms", -1}}),
                 "/sources/0/options/can/busy_timeout_ms");
  expect_problem(sim_options(json::array()), "/sources/0/options/can");
  expect_problem(sim_options({{"log", "/dev/null"},
                              {"channels", json::array({{{"id", 288}, {"channel", 1}, {"payload", "ticks"}}})}},
                             true),
                 "/sources/0/options/can/channels/0/payload");
}

TEST(SimulatorCan, AnUnwritableLogIsAnIoErrorNamingTheFile) {
  try {
    (void)make(sim_options({{"log", "/nonexistent-dir/frames.log"}, {"channels", json::array({{{"id", 288}, {"channel", 0}}})}}));
    FAIL() << "accepted";
  } catch (const PluginError& e) {
    EXPECT_TRUE(e.problems().empty()) << "an I/O failure, not an option problem: " << e.what();
    EXPECT_NE(std::string(e.what()).find("E_IO"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/frames.log"), std::string::npos) << e.what();
  }
}

// ---- opening the interface on a host without CAN ----

TEST(SimulatorCan, OpeningFailureNamesTheInterfaceAndTheReason) {
  std::string why;
  const bool has_can = host_has_can(why);
  const json can = {{"interface", "vcan-none0"}, {"channels", json::array({{{"id", "0x120"}, {"channel", 0}}})}};
  try {
    (void)make(sim_options(can));
    FAIL() << "opened a CAN interface that does not exist";
  } catch (const PluginError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(e.problems().empty()) << "E_IO, not E_CONFIG (the options are valid): " << what;
    EXPECT_NE(what.find("E_IO"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot open CAN interface 'vcan-none0'"), std::string::npos) << what;
    if (!has_can) {
      EXPECT_NE(what.find(why), std::string::npos) << "expected the socket() error '" << why << "' in: " << what;
    } else {
      EXPECT_NE(what.find("no CAN interface"), std::string::npos) << what;
    }
  }
}

TEST(SimulatorCan, PipelineKeepsItsOtherSourceWhenTheCanOutputCannotOpen) {
  pl::PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;
  const json can = {{"interface", "vcan-none0"}, {"channels", json::array({{{"id", "0x120"}, {"channel", 0}}})}};
  cfg.sources = {source("sim_can", "simulator", sim_options(can)),
                 source("sim_plain", "simulator", {{"mode", "free_running"}, {"fault", "none"}})};
  cfg.channels = {channel("via_can", 0, pl::ChannelInput::encoder_ticks, 4096, 4096),
                  channel("plain", 1, pl::ChannelInput::encoder_ticks, 4096, 4096)};
  pl::Pipeline p(cfg, fake_factory());
  p.start();
  EXPECT_TRUE(wait_for(p, [](const pl::StatusSnapshot& s) { return find_channel(s, "plain").windows >= 3; }, 60s))
      << p.status().summary();
  const pl::StatusSnapshot s = p.status();
  p.stop();
  const pl::SourceStatus& bad = find_source(s, "sim_can");
  EXPECT_EQ(bad.state, pl::RunState::failed);
  EXPECT_NE(bad.last_error.find("cannot open CAN interface 'vcan-none0'"), std::string::npos) << bad.last_error;
  EXPECT_EQ(find_channel(s, "via_can").windows, 0U);
  EXPECT_NE(find_source(s, "sim_plain").state, pl::RunState::failed);
}

// ---- the frames, via the candump log ----

struct LogCase {
  const char* name;
  json channels;
  bool partial_frames;  // the layout can hold a partial frame at a chunk end (not 1-sample frames)
};
void PrintTo(const LogCase& c, std::ostream* os) { *os << c.name; }

class SimulatorCanLog : public ::testing::TestWithParam<LogCase> {};

// The decoded CAN stream equals the directly delivered one: n_i = latch_i − latch_(i−1) for every
// edge after the first, with the same sequence; IAS with the same index and the value as the
// payload represents it (f32: the float; i16: scaled and rounded).
TEST_P(SimulatorCanLog, DecodedFramesEqualTheDirectSamplesBitForBit) {
  const fs::path log = temp_file(GetParam().name);
  const json channels = GetParam().channels;
  const json can = {{"log", log.string()}, {"channels", channels}};
  io::CanMapping mapping = mapping_of(channels);
  std::vector<torsion_sample> direct;
  std::uint64_t sent = 0;
  {
    SourceInstance s = make(sim_options(can, true));
    ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
    direct = read_n(s, 60000, 30s);
    ASSERT_EQ(s.stop(), TORSION_SOURCE_OK);  // flushes the partial frames, drains the queue
    sent = counter(s, "can_frames_sent");
    EXPECT_EQ(counter(s, "can_batch_flushes") > 0, GetParam().partial_frames);
    EXPECT_EQ(counter(s, "can_queue_overrun") + counter(s, "can_send_error") + counter(s, "can_discarded_at_stop"), 0U);
  }
  ASSERT_EQ(direct.size(), 60000U);
  io::CanDecodeStats stats;
  const std::vector<io::Sample> decoded = decode_log(log, mapping, stats);
  fs::remove(log);
  EXPECT_EQ(stats.frames_ok, sent);
  EXPECT_EQ(stats.rejected_total(), 0U);
  EXPECT_EQ(stats.sequence_jumps, 0U);
  EXPECT_EQ(stats.latch_mismatches, 0U);

  std::map<std::uint64_t, double> ticks, ias;  // by sequence
  for (const auto& x : decoded) (x.channel == 0 ? ticks : ias)[x.index] = x.value;
  const io::CanChannelMap* ias_map = nullptr;
  const io::CanChannelMap* tick_map = nullptr;
  for (const auto& m : mapping.channels) (m.channel == 1 ? ias_map : tick_map) = &m;
  std::size_t compared_ticks = 0, compared_ias = 0;
  bool have_prev = false;
  std::uint32_t prev_latch = 0;
  for (const auto& x : direct) {
    if (x.channel == 0 && tick_map != nullptr) {
      const auto latch = static_cast<std::uint32_t>(x.value);
      if (have_prev) {
        const auto it = ticks.find(x.sequence);
        ASSERT_NE(it, ticks.end()) << "edge " << x.sequence << " missing on CAN";
        ASSERT_EQ(it->second, static_cast<double>(static_cast<std::uint32_t>(latch - prev_latch))) << "edge " << x.sequence;
        ++compared_ticks;
      } else {
        EXPECT_EQ(ticks.count(x.sequence), 0U) << "the first edge (counted from the counter start) is not sent";
      }
      have_prev = true;
      prev_latch = latch;
    } else if (x.channel == 1 && ias_map != nullptr) {
      const auto it = ias.find(x.sequence);
      ASSERT_NE(it, ias.end()) << "IAS sample " << x.sequence << " missing on CAN";
      if (ias_map->payload == io::CanPayload::ias_f32) {
        ASSERT_EQ(it->second, static_cast<double>(static_cast<float>(x.value))) << x.sequence;
      } else {
        const double raw = std::round((x.value - ias_map->offset_rad_s) / ias_map->scale_rad_s);
        ASSERT_EQ(it->second, ias_map->offset_rad_s + ias_map->scale_rad_s * raw) << x.sequence;
      }
      ++compared_ias;
    }
  }
  if (tick_map != nullptr) {
    EXPECT_GT(compared_ticks, 10000U);
  }
  if (ias_map != nullptr) {
    EXPECT_GT(compared_ias, 1000U);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Layouts, SimulatorCanLog,
    ::testing::Values(
        LogCase{"fd", json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ticks"}, {"fd", true}},
                                   {{"id", "0x121"}, {"channel", 1}, {"payload", "ias_f32"}, {"fd", true}}}), true},
        LogCase{"classic", json::array({{{"id", "0x120"}, {"channel", 0}, {"payload", "ticks"}},
                                        {{"id", "0x121"}, {"channel", 1}, {"payload", "ias_i16"}, {"scale_rad_s", 1e-3}}}), true},
        LogCase{"ias_only", json::array({{{"id", "0x18FF0001"}, {"extended", true}, {"channel", 1}, {"payload", "ias_f32"}}}), false}),
    [](const ::testing::TestParamInfo<LogCase>& i) { return std::string(i.param.name); });

// deliver: false — nothing reaches the host, the frames still go out.
TEST(SimulatorCan, DeliverFalseSendsOnlyOnCan) {
  const fs::path log = temp_file("nodeliver");
  const json can = {{"log", log.string()}, {"deliver", false}, {"channels", json::array({{{"id", "0x120"}, {"channel", 0}}})}};
  SourceInstance s = make(sim_options(can));
  ASSERT_EQ(s.channels().size(), 1U);  // still declared: the channel the CAN id carries
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  EXPECT_TRUE(read_n(s, 1, 300ms).empty());
  ASSERT_EQ(s.stop(), TORSION_SOURCE_OK);
  EXPECT_GT(counter(s, "can_frames_sent"), 100U);
  EXPECT_EQ(counter(s, "samples_generated"), 0U);
  io::CanDecodeStats stats;
  const auto decoded = decode_log(log, mapping_of(can["channels"]), stats);
  fs::remove(log);
  EXPECT_EQ(stats.frames_ok, counter(s, "can_frames_sent"));
  EXPECT_GT(decoded.size(), 400U);
}

// Realtime with a slow encoder (8 lines: ~35 edges/s, an FD frame holds 50): without the batching
// timeout no frame would leave in the first second; with it, the CAN stream trails the direct
// one by at most one model chunk (12.8 ms) + the timeout.
TEST(SimulatorCan, PartialFramesLeaveOnTheBatchingTimeout) {
  const fs::path log = temp_file("timeout");
  const json can = {{"log", log.string()}, {"batch_timeout_ms", 5},
                    {"channels", json::array({{{"id", "0x120"}, {"channel", 0}, {"fd", true}}})}};
  json o = {{"mode", "realtime"}, {"fault", "none"}, {"encoder", {{"lines_per_rev", 8}}}, {"can", can}};
  SourceInstance s = make(o);
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  const auto direct = read_n(s, 30, 3s);
  ASSERT_EQ(direct.size(), 30U);
  std::this_thread::sleep_for(50ms);  // one chunk + the timeout + the sender's poll, with margin
  const std::uint64_t flushes = counter(s, "can_batch_flushes");
  io::CanDecodeStats stats;
  const auto decoded = decode_log(log, mapping_of(can["channels"]), stats);  // while running
  ASSERT_EQ(s.stop(), TORSION_SOURCE_OK);
  fs::remove(log);
  EXPECT_GT(flushes, 5U);
  ASSERT_FALSE(decoded.empty());
  EXPECT_GE(decoded.back().index, direct.back().sequence) << "CAN lags the direct stream by more than the bound";
}

// The CAN counters are in the daemon's status, next to the plugin's others (loss counters among
// the drops, error and information counters among the counters).
std::uint64_t status_counter(const pl::SourceStatus& s, const std::string& name, bool& found) {
  found = false;
  for (const auto* list : {&s.drops, &s.counters})
    for (const auto& d : *list)
      if (d.reason == name) {
        found = true;
        return d.count;
      }
  return 0;
}

TEST(SimulatorCan, CountersAreVisibleInThePipelineStatus) {
  const fs::path log = temp_file("status");
  pl::PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;
  const json can = {{"log", log.string()}, {"channels", json::array({{{"id", "0x120"}, {"channel", 0}, {"fd", true}}})}};
  cfg.sources = {source("sim", "simulator", sim_options(can))};
  cfg.channels = {channel("carrier", 0, pl::ChannelInput::encoder_ticks, 4096, 4096)};
  pl::Pipeline p(cfg, fake_factory());
  p.start();
  EXPECT_TRUE(wait_for(p,
                       [](const pl::StatusSnapshot& s) {
                         bool found = false;
                         return status_counter(find_source(s, "sim"), "can_frames_sent", found) > 100;
                       },
                       30s))
      << p.status().summary();
  const auto st = p.status();
  p.stop();
  fs::remove(log);
  for (const char* name : {"can_batch_flushes", "can_queue_overrun", "can_bus_busy", "can_interface_down",
                           "can_send_error", "can_discarded_at_stop"}) {
    bool found = false;
    const std::uint64_t v = status_counter(find_source(st, "sim"), name, found);
    EXPECT_TRUE(found) << name;
    if (std::string(name) != "can_batch_flushes") {
      EXPECT_EQ(v, 0U) << name;
    }
  }
  // Frames are not host samples: the CAN counters (kind error/info) are no source drops.
  std::uint64_t source_drops = 0;
  std::string drops;
  for (const auto& d : find_source(st, "sim").drops) {
    source_drops += d.count;
    drops += " " + d.reason + "=" + std::to_string(d.count);
  }
  EXPECT_EQ(source_drops, 0U) << drops;
}
