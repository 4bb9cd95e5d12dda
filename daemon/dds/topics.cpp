// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/topics.hpp"

namespace torsion::daemon::dds {
namespace {
// A reliable writer blocks at most this long when readers do not keep up; the publisher then
// counts a failed write rather than stalling the drain of the result ring.
constexpr dds_duration_t kMaxBlocking = DDS_MSECS(20);
}  // namespace

std::string_view topic_name(TopicKind kind) noexcept {
  switch (kind) {
    case TopicKind::kIndicators: return kIndicatorsTopic;
    case TopicKind::kSpectra: return kSpectraTopic;
    case TopicKind::kStatus: return kStatusTopic;
    case TopicKind::kAlarms: return kAlarmsTopic;
  }
  return {};
}

Qos topic_qos(TopicKind kind, const DdsConfig& config) {
  Qos qos;
  dds_qos_t* q = qos.get();
  switch (kind) {
    case TopicKind::kIndicators:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, config.indicator_depth);
      break;
    case TopicKind::kSpectra:
      dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
      dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case TopicKind::kStatus:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
      break;
    case TopicKind::kAlarms:
      dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking);
      dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
      dds_qset_history(q, DDS_HISTORY_KEEP_LAST, config.alarm_depth);
      break;
  }
  // Cyclone replays transient-local data to late joiners from the writer's history, keeping
  // durability_service.history samples per instance (default: 1): make it the topic's depth.
  dds_durability_kind_t durability{};
  std::int32_t depth = 1;
  dds_history_kind_t history{};
  if (dds_qget_durability(q, &durability) && durability == DDS_DURABILITY_TRANSIENT_LOCAL &&
      dds_qget_history(q, &history, &depth)) {
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  }
  return qos;
}

}  // namespace torsion::daemon::dds
