// SPDX-License-Identifier: Apache-2.0
#include "schemas.hpp"

#include <initializer_list>
#include <utility>

#include "daemon/history/history_reader.hpp"

namespace torsion::tools::web {
namespace {

using nlohmann::json;
using daemon::dds::TopicKind;

// json_codec renders NaN and infinity as null, so every double may be null.
json number() { return {{"type", json::array({"number", "null"})}}; }
json integer() { return {{"type", "integer"}}; }
json boolean() { return {{"type", "boolean"}}; }
json text() { return {{"type", "string"}}; }
json array_of(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
// Drop and counter maps: reason -> count.
json counts() { return {{"type", "object"}, {"additionalProperties", integer()}}; }

// An object whose properties are all required and no others allowed: the schema says exactly
// what json_codec writes, so a field added there without its schema fails the unit test.
json object(std::initializer_list<std::pair<const char*, json>> properties) {
  json props = json::object();
  json required = json::array();
  for (const auto& [name, schema] : properties) {
    props[name] = schema;
    required.push_back(name);
  }
  return {{"type", "object"}, {"properties", std::move(props)}, {"required", std::move(required)},
          {"additionalProperties", false}};
}

// What torsion-web adds to every sample (as torsion-sub does).
json with_envelope(json schema, const char* title) {
  schema["properties"]["topic"] = text();
  schema["properties"]["received_ns"] = integer();
  schema["properties"]["source_ns"] = integer();
  for (const char* k : {"topic", "received_ns", "source_ns"}) schema["required"].push_back(k);
  schema["$schema"] = "https://json-schema.org/draft/2020-12/schema";
  schema["title"] = title;
  return schema;
}

json indicators() {
  const json family = object({{"family", text()}, {"evaluated", boolean()}, {"expected_hz", number()},
                              {"found_hz", number()}, {"expected_order", number()}, {"found_order", number()},
                              {"snr_db", number()}, {"sideband_snr_db", number()}, {"harmonics", integer()},
                              {"harmonics_found", integer()}});
  return object({
      {"channel", text()}, {"window_index", integer()}, {"window_start_ns", integer()},
      {"window_end_ns", integer()}, {"analyzed_ns", integer()}, {"latency_ms", number()},
      {"samples", integer()}, {"sample_rate_hz", number()}, {"revolutions", number()},
      {"carrier_speed_hz", number()}, {"reference_speed_hz", number()}, {"rms", number()},
      {"crest_factor", number()},
      {"kurtosis", object({{"raw", number()}, {"lp", number()}, {"med", number()}})},
      {"lp_order", integer()}, {"med_iterations", integer()},
      {"band", object({{"low_hz", number()}, {"high_hz", number()}, {"low_order", number()},
                       {"high_order", number()}, {"spectral_kurtosis", number()}})},
      {"families", array_of(family)},
      {"diagnosis", object({{"state", text()}, {"confidence", number()},
                            {"scores_db", object({{"inner_race", number()}, {"outer_race", number()},
                                                  {"ball", number()}})}})},
      {"health", text()}, {"level", text()},
      {"operating_state", object({{"in_band", boolean()}, {"speed_band", text()},
                                  {"out_of_band_windows", integer()}})},
      {"quality", object({{"flags", array_of(text())}, {"gap_samples", integer()}})},
  });
}

json spectra() {
  return object({{"channel", text()}, {"kind", text()}, {"window_index", integer()},
                 {"window_start_ns", integer()}, {"window_end_ns", integer()},
                 {"reference_speed_hz", number()}, {"first_order", number()},
                 {"order_resolution", number()}, {"magnitudes", array_of(number())}});
}

json status() {
  const json source = object({{"name", text()}, {"plugin", text()}, {"state", text()}, {"last_error", text()},
                              {"input_rate_hz", number()}, {"samples", integer()}, {"gaps", integer()},
                              {"restarts", integer()}, {"stalls", integer()}, {"errors", integer()},
                              {"uptime_s", number()}, {"drops", counts()}, {"counters", counts()}});
  const json channel = object({
      {"name", text()}, {"source", text()}, {"state", text()}, {"diagnosis", text()},
      {"input_rate_hz", number()}, {"ring_fill", number()}, {"ring_capacity", integer()},
      {"samples", integer()}, {"gaps", integer()}, {"lost_samples", integer()}, {"windows", integer()},
      {"windows_skipped", integer()}, {"windows_flagged", integer()}, {"alarms", integer()},
      {"latency_last_ms", number()}, {"latency_max_ms", number()}, {"latency_mean_ms", number()},
      {"drops", counts()}, {"baseline", object({{"state", text()}, {"note", text()}})}, {"level", text()},
      {"operating_state", object({{"in_band", boolean()}, {"speed_band", text()},
                                  {"out_of_band_windows", integer()}})},
  });
  return object({{"node", text()}, {"timestamp_ns", integer()}, {"uptime_s", number()},
                 {"progress", integer()}, {"published", integer()}, {"publish_errors", integer()},
                 {"truncated", integer()}, {"sources", array_of(source)}, {"channels", array_of(channel)}});
}

json alarms() {
  return object({{"channel", text()}, {"alarm_index", integer()}, {"window_index", integer()},
                 {"timestamp_ns", integer()}, {"previous", text()}, {"state", text()}, {"severity", text()},
                 {"confidence", number()}, {"windows_confirming", integer()}, {"message", text()},
                 {"event", text()}, {"previous_level", text()}, {"level", text()}, {"speed_band", text()},
                 {"fault", text()}, {"score_db", number()}, {"threshold_db", number()},
                 {"baseline_db", number()}});
}

}  // namespace

json topic_schema(TopicKind kind) {
  switch (kind) {
    case TopicKind::kIndicators: return with_envelope(indicators(), "torsion FaultIndicators (JSON)");
    case TopicKind::kSpectra: return with_envelope(spectra(), "torsion OrderSpectrum (JSON)");
    case TopicKind::kStatus: return with_envelope(status(), "torsion Status (JSON)");
    case TopicKind::kAlarms: return with_envelope(alarms(), "torsion Alarm (JSON)");
  }
  return json::object();
}

std::string schema_name(TopicKind kind) {
  switch (kind) {
    case TopicKind::kIndicators: return "torsion.topics.FaultIndicators";
    case TopicKind::kSpectra: return "torsion.topics.OrderSpectrum";
    case TopicKind::kStatus: return "torsion.topics.Status";
    case TopicKind::kAlarms: return "torsion.topics.Alarm";
  }
  return "invalid";
}

json history_schema() {
  // A row carries the fields that are not NULL in the database (torsion-trend's rule), so none is
  // required but the three that every row has; the columns' types follow the history's schema.
  json props = json::object();
  for (const auto& name : daemon::history::trend_fields()) props[name] = {{"type", json::array({"number", "string"})}};
  props["resolution"] = {{"type", "string"}, {"enum", json::array({"window", "hour"})}};
  props["channel"] = text();
  props["t_ns"] = integer();
  props["topic"] = text();
  return {{"$schema", "https://json-schema.org/draft/2020-12/schema"},
          {"title", "torsion trend history row (docs/history.md)"},
          {"type", "object"},
          {"properties", std::move(props)},
          {"required", json::array({"resolution", "t_ns", "channel", "topic"})},
          {"additionalProperties", false}};
}

}  // namespace torsion::tools::web
