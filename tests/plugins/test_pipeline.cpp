// SPDX-License-Identifier: Apache-2.0
// The pipeline's threading, containment and accounting, through the real loader and real modules
// (tests/plugins/modules), with a stand-in for the diagnostic chain.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include "config/json_reader.hpp"
#include "pipeline_test_util.hpp"
#include "source/plugin.hpp"

using namespace torsion::daemon::pipeline;
using namespace torsion::daemon::pipeline::testing;
using namespace std::chrono_literals;

namespace {

PipelineConfig base_config() {
  PipelineConfig cfg;
  cfg.plugin_dir = TORSION_TEST_PLUGIN_DIR;
  cfg.timing.stall_after = 300ms;
  cfg.timing.stop_grace = 1000ms;
  cfg.timing.read_timeout_ms = 20;
  return cfg;
}

}  // namespace

TEST(Pipeline, BrokenSourcesAreContainedAndReported) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("good", "test_good", {{"rate_hz", 20000.0}, {"ias", true}}),
                 source("abi", "test_bad_abi"), source("throws", "test_throw"), source("missing", "nope"),
                 source("silent", "test_stall")};
  cfg.channels = {channel("good_ch", 0, ChannelInput::ias, 1024, 512), channel("abi_ch", 1, ChannelInput::ias, 1024, 512),
                  channel("throw_ch", 2, ChannelInput::ias, 1024, 512), channel("missing_ch", 3, ChannelInput::ias, 1024, 512),
                  channel("silent_ch", 4, ChannelInput::ias, 1024, 512)};
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) {
    const auto& silent = find_source(s, "silent");
    const auto& good = find_channel(s, "good_ch");
    // the rate is measured over ~1 s periods
    return silent.state == RunState::stalled && good.windows >= 20 && find_source(s, "good").input_rate_hz > 0;
  }, 5s));
  const StatusSnapshot s = p.status();
  for (const char* name : {"abi", "throws", "missing"}) {
    const SourceStatus& src = find_source(s, name);
    EXPECT_EQ(src.state, RunState::failed) << name;
    EXPECT_FALSE(src.last_error.empty()) << name;
  }
  EXPECT_NE(find_source(s, "abi").last_error.find("ABI version mismatch"), std::string::npos);
  EXPECT_NE(find_source(s, "throws").last_error.find("constructor always throws"), std::string::npos);
  EXPECT_NE(find_source(s, "missing").last_error.find("no such file"), std::string::npos);
  EXPECT_EQ(find_channel(s, "abi_ch").state, RunState::failed);
  EXPECT_EQ(find_source(s, "silent").stalls, 1U);
  EXPECT_EQ(find_channel(s, "good_ch").state, RunState::running);
  EXPECT_NEAR(find_source(s, "good").input_rate_hz, 20000.0, 3000.0);
  // The good channel keeps producing results.
  std::size_t records = 0;
  AnalysisRecord r;
  while (p.results().try_pop(r)) {
    EXPECT_STREQ(r.channel_name.data(), "good_ch");
    ++records;
  }
  EXPECT_GT(records, 0U);
  const std::uint64_t before = find_channel(p.status(), "good_ch").windows;
  std::this_thread::sleep_for(200ms);
  EXPECT_GT(find_channel(p.status(), "good_ch").windows, before);
  p.stop();
}

// A plugin's counters reach Status by what they count: losses with the host's drops, information
// (and errors) beside them, so that drops add up to what was lost.
TEST(Pipeline, PluginCountersAreSortedIntoDropsAndCounters) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("good", "test_good", {{"rate_hz", 20000.0}, {"ias", true}})};
  cfg.channels = {channel("c", 0, ChannelInput::ias, 1024, 512)};
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) { return drop(find_source(s, "good").counters, "test_reads") > 2; }, 5s));
  const SourceStatus src = find_source(p.status(), "good");
  p.stop();
  auto has = [](const std::vector<DropCount>& v, const std::string& reason) {
    return std::any_of(v.begin(), v.end(), [&](const DropCount& d) { return d.reason == reason; });
  };
  EXPECT_TRUE(has(src.drops, "test_gap"));          // Kind::loss
  EXPECT_TRUE(has(src.drops, "unrouted_channel"));  // the host's own
  EXPECT_FALSE(has(src.drops, "test_reads"));       // Kind::info
  EXPECT_FALSE(has(src.counters, "test_gap"));
}

// The stats struct grew counter_kinds within ABI version 1: a host that passes the shorter struct
// still gets its counters (without kinds), one that passes less is refused.
TEST(Pipeline, CounterKindsAreWrittenOnlyWhenTheHostsStructHasThem) {
  torsion::source::CounterSet set;
  (void)set.add("lost", torsion::source::CounterSet::Kind::loss);
  (void)set.add("seen", torsion::source::CounterSet::Kind::info);
  torsion_source_stats full{};
  full.struct_size = sizeof full;
  set.fill(full);
  EXPECT_EQ(full.counter_kinds[0], TORSION_COUNTER_LOSS);
  EXPECT_EQ(full.counter_kinds[1], TORSION_COUNTER_INFO);
  torsion_source_stats old{};
  old.struct_size = offsetof(torsion_source_stats, counter_kinds);
  old.counter_kinds[1] = 0xAB;  // beyond what an old host owns: must stay untouched
  set.fill(old);
  EXPECT_EQ(old.counter_count, 2U);
  EXPECT_EQ(old.counter_kinds[1], 0xAB);
}

TEST(Pipeline, ThrowingReadDisablesOnlyThatSource) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("flaky", "test_good", {{"rate_hz", 10000.0}, {"ias", true}, {"throw_after_reads", 5}}),
                 source("steady", "test_good", {{"rate_hz", 10000.0}, {"ias", true}})};
  cfg.channels = {channel("a", 0, ChannelInput::ias, 256, 128), channel("b", 1, ChannelInput::ias, 256, 128)};
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) { return find_source(s, "flaky").state == RunState::failed; }, 3s));
  const std::uint64_t w0 = find_channel(p.status(), "b").windows;
  std::this_thread::sleep_for(300ms);
  const StatusSnapshot s = p.status();
  EXPECT_GT(find_channel(s, "b").windows, w0);
  EXPECT_EQ(find_source(s, "steady").state, RunState::running);
  EXPECT_NE(find_source(s, "flaky").last_error.find("injected failure"), std::string::npos);
  EXPECT_EQ(find_source(s, "flaky").errors, 1U);
}

TEST(Pipeline, OptionProblemsAreOneConfigError) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("a", "test_good", {{"rate_hz", -5.0}}), source("b", "test_good", {{"unknown_key", 1}})};
  cfg.sources[1].options_pointer = "/sources/1/options";
  cfg.channels = {channel("x", 0, ChannelInput::ias, 256, 128)};
  try {
    Pipeline p(cfg, fake_factory());
    FAIL() << "expected ConfigError";
  } catch (const torsion::config::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 2U) << e.what();
    EXPECT_EQ(e.problems()[0].pointer, "/sources/0/options/rate_hz");
    EXPECT_EQ(e.problems()[1].pointer, "/sources/1/options/unknown_key");
  }
}

TEST(Pipeline, ChannelsAreCheckedAgainstTheSource) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("s", "test_good", {{"channels", 2}})};  // latch channels
  cfg.channels = {channel("wrong_kind", 0, ChannelInput::ias, 256, 128, 0),
                  channel("no_such", 0, ChannelInput::encoder_ticks, 256, 128, 5),
                  channel("ok", 0, ChannelInput::encoder_ticks, 256, 128, 1),
                  channel("twice", 0, ChannelInput::encoder_ticks, 256, 128, 1)};
  try {
    Pipeline p(cfg, fake_factory());
    FAIL() << "expected ConfigError";
  } catch (const torsion::config::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 3U) << e.what();
    EXPECT_EQ(e.problems()[0].pointer, "/channels/0/input");
    EXPECT_EQ(e.problems()[1].pointer, "/channels/1/source_channel");
    EXPECT_EQ(e.problems()[2].pointer, "/channels/3/source_channel");
  }
}

TEST(Pipeline, EncoderLatchesBecomeIasAndEveryWindowIsAccounted) {
  // test_good latches advance 16000 counts per edge: f/(R n) = 80e6/(5000*16000) = 1 rev/s.
  constexpr std::uint64_t kTotal = 100000;
  PipelineConfig cfg = base_config();
  cfg.sources = {source("enc", "test_good", {{"total", kTotal}})};
  cfg.channels = {channel("carrier", 0, ChannelInput::encoder_ticks, 5000, 2500)};
  cfg.channels[0].ring.capacity = 1 << 18;  // holds the whole stream: nothing may be lost
  cfg.channels[0].ring.overrun = torsion::io::OverrunPolicy::drop_newest;
  cfg.timing.result_ring_capacity = 64;  // holds every window of the stream
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) {
    return find_source(s, "enc").state == RunState::finished && find_channel(s, "carrier").ring_fill == 0.0;
  }, 5s));
  std::this_thread::sleep_for(50ms);
  const StatusSnapshot s = p.status();
  const ChannelStatus& c = find_channel(s, "carrier");
  EXPECT_EQ(c.samples, kTotal);
  EXPECT_EQ(s.total_drops(), 0U);
  // The first latch is the reference: kTotal - 1 IAS samples; windows of 5000, hop 2500.
  const std::uint64_t ias = kTotal - 1;
  const std::uint64_t expected_windows = (ias - 5000) / 2500 + 1;
  EXPECT_EQ(c.windows, expected_windows);
  EXPECT_EQ(c.windows_skipped, 0U);
  AnalysisRecord r;
  std::uint64_t n = 0;
  while (p.results().try_pop(r)) {
    ++n;
    EXPECT_EQ(r.window_index, n);
    EXPECT_NEAR(r.mean_speed_rad_s, 2.0 * std::numbers::pi, 1e-5);  // float windows
    EXPECT_NEAR(r.revolutions, 1.0, 1e-12);
  }
  EXPECT_EQ(n, expected_windows);
}

// Lost edges in the latch form: the latch after each loss spans lost+1 lines, so it is time only;
// the angle advances once per lost line (no encoder_missing_edge), and the window scheduler sees
// a gap of lost+1 samples.
TEST(Pipeline, EncoderLatchLossIsCountedOnce) {
  constexpr std::uint64_t kTotal = 100000, kEvery = 20000, kLost = 7;
  PipelineConfig cfg = base_config();
  cfg.sources = {source("enc", "test_good", {{"total", kTotal}, {"lose_every", kEvery}, {"lose_count", kLost}})};
  cfg.channels = {channel("carrier", 0, ChannelInput::encoder_ticks, 5000, 2500)};
  cfg.channels[0].ring.capacity = 1 << 18;
  cfg.channels[0].ring.overrun = torsion::io::OverrunPolicy::drop_newest;
  cfg.timing.result_ring_capacity = 64;
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) {
    return find_source(s, "enc").state == RunState::finished && find_channel(s, "carrier").ring_fill == 0.0;
  }, 5s));
  std::this_thread::sleep_for(50ms);
  const StatusSnapshot s = p.status();
  const ChannelStatus& c = find_channel(s, "carrier");
  constexpr std::uint64_t kEvents = kTotal / kEvery;  // the last one ends the stream: no gap seen
  EXPECT_EQ(c.samples, kTotal - kEvents * kLost);
  EXPECT_EQ(drop(c.drops, "sequence_gap"), (kEvents - 1) * kLost);
  EXPECT_EQ(drop(c.drops, "encoder_missing_edge"), 0U);
  EXPECT_EQ(drop(c.drops, "encoder_outlier"), 0U);
  EXPECT_EQ(c.gaps, kEvents - 1);
  EXPECT_EQ(c.lost_samples, (kEvents - 1) * (kLost + 1));
  AnalysisRecord r;
  std::uint64_t n = 0;
  while (p.results().try_pop(r)) {
    ++n;
    EXPECT_NEAR(r.mean_speed_rad_s, 2.0 * std::numbers::pi, 1e-5);
    EXPECT_NEAR(r.revolutions, 1.0, 1e-12);
    // Angle indices stay aligned with the edge sequence: a window of 5000 consecutive lines.
    EXPECT_EQ(r.last_sample_index - r.first_sample_index, 4999U);
  }
  EXPECT_EQ(n, c.windows);
  EXPECT_GT(n, 20U);
}

// Status reports an input rate before the first full 1 s rate period is over.
TEST(Pipeline, InputRateIsReportedWithinTheFirstSecond) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("good", "test_good", {{"rate_hz", 20000.0}, {"ias", true}})};
  cfg.channels = {channel("c", 0, ChannelInput::ias, 1024, 512)};
  Pipeline p(cfg, fake_factory());
  const auto t0 = std::chrono::steady_clock::now();
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) {
    return find_source(s, "good").input_rate_hz > 0 && find_channel(s, "c").input_rate_hz > 0;
  }, 5s));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 900ms);
  const StatusSnapshot s = p.status();
  EXPECT_NEAR(find_source(s, "good").input_rate_hz, 20000.0, 6000.0);
  EXPECT_NEAR(find_channel(s, "c").input_rate_hz, 20000.0, 6000.0);
  p.stop();
}

TEST(Pipeline, ForcedRingOverrunIsCountedNeverSilent) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("fast", "test_good", {{"ias", true}, {"total", 400000}})};  // as fast as it is read
  cfg.channels = {channel("slow", 0, ChannelInput::ias, 1024, 1024)};
  cfg.channels[0].ring.capacity = 4096;
  cfg.channels[0].ring.overrun = torsion::io::OverrunPolicy::drop_oldest;
  Pipeline p(cfg, fake_factory(2ms));  // the analysis cannot keep up
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) { return find_source(s, "fast").state == RunState::finished; }, 10s));
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) { return find_channel(s, "slow").ring_fill == 0.0; }, 10s));
  p.stop();
  const StatusSnapshot s = p.status();
  const ChannelStatus& c = find_channel(s, "slow");
  const std::uint64_t evicted = drop(c.drops, "ring_overrun_oldest") + drop(c.drops, "ring_overrun_newest");
  EXPECT_GT(evicted, 0U);
  EXPECT_EQ(c.samples, 400000U);
  EXPECT_GE(s.total_drops(), evicted);
  // Evictions show as index gaps to the window scheduler (skip policy: windows skipped).
  EXPECT_GT(c.gaps, 0U);
  // Evictions show up downstream as lost samples inside index gaps — all but those before the
  // first sample the analysis saw, which no gap can reveal.
  EXPECT_GT(c.lost_samples, 0U);
  EXPECT_LE(c.lost_samples, evicted);
}

TEST(Pipeline, ProgressAdvancesWhileIdle) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("silent", "test_stall")};
  cfg.channels = {channel("c", 0, ChannelInput::ias, 256, 128)};
  Pipeline p(cfg, fake_factory());
  p.start();
  const std::uint64_t a = p.progress();
  std::this_thread::sleep_for(100ms);
  EXPECT_GT(p.progress(), a);
  p.stop();
  const std::uint64_t b = p.progress();
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(p.progress(), b);  // stopped threads do not progress
}

TEST(Pipeline, FullResultRingIsCounted) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("enc", "test_good", {{"total", 50000}, {"ias", true}})};
  cfg.channels = {channel("c", 0, ChannelInput::ias, 1000, 1000)};
  cfg.channels[0].ring.capacity = 1 << 16;
  cfg.timing.result_ring_capacity = 4;  // nobody drains it in this test
  Pipeline p(cfg, fake_factory());
  p.start();
  ASSERT_TRUE(wait_for(p, [](const StatusSnapshot& s) { return find_channel(s, "c").windows == 50; }, 5s));
  const StatusSnapshot s = p.status();
  EXPECT_EQ(drop(find_channel(s, "c").drops, "result_ring_full"), 46U);
  EXPECT_EQ(s.total_drops(), 46U);
  std::size_t n = 0;
  AnalysisRecord r;
  while (p.results().try_pop(r)) ++n;
  EXPECT_EQ(n, 4U);
}

// Issue 13, item 3c: 2^24 lines per revolution at an 80 MHz counter made a daemon that said
// ready and then made no windows. More edges per second than half the counter clock is refused
// up front, at the channel's encoder block.
TEST(Pipeline, Issue13EdgeRateAboveHalfTheCounterClockIsRefused) {
  PipelineConfig cfg = base_config();
  cfg.sources = {source("fast", "test_good", {{"rate_hz", 5e7}, {"ias", false}})};
  cfg.channels = {channel("fast_ch", 0, ChannelInput::encoder_ticks, 1024, 512)};
  cfg.channels[0].encoder.counter_clock_hz = 80e6;
  cfg.channels[0].encoder.lines_per_rev = 5000;
  try {
    Pipeline p(cfg, fake_factory());
    ADD_FAILURE() << "a source delivering 5e7 edges/s to an 80 MHz counter was accepted";
  } catch (const torsion::config::ConfigError& e) {
    ASSERT_EQ(e.problems().size(), 1u) << e.what();
    EXPECT_EQ(e.problems()[0].pointer, "/channels/0/encoder/counter_clock_hz");
    EXPECT_NE(std::string(e.what()).find("delivers 5e+07 edges/s, more than half the counter clock (8e+07 Hz)"),
              std::string::npos)
        << e.what();
  }
  cfg.sources[0].options["rate_hz"] = 3e7;  // 2.7 counts per edge: accepted
  EXPECT_NO_THROW(Pipeline(cfg, fake_factory()));
}
