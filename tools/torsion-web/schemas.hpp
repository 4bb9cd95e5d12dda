// SPDX-License-Identifier: Apache-2.0
#pragma once
// JSON Schemas (draft 2020-12) of the JSON that torsion-web publishes per topic: exactly the
// objects of daemon/dds/json_codec.hpp plus "topic", "received_ns" and "source_ns" (as
// torsion-sub prints them), and the trend history rows. Foxglove Studio reads them to offer
// message paths; the tests validate every message against them.

#include <string>

#include <nlohmann/json.hpp>

#include "daemon/dds/topics.hpp"

namespace torsion::tools::web {

[[nodiscard]] nlohmann::json topic_schema(daemon::dds::TopicKind kind);
// The history channel's rows: the trend fields of daemon/history (one window or one aged hour).
[[nodiscard]] nlohmann::json history_schema();
// Schema names as Foxglove shows them, e.g. "torsion.topics.FaultIndicators".
[[nodiscard]] std::string schema_name(daemon::dds::TopicKind kind);

}  // namespace torsion::tools::web
