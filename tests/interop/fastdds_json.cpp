// SPDX-License-Identifier: Apache-2.0
#include "fastdds_json.hpp"

#include <array>
#include <cmath>
#include <string>
#include <utility>

namespace torsion::interop {
namespace {

namespace t = torsion::topics;
using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

const char* diagnosis_name(t::DiagnosisState s) {
  switch (s) {
    case t::DIAGNOSIS_UNKNOWN: return "unknown";
    case t::DIAGNOSIS_HEALTHY: return "healthy";
    case t::DIAGNOSIS_INNER_RACE: return "inner_race";
    case t::DIAGNOSIS_OUTER_RACE: return "outer_race";
    case t::DIAGNOSIS_BALL: return "ball";
  }
  return "invalid";
}

const char* level_name(t::AlarmLevel l) {
  switch (l) {
    case t::LEVEL_CLEARED: return "cleared";
    case t::LEVEL_ALERT: return "alert";
    case t::LEVEL_DANGER: return "danger";
  }
  return "invalid";
}

const char* family_name(t::FaultFamily f) {
  switch (f) {
    case t::FAMILY_INNER_RACE: return "inner_race";
    case t::FAMILY_OUTER_RACE: return "outer_race";
    case t::FAMILY_BALL: return "ball";
    case t::FAMILY_CAGE: return "cage";
    case t::FAMILY_RACE_ROTATION: return "race_rotation";
  }
  return "invalid";
}

const char* run_state_name(t::RunState s) {
  switch (s) {
    case t::RUN_STARTING: return "starting";
    case t::RUN_RUNNING: return "running";
    case t::RUN_STALLED: return "stalled";
    case t::RUN_FAILED: return "failed";
    case t::RUN_STOPPED: return "stopped";
    case t::RUN_FINISHED: return "finished";
  }
  return "invalid";
}

// The QUALITY_* constants of fault_indicators.idl by name; unknown bits as "bit_N".
json quality_flag_names(std::uint32_t flags) {
  static const std::array<std::pair<std::uint32_t, const char*>, 21> kNames{{
      {t::QUALITY_GAP, "gap"},
      {t::QUALITY_ENCODER_ERRORS, "encoder_errors"},
      {t::QUALITY_CLIPPED, "clipped"},
      {t::QUALITY_NON_FINITE, "non_finite"},
      {t::QUALITY_CONSTANT, "constant"},
      {t::QUALITY_TOO_SHORT, "too_short"},
      {t::QUALITY_TOO_LONG, "too_long"},
      {t::QUALITY_BAD_RATE, "bad_rate"},
      {t::QUALITY_NO_SPEED, "no_speed"},
      {t::QUALITY_SPEED_MISMATCH, "speed_mismatch"},
      {t::QUALITY_NARROW_BAND, "narrow_band"},
      {t::QUALITY_LP_FAILED, "lp_failed"},
      {t::QUALITY_MED_FAILED, "med_failed"},
      {t::QUALITY_MED_NOT_CONVERGED, "med_not_converged"},
      {t::QUALITY_OUTLIERS, "outliers"},
      {t::QUALITY_DROPOUT, "dropout"},
      {t::QUALITY_DENORMAL, "denormal"},
      {t::QUALITY_TRUNCATED, "truncated"},
      {t::QUALITY_WINDOW_GAP, "window_gap"},
      {t::QUALITY_WINDOW_BAD_SAMPLE, "window_bad_sample"},
      {t::QUALITY_WINDOW_DISORDER, "window_disorder"},
  }};
  json out = json::array();
  std::uint32_t known = 0;
  for (const auto& [bit, name] : kNames) {
    known |= bit;
    if ((flags & bit) != 0) out.push_back(name);
  }
  for (int b = 0; b < 32; ++b) {
    const std::uint32_t bit = 1u << b;
    if ((flags & bit) != 0 && (known & bit) == 0) out.push_back("bit_" + std::to_string(b));
  }
  return out;
}

json drops_json(const std::vector<t::DropCount>& drops) {
  json out = json::object();
  for (const auto& d : drops) out[d.reason().to_string()] = d.count();
  return out;
}

json families_json(const std::vector<t::FamilyIndicator>& families) {
  json out = json::array();
  for (const auto& f : families) {
    out.push_back({{"family", family_name(f.family())},
                   {"evaluated", f.evaluated()},
                   {"expected_hz", number(f.expected_hz())},
                   {"found_hz", number(f.found_hz())},
                   {"expected_order", number(f.expected_order())},
                   {"found_order", number(f.found_order())},
                   {"snr_db", number(f.snr_db())},
                   {"sideband_snr_db", number(f.sideband_snr_db())},
                   {"harmonics", f.harmonics()},
                   {"harmonics_found", f.harmonics_found()}});
  }
  return out;
}

json source_json(const t::SourceStatus& x) {
  return {{"name", x.name().to_string()},
          {"plugin", x.plugin().to_string()},
          {"state", run_state_name(x.state())},
          {"last_error", x.last_error().to_string()},
          {"input_rate_hz", number(x.input_rate_hz())},
          {"samples", x.samples()},
          {"gaps", x.gaps()},
          {"restarts", x.restarts()},
          {"stalls", x.stalls()},
          {"errors", x.errors()},
          {"uptime_s", number(x.uptime_s())},
          {"drops", drops_json(x.drops())},
          {"counters", drops_json(x.counters())}};
}

json channel_json(const t::ChannelStatus& x) {
  return {{"name", x.name().to_string()},
          {"source", x.source().to_string()},
          {"state", run_state_name(x.state())},
          {"diagnosis", diagnosis_name(x.diagnosis())},
          {"input_rate_hz", number(x.input_rate_hz())},
          {"ring_fill", number(x.ring_fill())},
          {"ring_capacity", x.ring_capacity()},
          {"samples", x.samples()},
          {"gaps", x.gaps()},
          {"lost_samples", x.lost_samples()},
          {"windows", x.windows()},
          {"windows_skipped", x.windows_skipped()},
          {"windows_flagged", x.windows_flagged()},
          {"alarms", x.alarms()},
          {"latency_last_ms", number(x.latency_last_ms())},
          {"latency_max_ms", number(x.latency_max_ms())},
          {"latency_mean_ms", number(x.latency_mean_ms())},
          {"drops", drops_json(x.drops())},
          {"baseline", {{"state", x.baseline().to_string()}, {"note", x.baseline_note().to_string()}}},
          {"level", level_name(x.level())},
          {"operating_state", {{"in_band", x.in_band()}, {"speed_band", x.speed_band().to_string()},
                               {"out_of_band_windows", x.out_of_band_windows()}}}};
}

}  // namespace

json to_json(const t::FaultIndicators& s) {
  const auto& b = s.band();
  const auto& scores = s.scores_db();
  return {{"channel", s.channel().to_string()},
          {"window_index", s.window_index()},
          {"window_start_ns", s.window_start_ns()},
          {"window_end_ns", s.window_end_ns()},
          {"analyzed_ns", s.analyzed_ns()},
          {"latency_ms", number(s.latency_ms())},
          {"samples", s.samples()},
          {"sample_rate_hz", number(s.sample_rate_hz())},
          {"revolutions", number(s.revolutions())},
          {"carrier_speed_hz", number(s.carrier_speed_hz())},
          {"reference_speed_hz", number(s.reference_speed_hz())},
          {"rms", number(s.rms())},
          {"crest_factor", number(s.crest_factor())},
          {"kurtosis", {{"raw", number(s.kurtosis_raw())}, {"lp", number(s.kurtosis_lp())},
                        {"med", number(s.kurtosis_med())}}},
          {"lp_order", s.lp_order()},
          {"med_iterations", s.med_iterations()},
          {"band", {{"low_hz", number(b.low_hz())}, {"high_hz", number(b.high_hz())},
                    {"low_order", number(b.low_order())}, {"high_order", number(b.high_order())},
                    {"spectral_kurtosis", number(b.spectral_kurtosis())}}},
          {"families", families_json(s.families())},
          {"diagnosis", {{"state", diagnosis_name(s.diagnosis())},
                         {"confidence", number(s.confidence())},
                         {"scores_db", {{"inner_race", number(scores[0])}, {"outer_race", number(scores[1])},
                                        {"ball", number(scores[2])}}}}},
          {"health", diagnosis_name(s.health())},
          {"level", level_name(s.level())},
          {"operating_state", {{"in_band", s.in_band()}, {"speed_band", s.speed_band().to_string()},
                               {"out_of_band_windows", s.out_of_band_windows()}}},
          {"quality", {{"flags", quality_flag_names(s.quality_flags())}, {"gap_samples", s.gap_samples()}}}};
}

json to_json(const t::Status& s) {
  json sources = json::array();
  for (const auto& x : s.sources()) sources.push_back(source_json(x));
  json channels = json::array();
  for (const auto& x : s.channels()) channels.push_back(channel_json(x));
  return {{"node", s.node().to_string()},
          {"timestamp_ns", s.timestamp_ns()},
          {"uptime_s", number(s.uptime_s())},
          {"progress", s.progress()},
          {"published", s.published()},
          {"publish_errors", s.publish_errors()},
          {"truncated", s.truncated()},
          {"sources", std::move(sources)},
          {"channels", std::move(channels)}};
}

}  // namespace torsion::interop
