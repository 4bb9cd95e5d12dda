// SPDX-License-Identifier: Apache-2.0
// The daemon config's history section: defaults, and every bad value refused at its JSON pointer.
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "daemon/app/daemon_config.hpp"

using nlohmann::json;
using torsion::config::Problems;
using torsion::daemon::app::parse_daemon_config;

namespace {

json minimal() {  // the shipped config, which has no history section
  std::ifstream in(std::string(TORSION_SOURCE_DIR) + "/configs/torsiond.json");
  return json::parse(in);
}

std::string problems_text(const Problems& p) { return p.format("test"); }

}  // namespace

TEST(HistoryConfig, DefaultsAndValues) {
  Problems p;
  auto cfg = parse_daemon_config(minimal(), p);
  ASSERT_TRUE(p.empty()) << problems_text(p);
  EXPECT_TRUE(cfg.history.enabled);
  EXPECT_EQ(cfg.history.full_resolution_days, 7);
  EXPECT_EQ(cfg.history.aggregate_months, 12);

  json doc = minimal();
  doc["history"] = {{"enabled", false}, {"full_resolution_days", 2}, {"aggregate_months", 0}};
  cfg = parse_daemon_config(doc, p);
  ASSERT_TRUE(p.empty()) << problems_text(p);
  EXPECT_FALSE(cfg.history.enabled);
  EXPECT_EQ(cfg.history.full_resolution_days, 2);
  EXPECT_EQ(cfg.history.aggregate_months, 0);
}

TEST(HistoryConfig, BadValuesNameTheirPointer) {
  json doc = minimal();
  doc["history"] = {{"enabled", "yes"}, {"full_resolution_days", 0}, {"aggregate_months", 121}, {"keep", 1}};
  Problems p;
  (void)parse_daemon_config(doc, p);
  const std::string text = problems_text(p);
  EXPECT_EQ(p.size(), 4U) << text;
  for (const char* pointer : {"/history/enabled", "/history/full_resolution_days", "/history/aggregate_months",
                              "/history/keep"})
    EXPECT_NE(text.find(pointer), std::string::npos) << pointer << "\n" << text;

  doc["history"] = {{"full_resolution_days", 1.5}};
  Problems fraction;
  (void)parse_daemon_config(doc, fraction);
  EXPECT_NE(problems_text(fraction).find("/history/full_resolution_days"), std::string::npos);

  doc["history"] = 7;
  Problems not_object;
  (void)parse_daemon_config(doc, not_object);
  EXPECT_NE(problems_text(not_object).find("/history"), std::string::npos);
}
