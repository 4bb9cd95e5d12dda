// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/status.hpp"

#include <cstdio>

namespace torsion::daemon::pipeline {

const char* to_string(RunState s) noexcept {
  switch (s) {
    case RunState::starting: return "starting";
    case RunState::running: return "running";
    case RunState::stalled: return "stalled";
    case RunState::failed: return "failed";
    case RunState::stopped: return "stopped";
    case RunState::finished: return "finished";
  }
  return "unknown";
}

namespace {
// Reasons that are losses of samples (the encoder_* and unsized_gap reasons are data defects the
// stream still carries, not samples the pipeline lost).
bool is_loss(const std::string& reason) noexcept {
  return reason == "ring_overrun_newest" || reason == "ring_overrun_oldest" || reason == "result_ring_full" ||
         reason == "unrouted_channel";
}
}  // namespace

std::uint64_t StatusSnapshot::total_drops() const noexcept {
  std::uint64_t n = 0;
  for (const auto& c : channels)
    for (const auto& d : c.drops)
      if (is_loss(d.reason)) n += d.count;
  for (const auto& s : sources)  // every source drop is a loss: host-side, or a plugin loss counter
    for (const auto& d : s.drops) n += d.count;
  return n;
}

std::string StatusSnapshot::summary() const {
  std::string out;
  char buf[256];
  for (const auto& s : sources) {
    std::snprintf(buf, sizeof buf, "%s[%s %.0f/s n=%llu err=%llu] ", s.name.c_str(), to_string(s.state), s.input_rate_hz,
                  static_cast<unsigned long long>(s.samples), static_cast<unsigned long long>(s.errors));
    out += buf;
  }
  for (const auto& c : channels) {
    std::uint64_t drops = 0;
    for (const auto& d : c.drops)
      if (is_loss(d.reason)) drops += d.count;
    std::snprintf(buf, sizeof buf, "%s[%s %s fill=%.2f win=%llu skip=%llu drop=%llu lat=%.1fms] ", c.name.c_str(),
                  to_string(c.state), c.diagnosis.c_str(), c.ring_fill, static_cast<unsigned long long>(c.windows),
                  static_cast<unsigned long long>(c.windows_skipped), static_cast<unsigned long long>(drops),
                  c.latency_last_ms);
    out += buf;
    // Only what is not the quiet default, so a healthy service's line stays short.
    std::string extra;
    if (c.level != "cleared") extra += " level=" + c.level;
    if (c.out_of_band_windows > 0) extra += " out_of_band=" + std::to_string(c.out_of_band_windows);
    if (c.baseline != "off" && c.baseline != "loaded") extra += " baseline=" + c.baseline;
    out.insert(out.size() - 2, extra);
  }
  if (!out.empty()) out.pop_back();
  return out;
}

}  // namespace torsion::daemon::pipeline
