// SPDX-License-Identifier: Apache-2.0
// DDS Security on loopback: with the test CA of scripts/make-test-ca, a permitted subscriber
// (dashboard) receives torsiond's indicators; a subscriber with a valid identity but no
// permission on torsion/* (intruder) and one without security receive nothing.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "daemon/dds/entity.hpp"
#include "dds_test_util.hpp"

namespace {

namespace dds = torsion::daemon::dds;
namespace fs = std::filesystem;

const std::string kPluginDir = dds::default_security_plugin_dir();

dds::SecurityConfig identity(const fs::path& dir, const std::string& who) {
  dds::SecurityConfig s;
  s.enabled = true;
  s.identity_ca = (dir / "identity_ca.pem").string();
  s.identity_certificate = (dir / (who + ".pem")).string();
  s.private_key = (dir / (who + "_key.pem")).string();
  s.permissions_ca = (dir / "permissions_ca.pem").string();
  s.governance = (dir / "governance.p7s").string();
  s.permissions = (dir / (who + "_permissions.p7s")).string();
  return s;
}

nlohmann::json security_json(const dds::SecurityConfig& s) {
  return {{"enabled", true}, {"identity_ca", s.identity_ca}, {"identity_certificate", s.identity_certificate},
          {"private_key", s.private_key}, {"permissions_ca", s.permissions_ca}, {"governance", s.governance},
          {"permissions", s.permissions}};
}

struct SubResult {
  int exit_code = -1;
  int lines = 0;
};

SubResult run_sub(const std::string& args) {
  const std::string cmd = std::string(TORSION_SUB_EXE) + " " + args + " 2>/dev/null";
  FILE* p = popen(cmd.c_str(), "r");
  SubResult r;
  if (p == nullptr) return r;
  char buf[8192];
  while (std::fgets(buf, sizeof buf, p) != nullptr) ++r.lines;
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

class DdsSecurity : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* lib : {"auth", "ac", "crypto"}) {
      if (!fs::exists(fs::path(kPluginDir) / (std::string("libdds_security_") + lib + ".so"))) {
        GTEST_SKIP() << "Cyclone DDS security plugins not installed in " << kPluginDir;
      }
    }
    if (std::system("command -v openssl >/dev/null 2>&1") != 0) GTEST_SKIP() << "openssl not installed";
    dir_ = fs::path(TORSION_BINARY_DIR) / "tests" / "dds" / ("security-ca-" + std::to_string(getpid()));
    const std::string cmd = std::string(TORSION_SOURCE_DIR) + "/scripts/make-test-ca " + dir_.string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  void TearDown() override {
    if (!dir_.empty()) fs::remove_all(dir_);
  }
  // A torsion-sub config file for `who` (or without security when who is empty).
  std::string sub_config(const dds::DdsConfig& base, const std::string& who) {
    nlohmann::json d = {{"domain_id", base.domain_id}, {"partition", base.partition}};
    if (!who.empty()) d["security"] = security_json(identity(dir_, who));
    const fs::path path = dir_ / (who.empty() ? "plain.json" : who + ".json");
    std::ofstream(path) << nlohmann::json{{"dds", d}}.dump();
    return path.string();
  }
  fs::path dir_;
};

TEST_F(DdsSecurity, PermittedSubscriberReceivesOthersDoNot) {
  auto config = dds::test::unique_config();
  config.security = identity(dir_, "torsiond");
  dds::Domain domain(config);
  dds::Participant participant(domain);
  dds::Topic topic = dds::make_topic<dds::FaultIndicators>(participant, config);
  dds::Entity publisher = dds::make_publisher(participant, config.partition);
  dds::Writer writer(publisher.handle(), topic, dds::topic_qos(dds::TopicKind::kIndicators, config));
  torsion_topics_FamilyIndicator families[2];
  dds::FaultIndicators s;
  dds::test::fill_indicators(s, "carrier", 1, families);
  ASSERT_TRUE(writer.write(&s));  // transient-local: replayed to whoever is allowed to match

  const SubResult dashboard = run_sub("--config " + sub_config(config, "dashboard") + " --count 1 --timeout 20");
  EXPECT_EQ(dashboard.exit_code, 0);
  EXPECT_EQ(dashboard.lines, 1);

  const SubResult intruder = run_sub("--config " + sub_config(config, "intruder") + " --count 1 --timeout 3");
  EXPECT_NE(intruder.exit_code, 0);  // 1: reader refused by access control, or 3: nothing arrived
  EXPECT_EQ(intruder.lines, 0);

  const SubResult plain = run_sub("--config " + sub_config(config, "") + " --count 1 --timeout 3");
  EXPECT_EQ(plain.exit_code, 3);
  EXPECT_EQ(plain.lines, 0);
  EXPECT_EQ(writer.matched(), 0U);  // the dashboard has left; nobody else ever matched
}

TEST_F(DdsSecurity, TamperedGovernanceIsRefused) {
  auto config = dds::test::unique_config();
  config.security = identity(dir_, "torsiond");
  {
    std::ifstream in(config.security.governance);
    std::ostringstream buf;
    buf << in.rdbuf();
    std::string text = buf.str();
    const auto at = text.find("ENCRYPT");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 7, "NONE   ");
    std::ofstream(config.security.governance) << text;
  }
  EXPECT_THROW(
      {
        dds::Domain domain(config);
        dds::Participant participant(domain);
      },
      dds::DdsError);
}

}  // namespace
