// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/drop_watch.hpp"

#include <cstdio>

namespace torsion::daemon::app {

std::vector<std::string> DropWatch::update(const pipeline::StatusSnapshot& s, std::chrono::steady_clock::time_point now) {
  std::vector<std::string> lines;
  for (const auto& src : s.sources) {
    std::string line = check("source '" + src.name + "'", src.drops, src.input_rate_hz, now);
    if (!line.empty()) lines.push_back(std::move(line));
  }
  for (const auto& ch : s.channels) {
    std::string line = check("channel '" + ch.name + "'", ch.drops, ch.input_rate_hz, now);
    if (!line.empty()) lines.push_back(std::move(line) + "; " + std::to_string(ch.windows) + " window(s) analysed");
  }
  return lines;
}

std::string DropWatch::check(const std::string& what, const std::vector<pipeline::DropCount>& drops, double rate_hz,
                             std::chrono::steady_clock::time_point now) {
  Seen& seen = seen_[what];
  if (seen.warned && now - seen.last_warning < period_) return {};
  std::string reasons;
  std::uint64_t grown = 0, total = 0;
  for (const auto& d : drops) {
    total += d.count;
    const std::uint64_t before = seen.reported[d.reason];
    if (d.count <= before) continue;
    grown += d.count - before;
    reasons += (reasons.empty() ? "" : ", ") + d.reason + " " + std::to_string(d.count - before);
  }
  if (grown == 0) return {};
  for (const auto& d : drops) seen.reported[d.reason] = d.count;
  const double since_s = seen.warned ? std::chrono::duration<double>(now - seen.last_warning).count() : 0.0;
  seen.warned = true;
  seen.last_warning = now;
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.4g", rate_hz);
  return what + ": " + std::to_string(grown) + " samples dropped" +
         (since_s > 0 ? " in the last " + std::to_string(static_cast<long long>(since_s)) + " s" : std::string()) +
         " (" + reasons + "), " + std::to_string(total) + " since start, input " + rate +
         " samples/s: the pipeline does not keep up with this input";
}

}  // namespace torsion::daemon::app
