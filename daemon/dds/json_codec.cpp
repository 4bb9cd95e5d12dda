// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/json_codec.hpp"

#include <array>
#include <cmath>
#include <utility>

namespace torsion::daemon::dds {
namespace {

using nlohmann::json;

// NaN/Inf are not JSON: render them as null so jq and dashboards keep parsing.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json drops_json(const torsion_topics_DropCount* drops, std::uint32_t n) {
  json out = json::object();
  for (std::uint32_t i = 0; i < n; ++i) out[drops[i].reason] = drops[i].count;
  return out;
}

}  // namespace

std::string_view diagnosis_name(torsion_topics_DiagnosisState state) noexcept {
  switch (state) {
    case torsion_topics_DIAGNOSIS_UNKNOWN: return "unknown";
    case torsion_topics_DIAGNOSIS_HEALTHY: return "healthy";
    case torsion_topics_DIAGNOSIS_INNER_RACE: return "inner_race";
    case torsion_topics_DIAGNOSIS_OUTER_RACE: return "outer_race";
    case torsion_topics_DIAGNOSIS_BALL: return "ball";
  }
  return "invalid";
}

std::string_view family_name(torsion_topics_FaultFamily family) noexcept {
  switch (family) {
    case torsion_topics_FAMILY_INNER_RACE: return "inner_race";
    case torsion_topics_FAMILY_OUTER_RACE: return "outer_race";
    case torsion_topics_FAMILY_BALL: return "ball";
    case torsion_topics_FAMILY_CAGE: return "cage";
    case torsion_topics_FAMILY_RACE_ROTATION: return "race_rotation";
  }
  return "invalid";
}

std::string_view spectrum_kind_name(torsion_topics_SpectrumKind kind) noexcept {
  switch (kind) {
    case torsion_topics_SPECTRUM_RAW_IAS: return "raw_ias";
    case torsion_topics_SPECTRUM_ENVELOPE: return "envelope";
  }
  return "invalid";
}

std::string_view run_state_name(torsion_topics_RunState state) noexcept {
  switch (state) {
    case torsion_topics_RUN_STARTING: return "starting";
    case torsion_topics_RUN_RUNNING: return "running";
    case torsion_topics_RUN_STALLED: return "stalled";
    case torsion_topics_RUN_FAILED: return "failed";
    case torsion_topics_RUN_STOPPED: return "stopped";
    case torsion_topics_RUN_FINISHED: return "finished";
  }
  return "invalid";
}

std::string_view severity_name(torsion_topics_AlarmSeverity severity) noexcept {
  switch (severity) {
    case torsion_topics_SEVERITY_CLEARED: return "cleared";
    case torsion_topics_SEVERITY_INFO: return "info";
    case torsion_topics_SEVERITY_ALARM: return "alarm";
  }
  return "invalid";
}

std::string_view level_name(torsion_topics_AlarmLevel level) noexcept {
  switch (level) {
    case torsion_topics_LEVEL_CLEARED: return "cleared";
    case torsion_topics_LEVEL_ALERT: return "alert";
    case torsion_topics_LEVEL_DANGER: return "danger";
  }
  return "invalid";
}

std::string_view event_name(torsion_topics_AlarmEventKind kind) noexcept {
  switch (kind) {
    case torsion_topics_EVENT_STATE_CHANGE: return "state_change";
    case torsion_topics_EVENT_LEVEL_CHANGE: return "level_change";
    case torsion_topics_EVENT_TEACH_IN: return "teach_in";
    case torsion_topics_EVENT_RETEACH: return "reteach";
  }
  return "invalid";
}

json quality_flag_names(std::uint32_t flags) {
  static constexpr std::array<std::pair<std::uint32_t, const char*>, 22> kNames{{
      {torsion_topics_QUALITY_GAP, "gap"},
      {torsion_topics_QUALITY_ENCODER_ERRORS, "encoder_errors"},
      {torsion_topics_QUALITY_CLIPPED, "clipped"},
      {torsion_topics_QUALITY_NON_FINITE, "non_finite"},
      {torsion_topics_QUALITY_CONSTANT, "constant"},
      {torsion_topics_QUALITY_TOO_SHORT, "too_short"},
      {torsion_topics_QUALITY_TOO_LONG, "too_long"},
      {torsion_topics_QUALITY_BAD_RATE, "bad_rate"},
      {torsion_topics_QUALITY_NO_SPEED, "no_speed"},
      {torsion_topics_QUALITY_SPEED_MISMATCH, "speed_mismatch"},
      {torsion_topics_QUALITY_NARROW_BAND, "narrow_band"},
      {torsion_topics_QUALITY_LP_FAILED, "lp_failed"},
      {torsion_topics_QUALITY_MED_FAILED, "med_failed"},
      {torsion_topics_QUALITY_MED_NOT_CONVERGED, "med_not_converged"},
      {torsion_topics_QUALITY_OUTLIERS, "outliers"},
      {torsion_topics_QUALITY_DROPOUT, "dropout"},
      {torsion_topics_QUALITY_DENORMAL, "denormal"},
      {torsion_topics_QUALITY_TRUNCATED, "truncated"},
      {torsion_topics_QUALITY_ENVELOPE_FAILED, "envelope_failed"},
      {torsion_topics_QUALITY_WINDOW_GAP, "window_gap"},
      {torsion_topics_QUALITY_WINDOW_BAD_SAMPLE, "window_bad_sample"},
      {torsion_topics_QUALITY_WINDOW_DISORDER, "window_disorder"},
  }};
  json out = json::array();
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if ((flags & bit) != 0) out.push_back(name);
  }
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1) {  // bits a newer daemon may set
    if ((flags & bit) != 0 && (known & bit) == 0) out.push_back("bit_" + std::to_string(__builtin_ctz(bit)));
  }
  return out;
}

json to_json(const FaultIndicators& s) {
  json families = json::array();
  for (std::uint32_t i = 0; i < s.families._length; ++i) {
    const auto& f = s.families._buffer[i];
    families.push_back({{"family", family_name(f.family)},
                        {"evaluated", f.evaluated},
                        {"expected_hz", number(f.expected_hz)},
                        {"found_hz", number(f.found_hz)},
                        {"expected_order", number(f.expected_order)},
                        {"found_order", number(f.found_order)},
                        {"snr_db", number(f.snr_db)},
                        {"sideband_snr_db", number(f.sideband_snr_db)},
                        {"harmonics", f.harmonics},
                        {"harmonics_found", f.harmonics_found}});
  }
  return {{"channel", s.channel},
          {"window_index", s.window_index},
          {"window_start_ns", s.window_start_ns},
          {"window_end_ns", s.window_end_ns},
          {"analyzed_ns", s.analyzed_ns},
          {"latency_ms", number(s.latency_ms)},
          {"samples", s.samples},
          {"sample_rate_hz", number(s.sample_rate_hz)},
          {"revolutions", number(s.revolutions)},
          {"carrier_speed_hz", number(s.carrier_speed_hz)},
          {"reference_speed_hz", number(s.reference_speed_hz)},
          {"rms", number(s.rms)},
          {"crest_factor", number(s.crest_factor)},
          {"kurtosis", {{"raw", number(s.kurtosis_raw)},
                        {"lp", number(s.kurtosis_lp)},
                        {"med", number(s.kurtosis_med)}}},
          {"lp_order", s.lp_order},
          {"med_iterations", s.med_iterations},
          {"band", {{"low_hz", number(s.band.low_hz)},
                    {"high_hz", number(s.band.high_hz)},
                    {"low_order", number(s.band.low_order)},
                    {"high_order", number(s.band.high_order)},
                    {"spectral_kurtosis", number(s.band.spectral_kurtosis)}}},
          {"families", std::move(families)},
          {"diagnosis", {{"state", diagnosis_name(s.diagnosis)},
                         {"confidence", number(s.confidence)},
                         {"scores_db", {{"inner_race", number(s.scores_db[0])},
                                        {"outer_race", number(s.scores_db[1])},
                                        {"ball", number(s.scores_db[2])}}}}},
          {"health", diagnosis_name(s.health)},
          {"level", level_name(s.level)},
          {"operating_state", {{"in_band", s.in_band}, {"speed_band", s.speed_band},
                               {"out_of_band_windows", s.out_of_band_windows}}},
          {"quality", {{"flags", quality_flag_names(s.quality_flags)},
                       {"gap_samples", s.gap_samples}}}};
}

json to_json(const OrderSpectrum& s) {
  json magnitudes = json::array();
  for (std::uint32_t i = 0; i < s.magnitudes._length; ++i) {
    magnitudes.push_back(number(s.magnitudes._buffer[i]));
  }
  return {{"channel", s.channel},
          {"kind", spectrum_kind_name(s.kind)},
          {"window_index", s.window_index},
          {"window_start_ns", s.window_start_ns},
          {"window_end_ns", s.window_end_ns},
          {"reference_speed_hz", number(s.reference_speed_hz)},
          {"first_order", number(s.first_order)},
          {"order_resolution", number(s.order_resolution)},
          {"magnitudes", std::move(magnitudes)}};
}

json to_json(const Status& s) {
  json sources = json::array();
  for (std::uint32_t i = 0; i < s.sources._length; ++i) {
    const auto& x = s.sources._buffer[i];
    sources.push_back({{"name", x.name},
                       {"plugin", x.plugin},
                       {"state", run_state_name(x.state)},
                       {"last_error", x.last_error},
                       {"input_rate_hz", number(x.input_rate_hz)},
                       {"samples", x.samples},
                       {"gaps", x.gaps},
                       {"restarts", x.restarts},
                       {"stalls", x.stalls},
                       {"errors", x.errors},
                       {"uptime_s", number(x.uptime_s)},
                       {"drops", drops_json(x.drops._buffer, x.drops._length)},
                       {"counters", drops_json(x.counters._buffer, x.counters._length)}});
  }
  json channels = json::array();
  for (std::uint32_t i = 0; i < s.channels._length; ++i) {
    const auto& x = s.channels._buffer[i];
    channels.push_back({{"name", x.name},
                        {"source", x.source},
                        {"state", run_state_name(x.state)},
                        {"diagnosis", diagnosis_name(x.diagnosis)},
                        {"input_rate_hz", number(x.input_rate_hz)},
                        {"ring_fill", number(x.ring_fill)},
                        {"ring_capacity", x.ring_capacity},
                        {"samples", x.samples},
                        {"gaps", x.gaps},
                        {"lost_samples", x.lost_samples},
                        {"windows", x.windows},
                        {"windows_skipped", x.windows_skipped},
                        {"windows_flagged", x.windows_flagged},
                        {"alarms", x.alarms},
                        {"latency_last_ms", number(x.latency_last_ms)},
                        {"latency_max_ms", number(x.latency_max_ms)},
                        {"latency_mean_ms", number(x.latency_mean_ms)},
                        {"drops", drops_json(x.drops._buffer, x.drops._length)},
                        {"baseline", {{"state", x.baseline}, {"note", x.baseline_note}}},
                        {"level", level_name(x.level)},
                        {"operating_state", {{"in_band", x.in_band}, {"speed_band", x.speed_band},
                                             {"out_of_band_windows", x.out_of_band_windows}}}});
  }
  return {{"node", s.node},
          {"timestamp_ns", s.timestamp_ns},
          {"uptime_s", number(s.uptime_s)},
          {"progress", s.progress},
          {"published", s.published},
          {"publish_errors", s.publish_errors},
          {"truncated", s.truncated},
          {"sources", std::move(sources)},
          {"channels", std::move(channels)}};
}

json to_json(const Alarm& s) {
  return {{"channel", s.channel},
          {"alarm_index", s.alarm_index},
          {"window_index", s.window_index},
          {"timestamp_ns", s.timestamp_ns},
          {"previous", diagnosis_name(s.previous)},
          {"state", diagnosis_name(s.state)},
          {"severity", severity_name(s.severity)},
          {"confidence", number(s.confidence)},
          {"windows_confirming", s.windows_confirming},
          {"message", s.message},
          {"event", event_name(s.event)},
          {"previous_level", level_name(s.previous_level)},
          {"level", level_name(s.level)},
          {"speed_band", s.speed_band},
          {"fault", diagnosis_name(s.fault)},
          {"score_db", number(s.score_db)},
          {"threshold_db", number(s.threshold_db)},
          {"baseline_db", number(s.baseline_db)}};
}

}  // namespace torsion::daemon::dds
