// SPDX-License-Identifier: Apache-2.0
#include <link.h>

#include <filesystem>
#include <fstream>
#include <tuple>
#include <vector>

#include <dds/dds.h>
#include <gtest/gtest.h>

#include "daemon/dds/dds_config.hpp"
#include "daemon/dds/profile_check.hpp"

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
  const std::string path = temp_file("torsion-rig.xml",
                                    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface "
                                    "name=\"lo\"/></Interfaces></General></Domain></CycloneDDS>\n");
  DdsConfig c;
  const auto p = parse({{"network", path}}, c);
  ASSERT_TRUE(p.empty()) << p.format("t");
  EXPECT_NE(dds::domain_config_string(c).find(dds::interop_xml()), std::string::npos);
  std::filesystem::remove(path);
}

constexpr const char* kLoProfile =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "</General></Domain></CycloneDDS>";

TEST(DdsConfig, ProfileFileIsReadWithoutItsXmlDeclaration) {
  const std::string path = temp_file("torsion-profile.xml", std::string("<?xml version=\"1.0\"?>\n") + kLoProfile + "\n");
  DdsConfig c;
  const auto p = parse({{"network", path}}, c);
  ASSERT_TRUE(p.empty()) << p.format("t");
  const std::string text = dds::domain_config_string(c);
  EXPECT_EQ(text.find("<?xml"), std::string::npos);
  EXPECT_NE(text.find(kLoProfile), std::string::npos);
  std::filesystem::remove(path);
}

// read_profile_file reads in blocks now; the 1 MiB limit is where it was.
TEST(DdsConfig, ProfileFileOfMoreThan1MiBIsRefused) {
  const std::string limit(std::size_t{1} << 20, ' ');
  const std::string ok = temp_file("torsion-1mib.xml", limit);
  EXPECT_EQ(dds::read_profile_file(ok).size(), limit.size());
  const std::string big = temp_file("torsion-1mib-plus.xml", limit + " ");
  EXPECT_THROW((void)dds::read_profile_file(big), std::runtime_error);
  std::filesystem::remove(ok);
  std::filesystem::remove(big);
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

// Cyclone's XML parser drops control characters and trims the space after an element's text,
// and a NUL ended the whole configuration string (the file check stats only the part before it,
// so an existing file passed): such a path named another file in Cyclone's configuration, or cut
// it mid-element, and the daemon failed at domain creation instead of at the config check. Found
// by fuzz_dds_profile (docs/fuzzing.md).
TEST(DdsConfig, SecurityPathsCycloneCannotCarryAreRefused) {
  const std::string f = temp_file("torsion-sec.pem", "x");
  const std::string nul(1, '\0');
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"identity_ca", f + nul + "x", "control character or NUL"},
      {"governance", f + "\nx", "control character or NUL"},
      {"permissions", f + " ", "ends in a space"},
      {"plugin_dir", "/tmp" + nul + "x", "control character or NUL"},
      {"plugin_dir", "/tmp\x7f", "control character or NUL"},
  };
  for (const auto& [key, value, why] : cases) {
    nlohmann::json sec = {{"enabled", true},  {"identity_ca", f},    {"identity_certificate", f},
                          {"private_key", f}, {"permissions_ca", f}, {"governance", f},
                          {"permissions", f}};
    sec[key] = value;
    DdsConfig c;
    const auto p = parse({{"security", sec}}, c);
    ASSERT_EQ(p.size(), 1u) << key << "\n" << p.format("t");
    EXPECT_EQ(p.list()[0].pointer, "/dds/security/" + key);
    EXPECT_NE(p.list()[0].message.find(why), std::string::npos) << p.list()[0].message;
  }
  std::filesystem::remove(f);
}

// Issue 13, item 6: -1 was answered with the range [0, 4294967295].
TEST(DdsConfig, Issue13DomainIdRangeNamesTheDdsRange) {
  for (const nlohmann::json& bad : {nlohmann::json(-1), nlohmann::json(231), nlohmann::json(4294967296.0)}) {
    DdsConfig c;
    const auto p = parse({{"domain_id", bad}}, c);
    ASSERT_EQ(p.size(), 1u) << bad;
    EXPECT_NE(p.list()[0].message.find("in [0, 230]"), std::string::npos) << p.list()[0].message;
    EXPECT_EQ(p.list()[0].message.find("4294967295"), std::string::npos) << p.list()[0].message;
  }
}

// Issue 13, item 4: a profile that would leave Cyclone on its defaults (every interface,
// multicast) is refused at /dds/network, saying why, instead of being used.
TEST(DdsConfig, Issue13EmptyMalformedAndWrongDomainProfilesAreRefused) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "is empty"},
      {"  \n\t", "is empty"},
      {"<CycloneDDS><Domain id=\"any\">", "not well-formed XML"},
      {"<Cyclone><Domain/></Cyclone>", "root element must be <CycloneDDS>"},
      {"<CycloneDDS><Domain id=\"7\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces></General>"
       "</Domain></CycloneDDS>",
       "has no <Domain> for domain 0 (its domains: 7)"},
      {"<CycloneDDS><Domain id=\"any\"><General><AllowMulticast>false</AllowMulticast></General></Domain></CycloneDDS>",
       "names no network interface"},
      {"<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"nosuch9\"/></Interfaces></General>"
       "</Domain></CycloneDDS>",
       "names network interface 'nosuch9', which this host does not have"},
  };
  for (const auto& [xml, why] : cases) {
    const std::string path = temp_file("torsion-bad-profile.xml", xml);
    DdsConfig c;
    const auto p = parse({{"network", path}}, c);
    ASSERT_TRUE(has_problem_at(p, "/dds/network")) << xml;
    EXPECT_NE(p.format("t").find(why), std::string::npos) << xml << "\n" << p.format("t");
    EXPECT_NE(p.format("t").find(path), std::string::npos) << p.format("t");
    std::filesystem::remove(path);
  }
}

TEST(DdsConfig, Issue13ProfilesNamingTheirInterfacesPass) {
  for (const std::string& xml :
       {std::string(kLoProfile),
        std::string("<CycloneDDS xmlns=\"https://cdds.io/config\"><Domain id=\"0\"><General>"
                    "<Interfaces><NetworkInterface address=\"127.0.0.1\"/></Interfaces></General></Domain>"
                    "<Domain id=\"5\"/></CycloneDDS>"),
        std::string("<CycloneDDS><Domain><General><NetworkInterfaceAddress>lo</NetworkInterfaceAddress></General>"
                    "</Domain></CycloneDDS>")}) {
    const std::string path = temp_file("torsion-good-profile.xml", xml);
    DdsConfig c;
    const auto p = parse({{"network", path}}, c);
    EXPECT_TRUE(p.empty()) << xml << "\n" << p.format("t");
    std::filesystem::remove(path);
  }
}

// Cyclone's own verdict, which --check-config asks for: an element it does not know.
TEST(DdsConfig, Issue13ProbeReportsWhatCycloneRefuses) {
  const std::string bad =
      "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      "<NoSuchElement/></General></Domain></CycloneDDS>";
  EXPECT_TRUE(dds::check_profile_xml(bad, 0).empty());  // structurally fine: only Cyclone knows its schema
  const auto problems = dds::probe_domain_config(0, bad);
  ASSERT_FALSE(problems.empty());
  std::string all;
  for (const auto& x : problems) all += x + "\n";
  EXPECT_NE(all.find("NoSuchElement"), std::string::npos) << all;
  EXPECT_TRUE(dds::probe_domain_config(0, dds::loopback_profile_xml()).empty());
}

// Issue 13, item 7: the security plugins' folder was hard-coded to x86_64. It is the one beside
// the libddsc this binary runs with, whatever the architecture.
TEST(DdsConfig, Issue13SecurityPluginDirIsBesideLibddsc) {
  // The libddsc this process loaded, whatever its file name (Debian: libddsc.so.0debian).
  std::string loaded;
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* out) {
        const std::string name = info->dlpi_name != nullptr ? info->dlpi_name : "";
        if (name.find("/libddsc.so") == std::string::npos) return 0;
        *static_cast<std::string*>(out) = name;
        return 1;
      },
      &loaded);
  ASSERT_FALSE(loaded.empty());
  const auto lib_dir = std::filesystem::canonical(loaded).parent_path();
  const std::filesystem::path dir = dds::default_security_plugin_dir();
  EXPECT_EQ(std::filesystem::weakly_canonical(dir).parent_path(), lib_dir);
  if (!std::filesystem::exists(dir / "libdds_security_auth.so"))
    GTEST_SKIP() << "DDS Security plugins not installed in " << dir;
  DdsConfig c;
  c.security.enabled = true;
  for (std::string* f : {&c.security.identity_ca, &c.security.identity_certificate, &c.security.private_key,
                         &c.security.permissions_ca, &c.security.governance, &c.security.permissions})
    *f = "/etc/torsion/x.pem";
  EXPECT_NE(dds::security_xml(c.security).find((dir / "libdds_security_auth.so").string()), std::string::npos);
}

}  // namespace
