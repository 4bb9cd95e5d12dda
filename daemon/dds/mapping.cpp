// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/mapping.hpp"

#include "daemon/dds/json_codec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace torsion::daemon::dds {
namespace {

constexpr std::uint32_t kWindowFlagShift = 16;

// hz / reference, or 0 when the reference is unknown.
double to_order(double hz, double reference_hz) noexcept {
  return reference_hz > 0.0 && std::isfinite(reference_hz) ? hz / reference_hz : 0.0;
}

std::string_view record_name(const pipeline::AnalysisRecord& r) noexcept {
  std::size_t n = 0;
  while (n < r.channel_name.size() && r.channel_name[n] != '\0') ++n;
  return {r.channel_name.data(), n};
}

template <std::size_t N>
std::uint64_t fill_drops(const std::vector<pipeline::DropCount>& in,
                         std::array<torsion_topics_DropCount, N>& storage, torsion_topics_DropCount*& buffer,
                         std::uint32_t& length) noexcept {
  std::size_t n = in.size() < N ? in.size() : N;
  for (std::size_t i = 0; i < n; ++i) {
    set_string(storage[i].reason, in[i].reason);
    storage[i].count = in[i].count;
  }
  buffer = storage.data();
  length = static_cast<std::uint32_t>(n);
  return in.size() - n;
}

template <class Seq, class T>
void point(Seq& seq, T* buffer, std::uint32_t length, std::uint32_t maximum) noexcept {
  seq._buffer = buffer;
  seq._length = length;
  seq._maximum = maximum;
  seq._release = false;  // storage is ours, never freed by DDS
}

// One line a person reads in a log or on a dashboard: what happened and why.
void alarm_message(const pipeline::AnalysisRecord& r, Alarm& out) noexcept {
  const pipeline::AlarmEvent& a = r.alarm;
  const std::string_view ch = record_name(r);
  const std::string_view from = diagnosis_name(out.previous);
  const std::string_view to = diagnosis_name(out.state);
  const bool has_band = r.band[0] != '\0';
  const char* band_sep = has_band ? " band " : "";
  const char* band = has_band ? r.band.data() : "";
  const int n = static_cast<int>(ch.size());
  switch (a.kind) {
    case pipeline::AlarmKind::reteach:
      std::snprintf(out.message, sizeof out.message, "%.*s: re-teach requested (torsiond --reteach): teaching in afresh",
                    n, ch.data());
      return;
    case pipeline::AlarmKind::taught:
      std::snprintf(out.message, sizeof out.message, "%.*s%s%s: teach-in complete (%u windows), %.*s -> %.*s", n,
                    ch.data(), band_sep, band, a.windows_confirming, static_cast<int>(from.size()), from.data(),
                    static_cast<int>(to.size()), to.data());
      return;
    default: break;
  }
  const std::string_view lv = level_name(out.level);
  const int ln = static_cast<int>(lv.size());
  if (a.fault < 0) {
    std::snprintf(out.message, sizeof out.message, "%.*s%s%s: %.*s -> %.*s (%.*s) after %u windows", n, ch.data(),
                  band_sep, band, static_cast<int>(from.size()), from.data(), static_cast<int>(to.size()), to.data(), ln,
                  lv.data(), a.windows_confirming);
    return;
  }
  std::snprintf(out.message, sizeof out.message,
                "%.*s%s%s: %.*s -> %.*s (%.*s) after %u windows: score %.1f dB, threshold %.1f, baseline %.1f", n,
                ch.data(), band_sep, band, static_cast<int>(from.size()), from.data(), static_cast<int>(to.size()), to.data(),
                ln, lv.data(), a.windows_confirming, a.score_db, a.threshold_db, a.baseline_db);
}

}  // namespace

torsion_topics_DiagnosisState to_idl(diag::DiagnosisState state) noexcept {
  switch (state) {
    case diag::DiagnosisState::healthy: return torsion_topics_DIAGNOSIS_HEALTHY;
    case diag::DiagnosisState::inner_race: return torsion_topics_DIAGNOSIS_INNER_RACE;
    case diag::DiagnosisState::outer_race: return torsion_topics_DIAGNOSIS_OUTER_RACE;
    case diag::DiagnosisState::ball: return torsion_topics_DIAGNOSIS_BALL;
    case diag::DiagnosisState::unknown: return torsion_topics_DIAGNOSIS_UNKNOWN;
  }
  return torsion_topics_DIAGNOSIS_UNKNOWN;
}

torsion_topics_FaultFamily to_idl(diag::FamilyKind kind) noexcept {
  switch (kind) {
    case diag::FamilyKind::inner_race: return torsion_topics_FAMILY_INNER_RACE;
    case diag::FamilyKind::outer_race: return torsion_topics_FAMILY_OUTER_RACE;
    case diag::FamilyKind::ball: return torsion_topics_FAMILY_BALL;
    case diag::FamilyKind::cage: return torsion_topics_FAMILY_CAGE;
    case diag::FamilyKind::race_rotation: return torsion_topics_FAMILY_RACE_ROTATION;
  }
  return torsion_topics_FAMILY_RACE_ROTATION;
}

torsion_topics_RunState to_idl(pipeline::RunState state) noexcept {
  switch (state) {
    case pipeline::RunState::starting: return torsion_topics_RUN_STARTING;
    case pipeline::RunState::running: return torsion_topics_RUN_RUNNING;
    case pipeline::RunState::stalled: return torsion_topics_RUN_STALLED;
    case pipeline::RunState::failed: return torsion_topics_RUN_FAILED;
    case pipeline::RunState::stopped: return torsion_topics_RUN_STOPPED;
    case pipeline::RunState::finished: return torsion_topics_RUN_FINISHED;
  }
  return torsion_topics_RUN_STOPPED;
}

torsion_topics_AlarmLevel to_idl(diag::AlarmLevel level) noexcept {
  switch (level) {
    case diag::AlarmLevel::cleared: return torsion_topics_LEVEL_CLEARED;
    case diag::AlarmLevel::alert: return torsion_topics_LEVEL_ALERT;
    case diag::AlarmLevel::danger: return torsion_topics_LEVEL_DANGER;
  }
  return torsion_topics_LEVEL_CLEARED;
}

torsion_topics_AlarmEventKind to_idl(pipeline::AlarmKind kind) noexcept {
  switch (kind) {
    case pipeline::AlarmKind::state_change: return torsion_topics_EVENT_STATE_CHANGE;
    case pipeline::AlarmKind::level_change: return torsion_topics_EVENT_LEVEL_CHANGE;
    case pipeline::AlarmKind::taught: return torsion_topics_EVENT_TEACH_IN;
    case pipeline::AlarmKind::reteach: return torsion_topics_EVENT_RETEACH;
  }
  return torsion_topics_EVENT_STATE_CHANGE;
}

torsion_topics_AlarmLevel level_from_name(std::string_view name) noexcept {
  if (name == "alert") return torsion_topics_LEVEL_ALERT;
  if (name == "danger") return torsion_topics_LEVEL_DANGER;
  return torsion_topics_LEVEL_CLEARED;
}

torsion_topics_DiagnosisState diagnosis_from_name(std::string_view name) noexcept {
  if (name == "healthy") return torsion_topics_DIAGNOSIS_HEALTHY;
  if (name == "inner_race") return torsion_topics_DIAGNOSIS_INNER_RACE;
  if (name == "outer_race") return torsion_topics_DIAGNOSIS_OUTER_RACE;
  if (name == "ball") return torsion_topics_DIAGNOSIS_BALL;
  return torsion_topics_DIAGNOSIS_UNKNOWN;
}

std::uint32_t quality_flags(const pipeline::AnalysisRecord& record) noexcept {
  return (record.result.flags & ~(0xFFu << kWindowFlagShift)) | ((record.window_flags & 0xFFu) << kWindowFlagShift);
}

void to_fault_indicators(const pipeline::AnalysisRecord& r, FaultIndicators& out,
                         FamilyBuffer& families) noexcept {
  const diag::WindowResult& w = r.result;
  const double ref_hz = w.reference_speed_hz;
  out = FaultIndicators{};
  set_string(out.channel, record_name(r));
  out.window_index = r.window_index;
  out.window_start_ns = r.window_start_ns;
  out.window_end_ns = r.window_end_ns;
  out.analyzed_ns = r.analyzed_ns;
  out.latency_ms = r.latency_ms;
  out.samples = w.samples;
  out.sample_rate_hz = w.sample_rate_hz;
  out.revolutions = r.revolutions;
  out.carrier_speed_hz = r.mean_speed_rad_s / (2.0 * std::numbers::pi);
  out.reference_speed_hz = ref_hz;
  out.rms = w.rms;
  out.crest_factor = w.crest_factor;
  out.kurtosis_raw = w.kurtosis_raw;
  out.kurtosis_lp = w.kurtosis_lp;
  out.kurtosis_med = w.kurtosis_med;
  out.lp_order = w.lp_order;
  out.med_iterations = w.med_iterations;
  out.band.low_hz = w.band_low_hz;
  out.band.high_hz = w.band_high_hz;
  out.band.low_order = to_order(w.band_low_hz, ref_hz);
  out.band.high_order = to_order(w.band_high_hz, ref_hz);
  out.band.spectral_kurtosis = w.band_sk;
  const std::size_t n = w.family_count < diag::kMaxFamilies ? w.family_count : diag::kMaxFamilies;
  for (std::size_t i = 0; i < n; ++i) {
    const diag::FamilyResult& f = w.families[i];
    auto& o = families[i];
    o.family = to_idl(f.kind);
    o.evaluated = f.evaluated;
    o.expected_hz = f.expected_hz;
    o.found_hz = f.found_hz;
    o.expected_order = f.expected_order;
    o.found_order = to_order(f.found_hz, ref_hz);
    o.snr_db = f.snr_db;
    o.sideband_snr_db = f.sideband_snr_db;
    o.harmonics = f.harmonics;
    o.harmonics_found = f.harmonics_found;
  }
  point(out.families, families.data(), static_cast<std::uint32_t>(n),
        static_cast<std::uint32_t>(families.size()));
  out.diagnosis = to_idl(w.diagnosis.state);
  out.confidence = w.diagnosis.confidence;
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i) out.scores_db[i] = w.diagnosis.scores_db[i];
  out.health = to_idl(r.health);
  out.quality_flags = quality_flags(r);
  out.gap_samples = r.gap_samples;
  out.level = to_idl(r.level);
  out.in_band = r.band_index >= 0;
  set_string(out.speed_band, std::string_view(r.band.data()));
  out.out_of_band_windows = r.out_of_band_windows;
}

bool to_order_spectrum(const pipeline::AnalysisRecord& r, torsion_topics_SpectrumKind kind,
                       OrderSpectrum& out) noexcept {
  const diag::OrderSpectrum& s =
      kind == torsion_topics_SPECTRUM_RAW_IAS ? r.result.raw_spectrum : r.result.envelope_spectrum;
  const std::uint32_t bins = s.bins < diag::kMaxSpectrumBins ? s.bins : static_cast<std::uint32_t>(diag::kMaxSpectrumBins);
  out = OrderSpectrum{};
  if (bins == 0) return false;
  set_string(out.channel, record_name(r));
  out.kind = kind;
  out.window_index = r.window_index;
  out.window_start_ns = r.window_start_ns;
  out.window_end_ns = r.window_end_ns;
  out.reference_speed_hz = r.result.reference_speed_hz;
  out.first_order = 0.0;
  out.order_resolution = s.order_step;
  // dds_write only reads the buffer; the C type has no const sequence.
  point(out.magnitudes, const_cast<float*>(s.amplitude.data()), bins, bins);
  return true;
}

bool to_alarm(const pipeline::AnalysisRecord& r, Alarm& out) noexcept {
  out = Alarm{};
  const pipeline::AlarmEvent& a = r.alarm;
  if (!a.present) return false;
  const std::string_view channel = record_name(r);
  set_string(out.channel, channel);
  out.alarm_index = a.alarm_index;
  out.window_index = r.window_index;
  out.timestamp_ns = r.window_end_ns;
  out.previous = to_idl(a.previous);
  out.state = to_idl(a.state);
  out.confidence = a.confidence;
  out.windows_confirming = a.windows_confirming;
  out.event = to_idl(a.kind);
  out.previous_level = to_idl(a.previous_level);
  out.level = to_idl(a.level);
  set_string(out.speed_band, std::string_view(r.band.data()));
  out.fault = a.fault >= 0 && a.fault < static_cast<int>(diag::kFaultKinds)
                  ? to_idl(static_cast<diag::DiagnosisState>(a.fault + 1))  // score order: inner, outer, ball
                  : torsion_topics_DIAGNOSIS_UNKNOWN;
  out.score_db = a.score_db;
  out.threshold_db = a.threshold_db;
  out.baseline_db = a.baseline_db;
  // An event that changes no state informs; a change is cleared (healthy), info (unknown) or an alarm.
  const bool informs = a.kind == pipeline::AlarmKind::reteach || (a.kind == pipeline::AlarmKind::taught && a.previous == a.state);
  if (informs || a.state == diag::DiagnosisState::unknown) out.severity = torsion_topics_SEVERITY_INFO;
  else if (a.state == diag::DiagnosisState::healthy) out.severity = torsion_topics_SEVERITY_CLEARED;
  else out.severity = torsion_topics_SEVERITY_ALARM;
  alarm_message(r, out);
  return true;
}

StatusBuffers::StatusBuffers()
    : sources(torsion_topics_kMaxStatusSources),
      channels(torsion_topics_kMaxStatusChannels),
      source_drops(torsion_topics_kMaxStatusSources),
      source_counters(torsion_topics_kMaxStatusSources),
      channel_drops(torsion_topics_kMaxStatusChannels) {}

void to_status(const pipeline::StatusSnapshot& snap, const std::string& node, const PublisherCounters& counters,
               StatusBuffers& b, Status& out) noexcept {
  out = Status{};
  set_string(out.node, node);
  out.timestamp_ns = snap.timestamp_ns;
  out.uptime_s = snap.uptime_s;
  out.progress = snap.progress;
  out.published = counters.published;
  out.publish_errors = counters.errors;
  std::uint64_t truncated = 0;

  const std::size_t ns = std::min(snap.sources.size(), b.sources.size());
  truncated += snap.sources.size() - ns;
  for (std::size_t i = 0; i < ns; ++i) {
    const auto& in = snap.sources[i];
    auto& o = b.sources[i];
    o = torsion_topics_SourceStatus{};
    set_string(o.name, in.name);
    set_string(o.plugin, in.plugin);
    o.state = to_idl(in.state);
    set_string(o.last_error, in.last_error);
    o.input_rate_hz = in.input_rate_hz;
    o.samples = in.samples;
    o.gaps = in.gaps;
    o.restarts = in.restarts;
    o.stalls = in.stalls;
    o.errors = in.errors;
    o.uptime_s = in.uptime_s;
    truncated += fill_drops(in.drops, b.source_drops[i], o.drops._buffer, o.drops._length);
    o.drops._maximum = torsion_topics_kMaxDropReasons;
    o.drops._release = false;
    truncated += fill_drops(in.counters, b.source_counters[i], o.counters._buffer, o.counters._length);
    o.counters._maximum = torsion_topics_kMaxDropReasons;
    o.counters._release = false;
  }
  point(out.sources, b.sources.data(), static_cast<std::uint32_t>(ns), static_cast<std::uint32_t>(b.sources.size()));

  const std::size_t nc = std::min(snap.channels.size(), b.channels.size());
  truncated += snap.channels.size() - nc;
  for (std::size_t i = 0; i < nc; ++i) {
    const auto& in = snap.channels[i];
    auto& o = b.channels[i];
    o = torsion_topics_ChannelStatus{};
    set_string(o.name, in.name);
    set_string(o.source, in.source);
    o.state = to_idl(in.state);
    o.diagnosis = diagnosis_from_name(in.diagnosis);
    o.input_rate_hz = in.input_rate_hz;
    o.ring_fill = in.ring_fill;
    o.ring_capacity = in.ring_capacity;
    o.samples = in.samples;
    o.gaps = in.gaps;
    o.lost_samples = in.lost_samples;
    o.windows = in.windows;
    o.windows_skipped = in.windows_skipped;
    o.windows_flagged = in.windows_flagged;
    o.alarms = in.alarms;
    o.latency_last_ms = in.latency_last_ms;
    o.latency_max_ms = in.latency_max_ms;
    o.latency_mean_ms = in.latency_mean_ms;
    set_string(o.baseline, in.baseline);
    set_string(o.baseline_note, in.baseline_note);
    o.level = level_from_name(in.level);
    set_string(o.speed_band, in.band);
    o.in_band = in.in_band;
    o.out_of_band_windows = in.out_of_band_windows;
    truncated += fill_drops(in.drops, b.channel_drops[i], o.drops._buffer, o.drops._length);
    o.drops._maximum = torsion_topics_kMaxDropReasons;
    o.drops._release = false;
  }
  point(out.channels, b.channels.data(), static_cast<std::uint32_t>(nc), static_cast<std::uint32_t>(b.channels.size()));
  out.truncated = truncated;
}

}  // namespace torsion::daemon::dds
