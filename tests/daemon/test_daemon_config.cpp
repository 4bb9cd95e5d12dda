// SPDX-License-Identifier: Apache-2.0
// app::load_daemon_config / parse_daemon_config: the shipped config is valid, and every class of
// bad input (unknown key, wrong type, out of range, missing required, bad enum, cross-check) is
// refused with its JSON pointer — all problems of a document in one pass.
#include "daemon/app/daemon_config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace app = torsion::daemon::app;
using nlohmann::json;
using torsion::config::ConfigError;
using torsion::config::Problems;

namespace {

const std::string kShipped = std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json";

json shipped() {
  std::ifstream in(kShipped);
  return json::parse(in);
}

Problems problems_of(const json& doc) {
  Problems p;
  (void)app::parse_daemon_config(doc, p);
  return p;
}

// The problem at `pointer`, or nullptr.
const torsion::config::Problem* find(const Problems& p, const std::string& pointer) {
  for (const auto& x : p.list())
    if (x.pointer == pointer) return &x;
  return nullptr;
}

::testing::AssertionResult has_problem(const Problems& p, const std::string& pointer, const std::string& text = "") {
  const auto* x = find(p, pointer);
  if (x == nullptr) return ::testing::AssertionFailure() << "no problem at " << pointer << "; got:\n" << p.format("doc");
  if (!text.empty() && x->message.find(text) == std::string::npos)
    return ::testing::AssertionFailure() << pointer << ": '" << x->message << "' does not mention '" << text << "'";
  return ::testing::AssertionSuccess();
}

}  // namespace

TEST(DaemonConfig, ShippedConfigIsValid) {
  app::DaemonConfig cfg;
  try {
    cfg = app::load_daemon_config(kShipped);
  } catch (const ConfigError& e) {
    FAIL() << e.what();
  }
  EXPECT_EQ(cfg.path, kShipped);
  ASSERT_EQ(cfg.sources.size(), 1u);
  EXPECT_EQ(cfg.sources[0].plugin, "simulator");
  EXPECT_TRUE(cfg.sources[0].options.is_object());
  ASSERT_EQ(cfg.channels.size(), 1u);
  EXPECT_EQ(cfg.channels[0].source, cfg.sources[0].name);
  EXPECT_NE(cfg.find_source(cfg.channels[0].source), nullptr);
  EXPECT_GT(cfg.status_period_s, 0.0);
  EXPECT_GT(cfg.watchdog_stall_s, 0.0);
  EXPECT_EQ(cfg.dds.network, "loopback") << "the shipped config must keep DDS on loopback";
}

TEST(DaemonConfig, DefaultsApplyWhenOptionalKeysAreAbsent) {
  json doc = shipped();
  for (const char* key : {"log_level", "plugin_dir", "status_period_s", "watchdog_stall_s"}) doc.erase(key);
  doc["channels"][0].erase("source_channel");
  doc["channels"][0].erase("input");
  Problems p;
  const app::DaemonConfig cfg = app::parse_daemon_config(doc, p);
  ASSERT_TRUE(p.empty()) << p.format("doc");
  EXPECT_EQ(cfg.log_level, app::LogLevel::kInfo);
  EXPECT_EQ(cfg.plugin_dir, "");
  EXPECT_DOUBLE_EQ(cfg.status_period_s, 1.0);
  EXPECT_DOUBLE_EQ(cfg.watchdog_stall_s, 10.0);
  EXPECT_EQ(cfg.channels[0].source_channel, 0);
  EXPECT_EQ(cfg.channels[0].input, app::ChannelInput::kEncoderTicks);
}

TEST(DaemonConfig, ReadsEveryTopLevelValue) {
  json doc = shipped();
  doc["log_level"] = "debug";
  doc["plugin_dir"] = "/opt/torsion/plugins";
  doc["status_period_s"] = 2.5;
  doc["watchdog_stall_s"] = 30;
  doc["channels"][0]["source_channel"] = 3;
  doc["channels"][0]["input"] = "ias";
  doc["sources"][0]["options"]["anything"] = json::array({1, 2});
  Problems p;
  const app::DaemonConfig cfg = app::parse_daemon_config(doc, p);
  ASSERT_TRUE(p.empty()) << p.format("doc");
  EXPECT_EQ(cfg.log_level, app::LogLevel::kDebug);
  EXPECT_EQ(cfg.plugin_dir, "/opt/torsion/plugins");
  EXPECT_DOUBLE_EQ(cfg.status_period_s, 2.5);
  EXPECT_DOUBLE_EQ(cfg.watchdog_stall_s, 30.0);
  EXPECT_EQ(cfg.channels[0].source_channel, 3);
  EXPECT_EQ(cfg.channels[0].input, app::ChannelInput::kIas);
  EXPECT_EQ(cfg.sources[0].options["anything"], json::array({1, 2})) << "plugin options are kept verbatim";
}

TEST(DaemonConfig, UnknownKeysAreRefusedAtEveryLevel) {
  json doc = shipped();
  doc["bogus"] = 1;
  doc["sources"][0]["sample_rate"] = 1;
  doc["channels"][0]["windw"] = json::object();
  doc["dds"]["domian_id"] = 3;
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/bogus", "unknown key"));
  EXPECT_TRUE(has_problem(p, "/sources/0/sample_rate", "unknown key"));
  EXPECT_TRUE(has_problem(p, "/channels/0/windw", "unknown key"));
  EXPECT_TRUE(has_problem(p, "/dds/domian_id", "unknown key"));
}

TEST(DaemonConfig, CommentKeysAreAccepted) {
  json doc = shipped();
  doc["comment"] = "top";
  doc["sources"][0]["comment"] = json::array({"a", "b"});
  doc["channels"][0]["input_comment"] = "why ticks";
  const Problems p = problems_of(doc);
  EXPECT_TRUE(p.empty()) << p.format("doc");
}

TEST(DaemonConfig, WrongTypesNameTheirPointer) {
  json doc = shipped();
  doc["status_period_s"] = "1.0";
  doc["plugin_dir"] = 7;
  doc["sources"][0]["options"] = json::array();
  doc["channels"][0]["name"] = 3;
  doc["channels"][0]["source_channel"] = 1.5;
  doc["channels"][0]["window"] = "big";
  doc["dds"] = 0;
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/status_period_s", "expected a number"));
  EXPECT_TRUE(has_problem(p, "/plugin_dir", "expected a string"));
  EXPECT_TRUE(has_problem(p, "/sources/0/options", "expected an object"));
  EXPECT_TRUE(has_problem(p, "/channels/0/name", "expected a string"));
  EXPECT_TRUE(has_problem(p, "/channels/0/source_channel", "integer"));
  EXPECT_TRUE(has_problem(p, "/channels/0/window", "expected an object"));
  EXPECT_TRUE(has_problem(p, "/dds", "expected an object"));
}

TEST(DaemonConfig, ListsMustBeArraysOfObjects) {
  json doc = shipped();
  doc["sources"] = json::object();
  doc["channels"][0] = "carrier";
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources", "expected an array"));
  EXPECT_TRUE(has_problem(p, "/channels/0", "expected an object"));
}

TEST(DaemonConfig, OutOfRangeValuesNameTheRange) {
  json doc = shipped();
  doc["status_period_s"] = -1;
  doc["watchdog_stall_s"] = 0;
  doc["channels"][0]["source_channel"] = 256;
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/status_period_s", "in [0.1, 3600]"));
  EXPECT_TRUE(has_problem(p, "/watchdog_stall_s", "in [1, 3600]"));
  EXPECT_TRUE(has_problem(p, "/channels/0/source_channel", "in [0, 255]"));
  doc = shipped();
  doc["channels"][0]["source_channel"] = -1;
  EXPECT_TRUE(has_problem(problems_of(doc), "/channels/0/source_channel", "got -1"));
}

TEST(DaemonConfig, MissingRequiredKeys) {
  json doc = shipped();
  doc.erase("sources");
  doc["channels"][0].erase("name");
  doc["channels"][0].erase("source");
  Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources", "missing required key"));
  EXPECT_TRUE(has_problem(p, "/channels/0/name", "missing required key"));
  EXPECT_TRUE(has_problem(p, "/channels/0/source", "missing required key"));
  doc = shipped();
  doc["sources"][0].erase("plugin");
  doc.erase("channels");
  p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources/0/plugin", "missing required key"));
  EXPECT_TRUE(has_problem(p, "/channels", "missing required key"));
}

TEST(DaemonConfig, EmptyAndOversizedLists) {
  json doc = shipped();
  doc["sources"] = json::array();
  doc["channels"] = json::array();
  Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources", "at least one"));
  EXPECT_TRUE(has_problem(p, "/channels", "at least one"));
  doc = shipped();
  json sources = json::array();
  for (std::size_t i = 0; i <= app::kMaxSources; ++i) {
    json s = doc["sources"][0];
    s["name"] = "s" + std::to_string(i);
    sources.push_back(s);
  }
  doc["sources"] = sources;
  EXPECT_TRUE(has_problem(problems_of(doc), "/sources", "at most 64"));
}

TEST(DaemonConfig, EnumsListTheirChoices) {
  json doc = shipped();
  doc["log_level"] = "loud";
  doc["channels"][0]["input"] = "volts";
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/log_level", "\"warn\""));
  EXPECT_TRUE(has_problem(p, "/channels/0/input", "\"encoder_ticks\", \"ias\""));
}

TEST(DaemonConfig, NamesAreIdentifiers) {
  json doc = shipped();
  doc["sources"][0]["plugin"] = "";
  doc["channels"][0]["name"] = "car rier";
  Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources/0/plugin", "[a-z0-9_]"));
  EXPECT_TRUE(has_problem(p, "/channels/0/name", "[A-Za-z0-9_-]"));
  doc = shipped();
  doc["sources"][0]["plugin"] = "../../tmp/evil";  // would escape the plugin directory
  doc["sources"][0]["name"] = std::string(app::kMaxNameLength + 1, 'a');
  doc["channels"][0]["source"] = doc["sources"][0]["name"];
  p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources/0/plugin", "got \"../../tmp/evil\""));
  EXPECT_TRUE(has_problem(p, "/sources/0/name", "1..32"));
}

TEST(DaemonConfig, CrossChecks) {
  json doc = shipped();
  doc["sources"].push_back(doc["sources"][0]);      // duplicate source name
  doc["channels"].push_back(doc["channels"][0]);    // duplicate channel name
  json orphan = doc["channels"][0];
  orphan["name"] = "orphan";
  orphan["source"] = "nowhere";
  doc["channels"].push_back(orphan);
  const Problems p = problems_of(doc);
  EXPECT_TRUE(has_problem(p, "/sources/1/name", "duplicate source name"));
  EXPECT_TRUE(has_problem(p, "/channels/1/name", "duplicate channel name"));
  EXPECT_TRUE(has_problem(p, "/channels/2/source", "no source named \"nowhere\""));
  EXPECT_EQ(find(p, "/channels/0/name"), nullptr) << "the first of a duplicate pair is not blamed";
}

TEST(DaemonConfig, EveryProblemOfADocumentInOnePass) {
  json doc = shipped();
  doc["sources"][0]["bogus_key"] = true;      // unknown key
  doc["status_period_s"] = "fast";            // a string where a number belongs
  doc["channels"][0]["source_channel"] = -2;  // negative
  doc["watchdog_stall_s"] = -10;              // negative
  const Problems p = problems_of(doc);
  EXPECT_EQ(p.size(), 4u) << p.format("doc");
  EXPECT_TRUE(has_problem(p, "/sources/0/bogus_key", "unknown key"));
  EXPECT_TRUE(has_problem(p, "/status_period_s", "got string \"fast\""));
  EXPECT_TRUE(has_problem(p, "/channels/0/source_channel", "got -2"));
  EXPECT_TRUE(has_problem(p, "/watchdog_stall_s", "got -10"));
}

TEST(DaemonConfig, RootMustBeAnObject) {
  const Problems p = problems_of(json::array());
  EXPECT_TRUE(has_problem(p, "", "expected an object"));
}

TEST(DaemonConfig, LoadThrowsConfigErrorWithEveryProblem) {
  const std::string path = ::testing::TempDir() + "torsiond-bad-config.json";
  {
    json doc = shipped();
    doc["nope"] = 1;
    doc["status_period_s"] = 0;
    std::ofstream(path) << doc.dump(2);
  }
  try {
    (void)app::load_daemon_config(path);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.source(), path);
    EXPECT_EQ(e.problems().size(), 2u);
    const std::string what = e.what();
    EXPECT_NE(what.find(path + ": /nope: unknown key"), std::string::npos) << what;
    EXPECT_NE(what.find(path + ": /status_period_s: "), std::string::npos) << what;
  }
  std::remove(path.c_str());
}

TEST(DaemonConfig, UnreadableOrMalformedFiles) {
  EXPECT_THROW((void)app::load_daemon_config("/nonexistent/torsiond.json"), ConfigError);
  const Problems missing = app::check_daemon_config("/nonexistent/torsiond.json");
  EXPECT_TRUE(has_problem(missing, "", "cannot open"));
  const std::string path = ::testing::TempDir() + "torsiond-malformed.json";
  std::ofstream(path) << "{ \"log_level\": \"info\", ";
  const Problems malformed = app::check_daemon_config(path);
  EXPECT_TRUE(has_problem(malformed, "", "not valid JSON"));
  std::remove(path.c_str());
}

TEST(DaemonConfig, LogLevelNamesRoundTrip) {
  for (const char* name : {"trace", "debug", "info", "warn", "error", "critical", "off"}) {
    app::LogLevel level{};
    ASSERT_TRUE(app::parse_log_level(name, level)) << name;
    EXPECT_STREQ(app::to_string(level), name);
  }
  app::LogLevel level = app::LogLevel::kInfo;
  EXPECT_FALSE(app::parse_log_level("verbose", level));
  EXPECT_EQ(level, app::LogLevel::kInfo);
}
