// SPDX-License-Identifier: Apache-2.0
// The plugin loader and the C ABI wrapper, through real modules (tests/plugins/modules).
#include <gtest/gtest.h>

#include <chrono>
#include <vector>

#include "daemon/pipeline/plugin_loader.hpp"
#include "source/plugin.hpp"

using torsion::daemon::pipeline::PluginError;
using torsion::daemon::pipeline::PluginModule;
using torsion::daemon::pipeline::SourceInstance;

namespace {

const std::string kDir = TORSION_TEST_PLUGIN_DIR;

std::string load_error(const std::string& name) {
  try {
    (void)PluginModule::load(kDir, name);
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

SourceInstance make(const std::string& name, const nlohmann::json& options) {
  return SourceInstance(PluginModule::load(kDir, name), "src0", options, "/sources/0/options");
}

}  // namespace

TEST(PluginLoader, LoadsGoodModuleAndChecksTable) {
  auto m = PluginModule::load(kDir, "test_good");
  EXPECT_EQ(m->api().abi_version, TORSION_SOURCE_ABI_VERSION);
  EXPECT_STREQ(m->api().name, "test_good");
  EXPECT_EQ(m->path(), kDir + "/libtorsion-source-test_good.so");
}

TEST(PluginLoader, RefusesWrongAbiBeforeCallingIt) {
  EXPECT_NE(load_error("test_bad_abi").find("ABI version mismatch: host 1, plugin 999"), std::string::npos)
      << load_error("test_bad_abi");
}

TEST(PluginLoader, RefusesModuleWithoutEntryPoint) {
  EXPECT_NE(load_error("test_no_entry").find("no symbol torsion_source_entry"), std::string::npos);
}

TEST(PluginLoader, MissingModuleNamesPathAndDir) {
  const std::string e = load_error("does_not_exist");
  EXPECT_NE(e.find("libtorsion-source-does_not_exist.so"), std::string::npos) << e;
  EXPECT_NE(e.find("no such file"), std::string::npos) << e;
}

TEST(PluginLoader, RefusesPathInName) {
  EXPECT_NE(load_error("../x").find("invalid plugin name"), std::string::npos);
}

TEST(PluginLoader, DefaultDirIsBuildTreeForBuildTreeBinaries) {
  EXPECT_EQ(torsion::daemon::pipeline::default_plugin_dir(), std::string(TORSION_PLUGIN_BUILD_DIR));
}

TEST(SourceAbi, OptionProblemsComeBackWithPrefixedPointers) {
  try {
    (void)make("test_good", {{"rate_hz", -1.0}, {"bogus", 1}, {"channels", 99}});
    FAIL() << "create should fail";
  } catch (const PluginError& e) {
    std::vector<std::string> pointers;
    for (const auto& p : e.problems()) pointers.push_back(p.pointer);
    EXPECT_EQ(e.problems().size(), 3U) << e.what();
    EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/sources/0/options/rate_hz"), pointers.end()) << e.what();
    EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/sources/0/options/bogus"), pointers.end()) << e.what();
    EXPECT_NE(std::find(pointers.begin(), pointers.end(), "/sources/0/options/channels"), pointers.end()) << e.what();
    EXPECT_NE(std::string(e.what()).find("E_CONFIG"), std::string::npos);
  }
}

TEST(SourceAbi, ThrowingConstructorIsContained) {
  try {
    (void)make("test_throw", nlohmann::json::object());
    FAIL() << "create should fail";
  } catch (const PluginError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("E_INTERNAL"), std::string::npos) << w;
    EXPECT_NE(w.find("constructor always throws"), std::string::npos) << w;
  }
}

TEST(SourceAbi, LifecycleAndFiniteStream) {
  SourceInstance s = make("test_good", {{"total", 1000}, {"channels", 2}});
  ASSERT_EQ(s.channels().size(), 2U);
  EXPECT_EQ(s.channels()[1].name, "ch1");
  EXPECT_EQ(s.channels()[0].kind, TORSION_CHANNEL_ENCODER_LATCH);
  EXPECT_EQ(s.channels()[0].lines_per_rev, 5000U);

  std::vector<torsion_sample> buf(300);
  std::size_t n = 0;
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 0), TORSION_SOURCE_E_STATE);  // not started
  EXPECT_NE(s.last_error().find("not allowed in state configured"), std::string::npos);
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  EXPECT_EQ(s.start(), TORSION_SOURCE_E_STATE);
  EXPECT_EQ(s.read(buf.data(), 0, n, 0), TORSION_SOURCE_E_ARGUMENT);

  std::uint64_t total = 0;
  std::vector<std::uint64_t> next_seq(2, 0);
  std::int32_t rc = TORSION_SOURCE_OK;
  while (rc == TORSION_SOURCE_OK) {
    rc = s.read(buf.data(), buf.size(), n, 10);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_LT(buf[i].channel, 2U);
      EXPECT_EQ(buf[i].sequence, next_seq[buf[i].channel]++);
    }
    total += n;
  }
  EXPECT_EQ(rc, TORSION_SOURCE_END_OF_STREAM);
  EXPECT_EQ(total, 2000U);
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 10), TORSION_SOURCE_END_OF_STREAM);
  EXPECT_EQ(n, 0U);

  torsion_source_stats st{};
  ASSERT_EQ(s.stats(st), TORSION_SOURCE_OK);
  EXPECT_EQ(st.samples_out, 2000U);
  ASSERT_EQ(st.counter_count, 2U);
  EXPECT_STREQ(st.counters[0].name, "test_gap");
  EXPECT_STREQ(st.counters[1].name, "test_reads");
  EXPECT_EQ(st.counter_kinds[0], TORSION_COUNTER_LOSS);
  EXPECT_EQ(st.counter_kinds[1], TORSION_COUNTER_INFO);

  EXPECT_EQ(s.stop(), TORSION_SOURCE_OK);
  EXPECT_EQ(s.stop(), TORSION_SOURCE_E_STATE);
  EXPECT_EQ(s.start(), TORSION_SOURCE_OK);  // restart from STOPPED is allowed
}

TEST(SourceAbi, ThrowInReadBecomesInternalError) {
  SourceInstance s = make("test_good", {{"throw_after_reads", 2}});
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  std::vector<torsion_sample> buf(16);
  std::size_t n = 0;
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 0), TORSION_SOURCE_OK);
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 0), TORSION_SOURCE_OK);
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 0), TORSION_SOURCE_E_INTERNAL);
  EXPECT_EQ(n, 0U);
  EXPECT_NE(s.last_error().find("injected failure"), std::string::npos);
}

TEST(SourceAbi, StallingSourceHonoursTimeout) {
  SourceInstance s = make("test_stall", nlohmann::json::object());
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  std::vector<torsion_sample> buf(16);
  std::size_t n = 1;
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(s.read(buf.data(), buf.size(), n, 50), TORSION_SOURCE_TIMEOUT);
  EXPECT_EQ(n, 0U);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(45));
}

TEST(SourceAbi, PacedSourceFollowsWallClock) {
  SourceInstance s = make("test_good", {{"rate_hz", 2000.0}});
  ASSERT_EQ(s.start(), TORSION_SOURCE_OK);
  std::vector<torsion_sample> buf(256);
  std::uint64_t total = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(300)) {
    std::size_t n = 0;
    (void)s.read(buf.data(), buf.size(), n, 20);
    total += n;
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NEAR(static_cast<double>(total) / secs, 2000.0, 300.0);
}
