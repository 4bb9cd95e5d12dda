// SPDX-License-Identifier: Apache-2.0
// The torsiond executable's command line: --help, --version, bad flags, --check-config output and
// exit codes, and a bad --config refusing to start. Runs the real binary.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "process.hpp"

using nlohmann::json;
using torsion::test::run;
using torsion::test::TempDir;
using torsion::test::write_file;

namespace {

const std::string kTorsiond = TORSIOND_PATH;
const std::string kShipped = std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json";

json shipped() {
  std::ifstream in(kShipped);
  return json::parse(in);
}

// The problem lines of --check-config's stderr ("FILE: ..."); log lines (plugin warnings) are not.
std::vector<std::string> lines(const std::string& text, const std::string& file) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string line; std::getline(s, line);)
    if (line.rfind(file + ": ", 0) == 0) out.push_back(line);
  return out;
}

bool contains(const std::string& text, const std::string& needle) { return text.find(needle) != std::string::npos; }

}  // namespace

TEST(TorsiondCli, HelpListsEveryOptionAndExitsZero) {
  const auto r = run({kTorsiond, "--help"});
  EXPECT_EQ(r.status, 0) << r.err;
  for (const char* opt : {"--config", "--log-level", "--check-config", "--version", "--help", "Exit status"})
    EXPECT_TRUE(contains(r.out, opt)) << opt << " missing from:\n" << r.out;
  EXPECT_TRUE(contains(r.out, "torsion/torsiond.json")) << "the default config path is shown";
}

TEST(TorsiondCli, VersionExitsZero) {
  const auto r = run({kTorsiond, "--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(contains(r.out, std::string("torsiond ") + TORSION_VERSION)) << r.out;
  EXPECT_TRUE(contains(r.out, "parts: pipeline yes, dds publisher yes")) << r.out;
}

TEST(TorsiondCli, UnknownFlagIsAUsageError) {
  const auto r = run({kTorsiond, "--no-such-flag"});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "--no-such-flag")) << r.err;
}

TEST(TorsiondCli, BadLogLevelIsAUsageError) {
  const auto r = run({kTorsiond, "--log-level", "loud", "--check-config", kShipped});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "loud")) << r.err;
}

TEST(TorsiondCli, CheckConfigMissingArgumentIsAUsageError) {
  const auto r = run({kTorsiond, "--check-config"});
  EXPECT_EQ(r.status, 2) << r.out << r.err;
}

TEST(TorsiondCli, CheckConfigAcceptsTheShippedConfig) {
  const auto r = run({kTorsiond, "--check-config", kShipped});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.out, kShipped + ": valid\n");
  EXPECT_EQ(r.err, "");
}

// The issue's acceptance check: an unknown key, a string where a number belongs and a negative
// value: exit 2, one line per problem naming each pointer.
TEST(TorsiondCli, CheckConfigNamesEveryProblemAndExitsTwo) {
  TempDir dir;
  const std::string path = dir.file("bad.json");
  json doc = shipped();
  doc["sources"][0]["sample_rate"] = 1000;        // unknown key
  doc["status_period_s"] = "1.0";                 // a string where a number belongs
  doc["channels"][0]["source_channel"] = -1;      // negative
  std::vector<std::string> expected = {"/sources/0/sample_rate", "/status_period_s", "/channels/0/source_channel"};
  doc["channels"][0]["encoder"]["counter_clock_hz"] = -80e6;  // a negative rate, in a sub-section
  expected.push_back("/channels/0/encoder/counter_clock_hz");
  write_file(path, doc.dump(2));
  const auto r = run({kTorsiond, "--check-config", path});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "");
  const auto got = lines(r.err, path);
  ASSERT_EQ(got.size(), expected.size()) << r.err;
  for (const auto& pointer : expected) {
    bool found = false;
    for (const auto& line : got) found = found || line.rfind(path + ": " + pointer + ": ", 0) == 0;
    EXPECT_TRUE(found) << pointer << " not reported as '" << path << ": " << pointer << ": ...' in:\n" << r.err;
  }
}

// The second stage of --check-config: the plugin validates its own options, and a plugin that
// cannot be loaded is reported at /sources/N/plugin.
TEST(TorsiondCli, CheckConfigAsksThePluginAboutItsOptions) {
  if (!std::ifstream(std::string(TORSION_PLUGIN_BUILD_DIR) + "/libtorsion-source-simulator.so"))
    GTEST_SKIP() << "the simulator plugin is not built";
  TempDir dir;
  json doc = shipped();
  doc["sources"][0]["options"]["speed_factor"] = -1.0;  // a negative rate, only the plugin knows
  doc["sources"][0]["options"]["no_such_option"] = 1;
  json missing = doc["sources"][0];
  missing["name"] = "ghost";
  missing["plugin"] = "no_such_plugin";
  doc["sources"].push_back(missing);
  doc["status_period_s"] = "1.0";  // and a document problem in the same run
  write_file(dir.file("bad.json"), doc.dump());
  const std::string path = dir.file("bad.json");
  auto r = run({kTorsiond, "--check-config", path});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, path + ": /sources/0/options/speed_factor: ")) << r.err;
  EXPECT_TRUE(contains(r.err, path + ": /sources/0/options/no_such_option: unknown key")) << r.err;
  EXPECT_TRUE(contains(r.err, path + ": /sources/1/plugin: ")) << r.err;
  EXPECT_TRUE(contains(r.err, path + ": /status_period_s: ")) << r.err;
  // --skip-plugins: the document alone.
  r = run({kTorsiond, "--check-config", path, "--skip-plugins"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err, path).size(), 1u) << r.err;
  EXPECT_TRUE(contains(r.err, path + ": /status_period_s: ")) << r.err;
}

TEST(TorsiondCli, SkipPluginsNeedsCheckConfig) {
  const auto r = run({kTorsiond, "--skip-plugins"});
  EXPECT_EQ(r.status, 2);
}

TEST(TorsiondCli, CheckConfigReportsUnreadableAndMalformedFiles) {
  TempDir dir;
  auto r = run({kTorsiond, "--check-config", dir.file("absent.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "(document): cannot open file")) << r.err;
  write_file(dir.file("broken.json"), "{\"sources\": [");
  r = run({kTorsiond, "--check-config", dir.file("broken.json")});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "not valid JSON")) << r.err;
}

TEST(TorsiondCli, InvalidConfigRefusesToStart) {
  TempDir dir;
  json doc = shipped();
  doc["watchdog_stall_s"] = -3;
  write_file(dir.file("bad.json"), doc.dump());
  const auto r = run({kTorsiond, "--config", dir.file("bad.json")}, {"NOTIFY_SOCKET=", "JOURNAL_STREAM="});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "/watchdog_stall_s")) << r.err;
  EXPECT_TRUE(contains(r.err, "invalid configuration")) << r.err;
}

TEST(TorsiondCli, MissingDefaultConfigIsAConfigError) {
  TempDir dir;
  const auto r = run({kTorsiond, "--config", dir.file("nothing-here.json")}, {"NOTIFY_SOCKET=", "JOURNAL_STREAM="});
  EXPECT_EQ(r.status, 2);
  EXPECT_TRUE(contains(r.err, "cannot open file")) << r.err;
}

// Issue 13, item 4: a profile Cyclone refuses (an unknown element) or that names an interface
// this host lacks passed --check-config, then failed at start with 1 (systemd restarting it).
TEST(TorsiondCli, Issue13CheckConfigAsksCycloneAboutTheProfile) {
  TempDir dir;
  const std::vector<std::pair<std::string, std::string>> profiles = {
      {"<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
       "<NoSuchElement/></General></Domain></CycloneDDS>",
       "NoSuchElement"},
      {"<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"nosuch9\"/></Interfaces>"
       "</General></Domain></CycloneDDS>",
       "nosuch9"}};
  for (const auto& [xml, needle] : profiles) {
    const std::string profile = dir.file("rig.xml");
    write_file(profile, xml);
    json doc = shipped();
    doc["dds"]["network"] = profile;
    const std::string path = dir.file("rig.json");
    write_file(path, doc.dump(2));
    const auto r = run({kTorsiond, "--check-config", path, "--skip-plugins"});
    EXPECT_EQ(r.status, 2) << r.err;
    bool found = false;
    for (const auto& line : lines(r.err, path))
      found = found || (contains(line, path + ": /dds/network: ") && contains(line, needle));
    EXPECT_TRUE(found) << r.err;
  }
}
