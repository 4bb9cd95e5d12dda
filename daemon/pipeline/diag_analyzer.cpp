// SPDX-License-Identifier: Apache-2.0
// The product's window step: diag::Chain (built once: plans, buffers) → diag::HealthMonitor, with
// each operating state's (speed band's) baseline persisted in the state directory
// (baseline_store.hpp).
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <spdlog/spdlog.h>

#include "daemon/pipeline/baseline_store.hpp"
#include "daemon/pipeline/window_analyzer.hpp"
#include "diag/chain.hpp"
#include "diag/health_monitor.hpp"

namespace torsion::daemon::pipeline {
namespace {

enum class Persist : int { off, teaching, loaded, saved, save_failed };
constexpr const char* kPersistNames[] = {"off", "teaching", "loaded", "saved", "save_failed"};

AlarmKind kind_of(diag::MonitorEvent e) noexcept {
  switch (e) {
    case diag::MonitorEvent::state_change: return AlarmKind::state_change;
    case diag::MonitorEvent::level_change: return AlarmKind::level_change;
    case diag::MonitorEvent::taught: return AlarmKind::taught;
  }
  return AlarmKind::state_change;
}

class DiagAnalyzer final : public WindowAnalyzer {
 public:
  DiagAnalyzer(const ChannelSpec& spec, std::size_t window_samples, double nominal_rate_hz)
      : spec_(spec),
        chain_(spec.chain, spec.machine, window_samples, nominal_rate_hz),
        monitor_(spec.diagnosis, spec.chain.classifier),
        persist_(monitor_.bands()),
        save_error_(monitor_.bands()) {
    for (auto& p : persist_) p.store(Persist::off);
    if (!spec.state_dir.empty() && spec.diagnosis.use_baseline) restore();
  }

  void analyze(std::span<const float> window, const diag::WindowContext& ctx, AnalysisRecord& out) noexcept override {
    out.result = chain_.analyze(window, ctx);
    const auto change = monitor_.update(out.result);
    if (change) {
      fill_alarm(*change, out.alarm);
    } else if (reteach_pending_) {  // the re-teach event rides on the first window without a change
      out.alarm.present = true;
      out.alarm.kind = AlarmKind::reteach;
      reteach_pending_ = false;
    }
    out.health = monitor_.state();
    out.level = monitor_.level();
    const auto band = diag::band_of(spec_.diagnosis.speed_bands, out.result.reference_speed_hz);
    out.band_index = band ? static_cast<std::int32_t>(*band) : -1;
    out.band.fill('\0');
    if (band && !spec_.diagnosis.speed_bands.empty()) {
      const std::string& name = spec_.diagnosis.speed_bands[*band].name;
      std::memcpy(out.band.data(), name.data(), std::min(name.size(), kRecordNameLength));
    }
    out.out_of_band_windows = monitor_.out_of_band();
    // Once per band's teach-in, not per window: the one place this hot path touches the disk and the log.
    if (change && change->event == diag::MonitorEvent::taught &&
        persist_[change->band].load(std::memory_order_relaxed) == Persist::teaching)
      save(change->band);
  }

  [[nodiscard]] diag::DiagnosisState health() const noexcept override { return monitor_.state(); }

  [[nodiscard]] BaselineInfo baseline_info() const override {
    // The channel's state is its least settled band's: a failed save, then a teach-in, then a save;
    // with bands, the note lists each band's.
    const auto& bands = spec_.diagnosis.speed_bands;
    Persist worst = Persist::off;
    std::string each;
    for (std::size_t b = 0; b < persist_.size(); ++b) {
      const Persist p = persist_[b].load(std::memory_order_acquire);
      if (rank(p) > rank(worst)) worst = p;
      if (bands.empty()) continue;
      each += (each.empty() ? "" : ", ") + bands[b].name + " " + kPersistNames[static_cast<int>(p)];
      if (p == Persist::save_failed) each += " (" + save_error_[b] + ")";
    }
    BaselineInfo info;
    info.state = kPersistNames[static_cast<int>(worst)];
    if (bands.empty()) info.note = worst == Persist::save_failed ? save_error_[0] : note_;
    else info.note = note_.empty() ? each : each + "; " + note_;
    return info;
  }

  int hysteresis_ = 0;

 private:
  static int rank(Persist p) noexcept {
    switch (p) {
      case Persist::off: return 0;
      case Persist::loaded: return 1;
      case Persist::saved: return 2;
      case Persist::teaching: return 3;
      case Persist::save_failed: return 4;
    }
    return 0;
  }

  std::string label(std::size_t band) const {
    return spec_.diagnosis.speed_bands.empty() ? "" : " band " + spec_.diagnosis.speed_bands[band].name;
  }

  void add_note(const std::string& n) { note_ += (note_.empty() ? "" : "; ") + n; }

  void fill_alarm(const diag::StateChange& c, AlarmEvent& a) const noexcept {
    a.present = true;
    a.kind = kind_of(c.event);
    a.previous = c.from;
    a.state = c.to;
    a.previous_level = c.level_from;
    a.level = c.level_to;
    a.confidence = c.confidence;
    a.windows_confirming =
        static_cast<std::uint32_t>(c.event == diag::MonitorEvent::taught ? spec_.diagnosis.baseline_windows : hysteresis_);
    a.fault = static_cast<std::int8_t>(c.fault);
    a.score_db = c.score_db;
    a.threshold_db = c.threshold_db;
    a.baseline_db = c.baseline_db;
  }

  // Adopts each band's saved baseline, or says why it teaches in. Before the thread starts.
  void restore() {
    const std::string marker = spec_.state_dir + "/reteach-" + spec_.name;
    if (::access(marker.c_str(), F_OK) == 0) {
      add_note("re-teach requested (torsiond --reteach)");
      reteach_pending_ = true;
      spdlog::warn("channel {}: re-teach requested; teaching in afresh", spec_.name);
      ::unlink(marker.c_str());
    }
    if (const std::string pre = pre_band_note(spec_.state_dir, spec_); !pre.empty()) {
      add_note(pre);
      spdlog::warn("channel {}: {}", spec_.name, pre);
    }
    for (std::size_t b = 0; b < monitor_.bands(); ++b) restore_band(b);
  }

  void restore_band(std::size_t b) {
    const std::string path = baseline_path(spec_.state_dir, spec_, b);
    const LoadedBaseline got = load_baseline(spec_.state_dir, spec_, b);
    persist_[b] = Persist::teaching;
    if (got.outcome == LoadedBaseline::Outcome::absent) {
      spdlog::info("channel {}{}: no baseline {}; teaching in ({} windows)", spec_.name, label(b), path,
                   spec_.diagnosis.baseline_windows);
    } else if (got.outcome == LoadedBaseline::Outcome::refused) {
      add_note(got.message);
      spdlog::warn("channel {}{}: {}; teaching in afresh", spec_.name, label(b), got.message);
    } else if (!monitor_.adopt_baseline(got.baseline, b)) {
      const std::string why = "baseline " + path + " refused: its values do not fit (windows " +
                              std::to_string(got.baseline.windows) + ", baseline_windows " +
                              std::to_string(spec_.diagnosis.baseline_windows) + ", or non-finite)";
      add_note(why);
      spdlog::warn("channel {}{}: {}; teaching in afresh", spec_.name, label(b), why);
    } else {
      persist_[b] = Persist::loaded;
      spdlog::info("channel {}{}: baseline loaded from {} ({} windows{}); no teach-in", spec_.name, label(b), path,
                   got.baseline.windows, got.message.empty() ? "" : ", " + got.message);
    }
  }

  void save(std::size_t b) noexcept {
    try {
      save_baseline(spec_.state_dir, spec_, monitor_.baseline(b), b);
      spdlog::info("channel {}{}: teach-in complete; baseline saved to {}", spec_.name, label(b),
                   baseline_path(spec_.state_dir, spec_, b));
      persist_[b].store(Persist::saved, std::memory_order_release);
    } catch (const std::exception& e) {
      save_error_[b] = e.what();
      spdlog::error("channel {}{}: baseline not saved: {}; the next start teaches in again", spec_.name, label(b),
                    e.what());
      persist_[b].store(Persist::save_failed, std::memory_order_release);
    }
  }

  const ChannelSpec& spec_;
  diag::Chain chain_;
  diag::HealthMonitor monitor_;
  std::vector<std::atomic<Persist>> persist_;  // per band
  std::vector<std::string> save_error_;        // per band: written once, before its persist_ becomes save_failed
  std::string note_;                           // set before the analysis thread starts
  bool reteach_pending_ = false;               // analysis thread only (after construction)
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
