// SPDX-License-Identifier: Apache-2.0
#include "bridge.hpp"

#include <ctime>

#include "daemon/dds/json_codec.hpp"

namespace torsion::tools::web {
namespace {

namespace dds = daemon::dds;

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// The topic's DDS key as text: Status is keyed by node, spectra by channel and kind, the rest by channel.
std::string instance_key(const nlohmann::json& j) {
  if (j.contains("node")) return j["node"].get<std::string>();
  std::string key = j.value("channel", std::string());
  if (j.contains("kind")) key += "/" + j["kind"].get<std::string>();
  return key;
}

template <class T>
struct TopicReader {
  TopicReader(const dds::Participant& participant, const dds::Entity& subscriber, const dds::DdsConfig& config)
      : topic(dds::make_topic<T>(participant, config)),
        reader(subscriber.handle(), topic, dds::topic_qos(dds::TopicTraits<T>::kKind, config)) {}

  std::size_t poll(const SampleSink& sink) {
    constexpr auto kind = dds::TopicTraits<T>::kKind;
    const int n = reader.take_each<T>([&](const T& s, const dds_sample_info_t& info) {
      nlohmann::json j = dds::to_json(s);
      // The fields torsion-sub adds, so a dashboard sees the same object on either path.
      j["topic"] = std::string(dds::topic_name(kind));
      j["received_ns"] = realtime_ns();
      j["source_ns"] = info.source_timestamp;
      sink(kind, instance_key(j), info.source_timestamp, j.dump());
    });
    if (n < 0) throw dds::DdsError("dds_take", n);
    return static_cast<std::size_t>(n);
  }

  dds::Topic topic;
  dds::Reader reader;
};

}  // namespace

struct DdsBridge::Readers {
  explicit Readers(const dds::DdsConfig& config)
      : domain(config),
        participant(domain),
        subscriber(dds::make_subscriber(participant, config.partition)),
        indicators(participant, subscriber, config),
        spectra(participant, subscriber, config),
        status(participant, subscriber, config),
        alarms(participant, subscriber, config) {}

  dds::Domain domain;
  dds::Participant participant;
  dds::Entity subscriber;
  TopicReader<dds::FaultIndicators> indicators;
  TopicReader<dds::OrderSpectrum> spectra;
  TopicReader<dds::Status> status;
  TopicReader<dds::Alarm> alarms;
};

DdsBridge::DdsBridge(const dds::DdsConfig& config) : readers_(std::make_unique<Readers>(config)) {}
DdsBridge::~DdsBridge() = default;

std::size_t DdsBridge::poll(const SampleSink& sink) {
  // Alarms and status first: they are small, and a client sees an alarm before the spectra.
  return readers_->alarms.poll(sink) + readers_->status.poll(sink) + readers_->indicators.poll(sink) +
         readers_->spectra.poll(sink);
}

}  // namespace torsion::tools::web
