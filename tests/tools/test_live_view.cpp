// SPDX-License-Identifier: Apache-2.0
// torsion-sub's terminal view: what an operator watching a live daemon reads off one screen.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "live_view.hpp"

namespace {

using nlohmann::json;
using torsion::tools::sub::LiveView;

// Draws `samples` into a temporary file and returns the screen text.
std::string screen_of(const std::string& topic, const std::vector<json>& samples) {
  std::FILE* out = std::tmpfile();
  EXPECT_NE(out, nullptr);
  LiveView view(topic, out);
  for (const auto& s : samples) view.add(s);
  view.draw();
  std::rewind(out);
  std::string text;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, out)) > 0;) text.append(buffer, n);
  std::fclose(out);
  return text;
}

json indicator(const std::string& channel, const std::string& health, const std::string& level) {
  return {{"channel", channel},
          {"window_index", 42},
          {"carrier_speed_hz", 2.5},
          {"rms", 0.1},
          {"crest_factor", 3.0},
          {"kurtosis", {{"raw", 3.1}, {"lp", 3.2}, {"med", 9.0}}},
          {"diagnosis", {{"state", health}, {"confidence", 0.9}}},
          {"health", health},
          {"level", level},
          {"quality", {{"flags", json::array()}}},
          {"families", json::array()}};
}

TEST(LiveView, IndicatorRowsShowTheAlarmLevelBesideTheHealth) {
  const std::string text = screen_of("indicators", {indicator("carrier", "inner_race", "danger"),
                                                    indicator("sun", "healthy", "cleared")});
  EXPECT_NE(text.find("level"), std::string::npos) << text;
  EXPECT_NE(text.find("\x1b[1;31mdanger"), std::string::npos) << "danger is bold red:\n" << text;
  EXPECT_NE(text.find("cleared"), std::string::npos) << text;
}

TEST(LiveView, AlarmRowsShowTheLevelChange) {
  const json alarm = {{"channel", "carrier"}, {"alarm_index", 3},   {"window_index", 42},
                      {"severity", "critical"}, {"previous", "healthy"}, {"state", "inner_race"},
                      {"previous_level", "alert"}, {"level", "danger"}, {"confidence", 0.95},
                      {"message", "inner race"}};
  const std::string text = screen_of("alarms", {alarm});
  EXPECT_NE(text.find("alert -> danger"), std::string::npos) << text;
  EXPECT_NE(text.find("healthy -> inner_race"), std::string::npos) << text;
}

}  // namespace
