// SPDX-License-Identifier: Apache-2.0
#pragma once
// Helpers for pipeline tests: typed specs, a stand-in analyzer, waiting on status.
#include <atomic>
#include <chrono>
#include <functional>
#include <stdexcept>
#include <thread>

#include "daemon/pipeline/pipeline.hpp"

namespace torsion::daemon::pipeline::testing {

// Records the window's mean; optionally burns time (to force ring overruns).
class FakeAnalyzer final : public WindowAnalyzer {
 public:
  explicit FakeAnalyzer(std::chrono::microseconds cost) : cost_(cost) {}
  void analyze(std::span<const float> window, const diag::WindowContext& ctx, AnalysisRecord& out) noexcept override {
    if (cost_.count() > 0) std::this_thread::sleep_for(cost_);
    out.result = diag::WindowResult{};
    out.result.samples = static_cast<std::uint32_t>(window.size());
    out.result.sample_rate_hz = ctx.sample_rate_hz > 0 ? ctx.sample_rate_hz : ctx.samples_per_rev * ctx.speed_hz;
    out.result.diagnosis.state = diag::DiagnosisState::healthy;
    out.health = diag::DiagnosisState::healthy;
  }
  diag::DiagnosisState health() const noexcept override { return diag::DiagnosisState::healthy; }

 private:
  std::chrono::microseconds cost_;
};

inline AnalyzerFactory fake_factory(std::chrono::microseconds cost = std::chrono::microseconds(0)) {
  return [cost](const AnalyzerSetup&) { return std::make_unique<FakeAnalyzer>(cost); };
}

inline SourceSpec source(const std::string& name, const std::string& plugin, nlohmann::json options = nlohmann::json::object()) {
  SourceSpec s;
  s.name = name;
  s.plugin = plugin;
  s.options = std::move(options);
  return s;
}

inline ChannelSpec channel(const std::string& name, std::size_t source_index, ChannelInput input, std::size_t length,
                           std::size_t hop, std::uint32_t source_channel = 0) {
  ChannelSpec c;
  c.name = name;
  c.source = source_index;
  c.source_channel = source_channel;
  c.input = input;
  c.window.length = static_cast<double>(length);
  c.window.hop = static_cast<double>(hop);
  c.ring.capacity = 1 << 16;
  return c;
}

// Throw (failing the test) when the name is absent.
inline const ChannelStatus& find_channel(const StatusSnapshot& s, const std::string& name) {
  for (const auto& c : s.channels)
    if (c.name == name) return c;
  throw std::out_of_range("no channel " + name);
}
inline const SourceStatus& find_source(const StatusSnapshot& s, const std::string& name) {
  for (const auto& c : s.sources)
    if (c.name == name) return c;
  throw std::out_of_range("no source " + name);
}
inline std::uint64_t drop(const std::vector<DropCount>& drops, const std::string& reason) {
  for (const auto& d : drops)
    if (d.reason == reason) return d.count;
  return 0;
}

// Polls `pred(status)` until true or the timeout passes; returns the last snapshot's verdict.
inline bool wait_for(const Pipeline& p, const std::function<bool(const StatusSnapshot&)>& pred,
                     std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred(p.status())) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return pred(p.status());
}

}  // namespace torsion::daemon::pipeline::testing
