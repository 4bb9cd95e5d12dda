// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion's topics: names, IDL types and QoS, in one place (documented in docs/topics.md).
//
// Writers and readers of a topic both take their QoS from here so that they always match:
//   indicators  reliable, transient-local, keep-last DdsConfig::indicator_depth per channel
//   spectra     best-effort, volatile, keep-last 1 per (channel, kind)
//   status      reliable, transient-local, keep-last 1 per node
//   alarms      reliable, transient-local, keep-last DdsConfig::alarm_depth per channel

#include <cstddef>
#include <string_view>

#include "torsion/alarm.h"
#include "daemon/dds/entity.hpp"
#include "torsion/fault_indicators.h"
#include "torsion/order_spectrum.h"
#include "torsion/status.h"

namespace torsion::daemon::dds {

enum class TopicKind { kIndicators, kSpectra, kStatus, kAlarms };

// The names are IDL constants: the version in them changes with the @final types (docs/topics.md).
inline constexpr std::string_view kIndicatorsTopic = torsion_topics_kIndicatorsTopic;
inline constexpr std::string_view kSpectraTopic = torsion_topics_kSpectraTopic;
inline constexpr std::string_view kStatusTopic = torsion_topics_kStatusTopic;
inline constexpr std::string_view kAlarmsTopic = torsion_topics_kAlarmsTopic;

using FaultIndicators = torsion_topics_FaultIndicators;
using OrderSpectrum = torsion_topics_OrderSpectrum;
using Status = torsion_topics_Status;
using Alarm = torsion_topics_Alarm;

template <class T> struct TopicTraits;
template <> struct TopicTraits<FaultIndicators> {
  static constexpr TopicKind kKind = TopicKind::kIndicators;
  static constexpr std::string_view kName = kIndicatorsTopic;
  static const dds_topic_descriptor_t& descriptor() noexcept { return torsion_topics_FaultIndicators_desc; }
};
template <> struct TopicTraits<OrderSpectrum> {
  static constexpr TopicKind kKind = TopicKind::kSpectra;
  static constexpr std::string_view kName = kSpectraTopic;
  static const dds_topic_descriptor_t& descriptor() noexcept { return torsion_topics_OrderSpectrum_desc; }
};
template <> struct TopicTraits<Status> {
  static constexpr TopicKind kKind = TopicKind::kStatus;
  static constexpr std::string_view kName = kStatusTopic;
  static const dds_topic_descriptor_t& descriptor() noexcept { return torsion_topics_Status_desc; }
};
template <> struct TopicTraits<Alarm> {
  static constexpr TopicKind kKind = TopicKind::kAlarms;
  static constexpr std::string_view kName = kAlarmsTopic;
  static const dds_topic_descriptor_t& descriptor() noexcept { return torsion_topics_Alarm_desc; }
};

[[nodiscard]] std::string_view topic_name(TopicKind kind) noexcept;

// Copies text into a bounded IDL string (char[N]), truncating, always NUL-terminated.
template <std::size_t N>
void set_string(char (&out)[N], std::string_view text) noexcept {
  const std::size_t n = text.size() < N - 1 ? text.size() : N - 1;
  for (std::size_t i = 0; i < n; ++i) out[i] = text[i];
  out[n] = '\0';
}

// The QoS of a topic (used for the topic, its writers and its readers).
[[nodiscard]] Qos topic_qos(TopicKind kind, const DdsConfig& config);

// Creates the topic of type T with its QoS.
template <class T>
Topic make_topic(const Participant& participant, const DdsConfig& config) {
  using Traits = TopicTraits<T>;
  return Topic(participant, Traits::descriptor(), std::string(Traits::kName),
               topic_qos(Traits::kKind, config));
}

}  // namespace torsion::daemon::dds
