// SPDX-License-Identifier: Apache-2.0
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "daemon/dds/dds_config.hpp"

namespace {

using torsion::config::ObjectReader;
using torsion::config::Problems;
using torsion::daemon::dds::DdsConfig;
namespace dds = torsion::daemon::dds;

Problems parse(const nlohmann::json& j, DdsConfig& out) {
  Problems problems;
  ObjectReader r(j, "/dds", problems);
  dds::parse_dds_config(r, out);
  return problems;
}

bool has_problem_at(const Problems& p, const std::string& pointer) {
  for (const auto& x : p.list()) {
    if (x.pointer == pointer) return true;
  }
  return false;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(getpid()));
  std::ofstream(path) << text;
  return path.string();
}

TEST(DdsConfig, DefaultsAreLoopbackAndSecurityOff) {
  DdsConfig c;
  const auto p = parse(nlohmann::json::object(), c);
  EXPECT_TRUE(p.empty()) << p.format("test");
  EXPECT_EQ(c.domain_id, 0U);
  EXPECT_EQ(c.network, "loopback");
  EXPECT_EQ(c.partition, "torsion");
  EXPECT_FALSE(c.security.enabled);
  EXPECT_TRUE(dds::security_xml(c.security).empty());
}

TEST(DdsConfig, ReadsEveryKey) {
  DdsConfig c;
  const auto p = parse({{"domain_id", 7}, {"partition", "rig-3"}, {"node", "bench-pc"},
                        {"publish_spectra", false}, {"indicator_depth", 4}, {"alarm_depth", 32}},
                       c);
  EXPECT_TRUE(p.empty()) << p.format("test");
  EXPECT_EQ(c.domain_id, 7U);
  EXPECT_EQ(c.partition, "rig-3");
  EXPECT_EQ(dds::node_name(c), "bench-pc");
  EXPECT_FALSE(c.publish_spectra);
  EXPECT_EQ(c.indicator_depth, 4);
  EXPECT_EQ(c.alarm_depth, 32);
}

TEST(DdsConfig, ReportsEveryProblemWithItsPointer) {
  DdsConfig c;
  const auto p = parse({{"domain_id", 231}, {"partition", "a*"}, {"network", "/no/such/profile.xml"},
                        {"indicator_depth", 0}, {"colour", "blue"},
                        {"security", {{"enabled", true}, {"governance", "/no/such.p7s"}}}},
                       c);
  EXPECT_TRUE(has_problem_at(p, "/dds/domain_id")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/partition")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/network")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/indicator_depth")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/colour")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/security/governance")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/security/identity_ca")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/security/permissions")) << p.format("t");
}

TEST(DdsConfig, WrongTypesAreReported) {
  DdsConfig c;
  const auto p = parse({{"domain_id", "zero"}, {"network", 5}, {"security", true}}, c);
  EXPECT_TRUE(has_problem_at(p, "/dds/domain_id")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/network")) << p.format("t");
  EXPECT_TRUE(has_problem_at(p, "/dds/security")) << p.format("t");
}

TEST(DdsConfig, LoopbackProfilePinsEverythingToLo) {
  const std::string xml = dds::loopback_profile_xml();
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<ParticipantIndex>auto</ParticipantIndex>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>50</MaxAutoParticipantIndex>"), std::string::npos);
  DdsConfig c;
  EXPECT_EQ(dds::domain_config_string(c), xml + dds::interop_xml());
}

// Issue 12: without key hashes a Fast DDS reader noticed torsiond's shutdown only at lease expiry.
TEST(DdsConfig, EveryProfileGetsKeyHashesForOtherVendors) {
  EXPECT_NE(dds::interop_xml().find("<GenerateKeyhash>true</GenerateKeyhash>"), std::string::npos);
  const std::string path = temp_file("torsion-rig.xml", "<CycloneDDS><Domain id=\"any\"/></CycloneDDS>\n");
  DdsConfig c;
  const auto p = parse({{"network", path}}, c);
  ASSERT_TRUE(p.empty()) << p.format("t");
  EXPECT_NE(dds::domain_config_string(c).find(dds::interop_xml()), std::string::npos);
  std::filesystem::remove(path);
}

TEST(DdsConfig, ProfileFileIsReadWithoutItsXmlDeclaration) {
  const std::string path = temp_file("torsion-profile.xml",
                                     "<?xml version=\"1.0\"?>\n<CycloneDDS><Domain id=\"any\"/></CycloneDDS>\n");
  DdsConfig c;
  const auto p = parse({{"network", path}}, c);
  ASSERT_TRUE(p.empty()) << p.format("t");
  const std::string text = dds::domain_config_string(c);
  EXPECT_EQ(text.find("<?xml"), std::string::npos);
  EXPECT_NE(text.find("<CycloneDDS><Domain id=\"any\"/></CycloneDDS>"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(DdsConfig, SecurityFragmentNamesPluginsAndDocuments) {
  const std::string f = temp_file("torsion-sec.pem", "x");
  DdsConfig c;
  const auto p = parse({{"security", {{"enabled", true}, {"identity_ca", f}, {"identity_certificate", f},
                                      {"private_key", f}, {"permissions_ca", f}, {"governance", f},
                                      {"permissions", f}, {"plugin_dir", "/tmp"}}}},
                       c);
  ASSERT_TRUE(p.empty()) << p.format("t");
  const std::string xml = dds::security_xml(c.security);
  for (const char* needle : {"/tmp/libdds_security_auth.so", "/tmp/libdds_security_ac.so",
                             "/tmp/libdds_security_crypto.so", "<Governance>file:", "<Permissions>file:",
                             "<IdentityCA>file:", "<PrivateKey>file:", "<PermissionsCA>file:"}) {
    EXPECT_NE(xml.find(needle), std::string::npos) << needle;
  }
  EXPECT_NE(dds::domain_config_string(c).find(xml), std::string::npos);
  std::filesystem::remove(f);
}

}  // namespace
