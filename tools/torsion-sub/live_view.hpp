// SPDX-License-Identifier: Apache-2.0
#pragma once
// The terminal view of torsion-sub: the newest sample of every instance, redrawn in place with
// ANSI escapes (at most ~10 times a second), for a human watching a live daemon.

#include <chrono>
#include <cstdio>
#include <deque>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

namespace torsion::tools::sub {

class LiveView {
 public:
  LiveView(std::string topic, std::FILE* out) : topic_(std::move(topic)), out_(out) {}
  // Records a sample (the JSON that would be printed) and redraws when due.
  void add(const nlohmann::json& sample);
  // Redraws now (e.g. before exiting).
  void draw();

 private:
  [[nodiscard]] static std::string key_of(const nlohmann::json& sample);
  void draw_indicators(std::string& screen) const;
  void draw_spectra(std::string& screen) const;
  void draw_status(std::string& screen) const;
  void draw_alarms(std::string& screen) const;

  std::string topic_;
  std::FILE* out_;
  std::map<std::string, nlohmann::json> latest_;  // by instance key
  std::deque<nlohmann::json> alarms_;             // newest first
  std::uint64_t received_ = 0;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace torsion::tools::sub
