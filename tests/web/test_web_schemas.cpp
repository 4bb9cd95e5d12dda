// SPDX-License-Identifier: Apache-2.0
// The JSON Schemas torsion-web advertises describe exactly what json_codec writes: every sample
// kind, rendered from a filled IDL struct, validates, and a changed sample does not.
#include <string>

#include <gtest/gtest.h>

#include "daemon/dds/json_codec.hpp"
#include "schemas.hpp"

namespace web = torsion::tools::web;
namespace dds = torsion::daemon::dds;
using nlohmann::json;

namespace {

bool type_is(const json& v, const std::string& type) {
  if (type == "object") return v.is_object();
  if (type == "array") return v.is_array();
  if (type == "string") return v.is_string();
  if (type == "boolean") return v.is_boolean();
  if (type == "null") return v.is_null();
  if (type == "integer") return v.is_number_integer();
  if (type == "number") return v.is_number();
  return false;
}

// The JSON Schema keywords the schemas use: type, properties, required, additionalProperties,
// items, enum. Returns "" when `v` conforms, else the JSON pointer of the first violation.
std::string violation(const json& v, const json& schema, const std::string& at = "") {
  if (schema.contains("type")) {
    const json types = schema["type"].is_array() ? schema["type"] : json::array({schema["type"]});
    bool any = false;
    for (const auto& t : types) any = any || type_is(v, t.get<std::string>());
    if (!any) return at + " (type)";
  }
  if (schema.contains("enum") && std::find(schema["enum"].begin(), schema["enum"].end(), v) == schema["enum"].end())
    return at + " (enum)";
  if (v.is_object()) {
    for (const auto& r : schema.value("required", json::array()))
      if (!v.contains(r.get<std::string>())) return at + "/" + r.get<std::string>() + " (required)";
    for (const auto& [k, x] : v.items()) {
      const auto props = schema.value("properties", json::object());
      if (props.contains(k)) {
        if (auto w = violation(x, props[k], at + "/" + k); !w.empty()) return w;
      } else if (schema.contains("additionalProperties")) {
        const json& extra = schema["additionalProperties"];
        if (extra.is_boolean() && !extra.get<bool>()) return at + "/" + k + " (additional)";
        if (extra.is_object())
          if (auto w = violation(x, extra, at + "/" + k); !w.empty()) return w;
      }
    }
  }
  if (v.is_array() && schema.contains("items")) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (auto w = violation(v[i], schema["items"], at + "/" + std::to_string(i)); !w.empty()) return w;
  }
  return {};
}

// As torsion-web sends it: the codec's object plus the reception fields.
json sent(json j, const char* topic) {
  j["topic"] = topic;
  j["received_ns"] = 1;
  j["source_ns"] = 2;
  return j;
}

json indicators_sample() {
  dds::FaultIndicators s{};
  dds::set_string(s.channel, "carrier");
  torsion_topics_FamilyIndicator families[2]{};
  families[0].expected_hz = 41.5;
  families[1].family = torsion_topics_FAMILY_CAGE;
  families[1].snr_db = std::nan("");  // rendered null
  s.families._buffer = families;
  s.families._length = 2;
  s.quality_flags = torsion_topics_QUALITY_GAP;
  return sent(dds::to_json(s), "torsion/indicators/v1");
}

json status_sample() {
  dds::Status s{};
  torsion_topics_DropCount drops[1]{};
  dds::set_string(drops[0].reason, "queue_overrun");
  drops[0].count = 3;
  torsion_topics_SourceStatus sources[1]{};
  sources[0].drops._buffer = drops;
  sources[0].drops._length = 1;
  torsion_topics_ChannelStatus channels[1]{};
  channels[0].drops._buffer = drops;
  channels[0].drops._length = 1;
  s.sources._buffer = sources;
  s.sources._length = 1;
  s.channels._buffer = channels;
  s.channels._length = 1;
  return sent(dds::to_json(s), "torsion/status/v1");
}

json spectrum_sample() {
  dds::OrderSpectrum s{};
  float bins[3] = {1.0F, 2.0F, 3.0F};
  s.magnitudes._buffer = bins;
  s.magnitudes._length = 3;
  return sent(dds::to_json(s), "torsion/spectra/v1");
}

}  // namespace

TEST(WebSchemas, EveryTopicsJsonValidatesAgainstItsSchema) {
  EXPECT_EQ(violation(indicators_sample(), web::topic_schema(dds::TopicKind::kIndicators)), "");
  EXPECT_EQ(violation(spectrum_sample(), web::topic_schema(dds::TopicKind::kSpectra)), "");
  EXPECT_EQ(violation(status_sample(), web::topic_schema(dds::TopicKind::kStatus)), "");
  EXPECT_EQ(violation(sent(dds::to_json(dds::Alarm{}), "torsion/alarms/v1"), web::topic_schema(dds::TopicKind::kAlarms)), "");
}

TEST(WebSchemas, AChangedSampleFailsValidation) {
  const json schema = web::topic_schema(dds::TopicKind::kIndicators);
  json missing = indicators_sample();
  missing["diagnosis"]["scores_db"].erase("ball");
  EXPECT_EQ(violation(missing, schema), "/diagnosis/scores_db/ball (required)");
  json extra = indicators_sample();
  extra["families"][0]["new_field"] = 1;
  EXPECT_EQ(violation(extra, schema), "/families/0/new_field (additional)");
  json wrong = status_sample();
  wrong["sources"][0]["drops"]["queue_overrun"] = "3";
  EXPECT_EQ(violation(wrong, web::topic_schema(dds::TopicKind::kStatus)), "/sources/0/drops/queue_overrun (type)");
}

TEST(WebSchemas, HistoryRowsNeedTheirKeyFields) {
  const json schema = web::history_schema();
  const json row = {{"resolution", "window"}, {"t_ns", 5}, {"channel", "carrier"}, {"topic", "torsion/history/v1"},
                    {"windows", 1}, {"inner_race_score_db", 3.5}, {"diagnosis", "healthy"}};
  EXPECT_EQ(violation(row, schema), "");
  json bad = row;
  bad["resolution"] = "minute";
  EXPECT_EQ(violation(bad, schema), "/resolution (enum)");
  bad = row;
  bad["no_such_column"] = 1;
  EXPECT_EQ(violation(bad, schema), "/no_such_column (additional)");
}

TEST(WebSchemas, NamesAndDraft) {
  EXPECT_EQ(web::schema_name(dds::TopicKind::kSpectra), "torsion.topics.OrderSpectrum");
  EXPECT_EQ(web::topic_schema(dds::TopicKind::kAlarms)["$schema"], "https://json-schema.org/draft/2020-12/schema");
}
