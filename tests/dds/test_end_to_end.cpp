// SPDX-License-Identifier: Apache-2.0
// End to end on loopback: torsiond on the embedded virtual gearbox (configs/torsiond.json: an
// inner-race fault on a planet bearing) → DDS → torsion-sub sees inner_race within a bounded
// number of windows, Status reports the channel, and SIGINT stops the daemon cleanly.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "config/json_reader.hpp"
#include "dds_test_util.hpp"

namespace {

namespace dds = torsion::daemon::dds;

std::vector<nlohmann::json> run_sub(const std::string& args) {
  const std::string cmd = std::string(TORSION_SUB_EXE) + " " + args + " 2>/dev/null";
  std::vector<nlohmann::json> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  std::string text;
  char buf[65536];
  while (std::fgets(buf, sizeof buf, p) != nullptr) text += buf;
  pclose(p);
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
  return out;
}

TEST(EndToEnd, SubscriberSeesTheSeededInnerRaceFault) {
  const auto config = dds::test::unique_config();
  torsion::config::Problems problems;
  nlohmann::json doc = torsion::config::load_document(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json", problems);
  ASSERT_TRUE(problems.empty()) << problems.format("configs/torsiond.json");
  ASSERT_EQ(doc["sources"][0]["options"]["fault"], "inner");  // the demo's seeded fault
  doc["plugin_dir"] = TORSION_PLUGIN_BUILD_DIR;
  doc["dds"]["domain_id"] = config.domain_id;
  doc["dds"]["partition"] = config.partition;
  doc["status_period_s"] = 0.5;
  const std::string path = std::string(TORSION_BINARY_DIR) + "/tests/dds/e2e-" + std::to_string(getpid()) + ".json";
  std::ofstream(path) << doc.dump(2);

  const pid_t daemon = fork();
  ASSERT_GE(daemon, 0);
  if (daemon == 0) {
    execl(TORSIOND_EXE, TORSIOND_EXE, "--config", path.c_str(), "--log-level", "warn", static_cast<char*>(nullptr));
    _exit(127);
  }
  const std::string where = " --domain " + std::to_string(config.domain_id) + " --partition " + config.partition;
  // A window is 65536 samples at ~22 kHz with a hop of half of it: ~1.5 s per window.
  const auto indicators = run_sub("--topic indicators --count 8 --timeout 90" + where);
  const auto status = run_sub("--topic status --count 1 --timeout 10" + where);
  kill(daemon, SIGINT);
  int wstatus = 0;
  waitpid(daemon, &wstatus, 0);
  std::remove(path.c_str());

  ASSERT_EQ(indicators.size(), 8U) << "torsiond published fewer than 8 windows in 90 s";
  int inner = 0;
  std::uint64_t last_index = 0;
  for (const auto& j : indicators) {
    EXPECT_EQ(j["channel"], "carrier");
    EXPECT_GT(j["window_index"].get<std::uint64_t>(), last_index);  // in order, none twice
    last_index = j["window_index"];
    EXPECT_GT(j["carrier_speed_hz"].get<double>(), 1.0);
    if (j["diagnosis"]["state"] == "inner_race") ++inner;
  }
  EXPECT_GE(inner, 6) << "inner_race in only " << inner << " of 8 windows";
  ASSERT_EQ(status.size(), 1U);
  ASSERT_EQ(status[0]["channels"].size(), 1U);
  EXPECT_EQ(status[0]["channels"][0]["name"], "carrier");
  // The newest Status may predate the 8th window by up to a status period (0.5 s).
  EXPECT_GE(status[0]["channels"][0]["windows"].get<std::uint64_t>(), 7U);
  EXPECT_GT(status[0]["published"].get<std::uint64_t>(), 8U);
  EXPECT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0) << "torsiond exit status " << wstatus;
}

}  // namespace
