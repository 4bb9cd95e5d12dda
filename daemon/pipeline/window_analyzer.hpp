// SPDX-License-Identifier: Apache-2.0
#pragma once
// The per-window step of a channel: the diagnostic chain and the health monitor behind one small
// interface, so the pipeline's threading is testable with a stand-in and the real step
// (DiagAnalyzer: diag::Chain → diag::HealthMonitor) is built once per channel at start-up.

#include <functional>
#include <memory>
#include <span>
#include <string>

#include "daemon/pipeline/pipeline_config.hpp"
#include "daemon/pipeline/result_ring.hpp"
#include "diag/window_result.hpp"

namespace torsion::daemon::pipeline {

class WindowAnalyzer {
 public:
  virtual ~WindowAnalyzer() = default;
  // Analyses one window: fills out.result, out.health and out.alarm. Hot path: noexcept, no
  // allocation, no log (the construction did all of that).
  virtual void analyze(std::span<const float> window, const diag::WindowContext& ctx, AnalysisRecord& out) noexcept = 0;
  // The hysteresis-filtered health state after the last window.
  [[nodiscard]] virtual diag::DiagnosisState health() const noexcept = 0;
  // The persisted baseline (baseline_store.hpp), for Status: state "off" (not persisted),
  // "teaching", "loaded", "saved", "save_failed"; note says why (a refused file, a failed write).
  struct BaselineInfo {
    std::string state = "off";
    std::string note;
  };
  [[nodiscard]] virtual BaselineInfo baseline_info() const { return {}; }
};

// What a channel's analyzer is built from: its spec and the window geometry in use.
struct AnalyzerSetup {
  const ChannelSpec* spec = nullptr;
  std::size_t window_samples = 0;
  double sample_rate_hz = 0.0;   // time-sampled input; 0 for angle-sampled
  double samples_per_rev = 0.0;  // angle-sampled input (encoder: R); 0 for time-sampled
};

using AnalyzerFactory = std::function<std::unique_ptr<WindowAnalyzer>(const AnalyzerSetup&)>;

// diag::Chain + diag::HealthMonitor (the product's analyzer). Throws with context when the
// channel's chain/machine/diagnosis parameters cannot work.
std::unique_ptr<WindowAnalyzer> make_diag_analyzer(const AnalyzerSetup& setup);

}  // namespace torsion::daemon::pipeline
