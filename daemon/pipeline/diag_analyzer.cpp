// SPDX-License-Identifier: Apache-2.0
// The product's window step: diag::Chain (built once: plans, buffers) → diag::HealthMonitor, with
// the monitor's baseline persisted in the state directory (baseline_store.hpp).
#include <unistd.h>

#include <atomic>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "daemon/pipeline/baseline_store.hpp"
#include "daemon/pipeline/window_analyzer.hpp"
#include "diag/chain.hpp"
#include "diag/health_monitor.hpp"

namespace torsion::daemon::pipeline {
namespace {

enum class Persist : int { off, teaching, loaded, saved, save_failed };

class DiagAnalyzer final : public WindowAnalyzer {
 public:
  DiagAnalyzer(const ChannelSpec& spec, std::size_t window_samples, double nominal_rate_hz)
      : spec_(spec),
        chain_(spec.chain, spec.machine, window_samples, nominal_rate_hz),
        monitor_(spec.diagnosis, spec.chain.classifier) {
    if (!spec.state_dir.empty() && spec.diagnosis.use_baseline) restore();
  }

  void analyze(std::span<const float> window, const diag::WindowContext& ctx, AnalysisRecord& out) noexcept override {
    out.result = chain_.analyze(window, ctx);
    const bool was_teaching = monitor_.teaching();
    if (const auto change = monitor_.update(out.result)) {
      out.alarm.present = true;
      out.alarm.previous = change->from;
      out.alarm.state = change->to;
      out.alarm.confidence = change->confidence;
      out.alarm.windows_confirming = static_cast<std::uint32_t>(hysteresis_);
    }
    out.health = monitor_.state();
    // Once per teach-in, not per window: the one place this hot path touches the disk and the log.
    if (was_teaching && !monitor_.teaching() && persist_.load(std::memory_order_relaxed) == Persist::teaching) save();
  }

  [[nodiscard]] diag::DiagnosisState health() const noexcept override { return monitor_.state(); }

  [[nodiscard]] BaselineInfo baseline_info() const override {
    static constexpr const char* kNames[] = {"off", "teaching", "loaded", "saved", "save_failed"};
    const Persist p = persist_.load(std::memory_order_acquire);
    BaselineInfo info;
    info.state = kNames[static_cast<int>(p)];
    info.note = p == Persist::save_failed ? save_error_ : note_;
    return info;
  }

  int hysteresis_ = 0;

 private:
  // Adopts the channel's saved baseline, or says why it teaches in. Before the thread starts.
  void restore() {
    const std::string marker = spec_.state_dir + "/reteach-" + spec_.name;
    if (::access(marker.c_str(), F_OK) == 0) {
      note_ = "re-teach requested (torsiond --reteach)";
      spdlog::warn("channel {}: re-teach requested; teaching in afresh", spec_.name);
      ::unlink(marker.c_str());
    }
    const LoadedBaseline got = load_baseline(spec_.state_dir, spec_);
    persist_ = Persist::teaching;
    if (got.outcome == LoadedBaseline::Outcome::absent) {
      spdlog::info("channel {}: no baseline {}; teaching in ({} windows)", spec_.name,
                   baseline_path(spec_.state_dir, spec_.name), spec_.diagnosis.baseline_windows);
    } else if (got.outcome == LoadedBaseline::Outcome::refused) {
      note_ = got.message;
      spdlog::warn("channel {}: {}; teaching in afresh", spec_.name, got.message);
    } else if (!monitor_.adopt_baseline(got.baseline)) {
      note_ = "baseline " + baseline_path(spec_.state_dir, spec_.name) + " refused: its values do not fit (windows " +
              std::to_string(got.baseline.windows) + ", baseline_windows " +
              std::to_string(spec_.diagnosis.baseline_windows) + ", or non-finite)";
      spdlog::warn("channel {}: {}; teaching in afresh", spec_.name, note_);
    } else {
      persist_ = Persist::loaded;
      spdlog::info("channel {}: baseline loaded from {} ({} windows); no teach-in", spec_.name,
                   baseline_path(spec_.state_dir, spec_.name), got.baseline.windows);
    }
  }

  void save() noexcept {
    try {
      save_baseline(spec_.state_dir, spec_, monitor_.baseline());
      spdlog::info("channel {}: teach-in complete; baseline saved to {}", spec_.name,
                   baseline_path(spec_.state_dir, spec_.name));
      persist_.store(Persist::saved, std::memory_order_release);
    } catch (const std::exception& e) {
      save_error_ = e.what();
      spdlog::error("channel {}: baseline not saved: {}; the next start teaches in again", spec_.name, e.what());
      persist_.store(Persist::save_failed, std::memory_order_release);
    }
  }

  const ChannelSpec& spec_;
  diag::Chain chain_;
  diag::HealthMonitor monitor_;
  std::atomic<Persist> persist_{Persist::off};
  std::string note_;        // set before the analysis thread starts
  std::string save_error_;  // written before persist_ becomes save_failed (release)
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
