// SPDX-License-Identifier: Apache-2.0
// The product's window step: diag::Chain (built once: plans, buffers) → diag::HealthMonitor.
#include <stdexcept>

#include "daemon/pipeline/window_analyzer.hpp"
#include "diag/chain.hpp"
#include "diag/health_monitor.hpp"

namespace torsion::daemon::pipeline {
namespace {

class DiagAnalyzer final : public WindowAnalyzer {
 public:
  DiagAnalyzer(const ChannelSpec& spec, std::size_t window_samples, double nominal_rate_hz)
      : chain_(spec.chain, spec.machine, window_samples, nominal_rate_hz),
        monitor_(spec.diagnosis, spec.chain.classifier) {}

  void analyze(std::span<const float> window, const diag::WindowContext& ctx, AnalysisRecord& out) noexcept override {
    out.result = chain_.analyze(window, ctx);
    if (const auto change = monitor_.update(out.result)) {
      out.alarm.present = true;
      out.alarm.previous = change->from;
      out.alarm.state = change->to;
      out.alarm.confidence = change->confidence;
      out.alarm.windows_confirming = static_cast<std::uint32_t>(hysteresis_);
    }
    out.health = monitor_.state();
  }

  [[nodiscard]] diag::DiagnosisState health() const noexcept override { return monitor_.state(); }

  int hysteresis_ = 0;

 private:
  diag::Chain chain_;
  diag::HealthMonitor monitor_;
};

}  // namespace

std::unique_ptr<WindowAnalyzer> make_diag_analyzer(const AnalyzerSetup& setup) {
  if (setup.spec == nullptr) throw std::invalid_argument("make_diag_analyzer: no channel spec");
  const ChannelSpec& spec = *setup.spec;
  // Angle-sampled input: the chain's nominal rate is samples/rev x the nominal reference speed.
  double rate = setup.sample_rate_hz;
  if (rate <= 0.0 && setup.samples_per_rev > 0.0) rate = setup.samples_per_rev * spec.machine.nominal_reference_hz();
  if (rate <= 0.0)
    throw std::invalid_argument(
        "no nominal sample rate: give machine.shaft_speed_hz or gearbox.carrier_speed_hz (encoder input), or use a "
        "source that declares its rate (ias input)");
  auto a = std::make_unique<DiagAnalyzer>(spec, setup.window_samples, rate);
  a->hysteresis_ = spec.diagnosis.hysteresis_windows;
  return a;
}

}  // namespace torsion::daemon::pipeline
