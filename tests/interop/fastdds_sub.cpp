// SPDX-License-Identifier: Apache-2.0
// torsion-fastdds-sub: a Fast DDS subscriber built only from the shipped IDL (fastddsgen) and an
// XML profile, for the cross-vendor test (docs/topics.md, "Other DDS implementations").
// It reads torsion/indicators and torsion/status with the documented QoS and prints one JSON
// line per sample in torsion-sub's layout, plus discovery events:
//   {"event": "participant_discovered" | "participant_removed" | "participant_dropped", "guid_prefix": ...}
//   {"event": "writer_matched" | "writer_unmatched", "topic": ..., "guid_prefix": (the writer's participant)}
// removed = the remote participant announced that it left; dropped = its lease expired.
// Exit status: 0 when the counts arrived (and, with --until-unmatched, every writer left and
// then their participant: removed or dropped; the writers' disposals come first, the
// participant's a moment later, and an exit between the two hid the participant's);
// 3 at --timeout first; 2 on bad arguments; 1 on a DDS error.
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <atomic>
#include <chrono>
#include <iostream>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "fastdds_json.hpp"
#include "torsion/fault_indicatorsPubSubTypes.h"
#include "torsion/statusPubSubTypes.h"

namespace {

namespace fdds = eprosima::fastdds::dds;
namespace topics = torsion::topics;
using nlohmann::json;

std::int64_t realtime_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The participant part of a GUID, which ties a writer to the participant that owns it.
std::string prefix_text(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::ostringstream out;
  out << prefix;
  return out.str();
}

// Fast DDS calls the listeners on its own threads: one line at a time on stdout.
void emit(json j) {
  static std::mutex mutex;
  j["received_ns"] = realtime_ns();
  const std::lock_guard<std::mutex> lock(mutex);
  std::cout << j.dump() << '\n' << std::flush;
}

struct Options {
  std::string profile_file;
  std::string profile_name = "torsion";
  std::uint32_t domain = 0;
  std::string partition = "torsion";
  int indicators = 1;
  int status = 1;
  double timeout_s = 60.0;
  bool until_unmatched = false;
};

class ParticipantEvents : public fdds::DomainParticipantListener {
 public:
  void on_participant_discovery(fdds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using Info = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const char* what = info.status == Info::DISCOVERED_PARTICIPANT ? "participant_discovered"
                       : info.status == Info::REMOVED_PARTICIPANT  ? "participant_removed"
                       : info.status == Info::DROPPED_PARTICIPANT  ? "participant_dropped"
                                                                   : nullptr;
    if (what == nullptr) return;
    const std::string prefix = prefix_text(info.info.m_guid.guidPrefix);
    if (info.status != Info::DISCOVERED_PARTICIPANT) {
      const std::lock_guard<std::mutex> lock(mutex_);
      gone_.push_back(prefix);
    }
    emit({{"event", what}, {"guid_prefix", prefix}});
  }
  // Whether the participant with this GUID prefix has been removed or dropped.
  [[nodiscard]] bool gone(const std::string& prefix) const {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& g : gone_) {
      if (g == prefix) return true;
    }
    return false;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::string> gone_;
};

class ReaderEvents : public fdds::DataReaderListener {
 public:
  explicit ReaderEvents(std::string topic) : topic_(std::move(topic)) {}
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (s.current_count_change > 0) ever_matched_.store(true);
    const auto writer = eprosima::fastrtps::rtps::iHandle2GUID(s.last_publication_handle);
    const std::string prefix = prefix_text(writer.guidPrefix);
    if (s.current_count_change > 0) {
      const std::lock_guard<std::mutex> lock(mutex_);
      writer_prefix_ = prefix;
    }
    emit({{"event", s.current_count_change > 0 ? "writer_matched" : "writer_unmatched"},
          {"topic", topic_}, {"matched", s.current_count}, {"guid_prefix", prefix}});
  }
  // The participant of the writer matched last (torsiond's).
  [[nodiscard]] std::string writer_prefix() const {
    const std::lock_guard<std::mutex> lock(mutex_);
    return writer_prefix_;
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    emit({{"event", "incompatible_qos"}, {"topic", topic_}, {"policy_id", s.last_policy_id}});
  }
  [[nodiscard]] bool all_left() const { return ever_matched_.load() && matched_.load() == 0; }

 private:
  std::string topic_;
  std::atomic<int> matched_{0};
  std::atomic<bool> ever_matched_{false};
  mutable std::mutex mutex_;
  std::string writer_prefix_;
};

// One topic: its type, reader and the samples still wanted.
template <class PubSubType, class Sample>
class TopicReader {
 public:
  TopicReader(fdds::DomainParticipant& p, fdds::Subscriber& s, const std::string& topic_name, std::string label,
              int depth, int wanted)
      : type_(new PubSubType()), events_(label), label_(std::move(label)), wanted_(wanted) {
    if (type_.register_type(&p) != ReturnCode_t::RETCODE_OK) throw std::runtime_error("register_type " + label_);
    topic_ = p.create_topic(topic_name, type_.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (topic_ == nullptr) throw std::runtime_error("create_topic " + topic_name);
    fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;  // docs/topics.md: the writers' QoS
    qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
    qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = depth;
    qos.data_sharing().off();
    reader_ = s.create_datareader(topic_, qos, &events_);
    if (reader_ == nullptr) throw std::runtime_error("create_datareader " + topic_name);
  }
  // Prints what has arrived; true while more samples are wanted.
  bool drain() {
    Sample sample;
    fdds::SampleInfo info;
    while (reader_->take_next_sample(&sample, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      json j = torsion::interop::to_json(sample);
      j["topic"] = label_;
      j["source_ns"] = info.source_timestamp.to_ns();
      emit(std::move(j));
      --wanted_;
    }
    return wanted_ > 0;
  }
  [[nodiscard]] const ReaderEvents& events() const { return events_; }

 private:
  fdds::TypeSupport type_;
  ReaderEvents events_;
  std::string label_;
  int wanted_;
  fdds::Topic* topic_ = nullptr;
  fdds::DataReader* reader_ = nullptr;
};

int run(const Options& o) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(o.profile_file) != ReturnCode_t::RETCODE_OK) {
    std::cerr << "torsion-fastdds-sub: cannot load the XML profile " << o.profile_file << "\n";
    return 2;
  }
  ParticipantEvents participant_events;
  fdds::DomainParticipant* p = factory->create_participant_with_profile(o.domain, o.profile_name, &participant_events);
  if (p == nullptr) {
    std::cerr << "torsion-fastdds-sub: no participant from profile '" << o.profile_name << "' in " << o.profile_file
              << "\n";
    return 1;
  }
  int rc = 1;
  {
    fdds::SubscriberQos sq = fdds::SUBSCRIBER_QOS_DEFAULT;
    sq.partition().push_back(o.partition.c_str());
    fdds::Subscriber* s = p->create_subscriber(sq);
    if (s == nullptr) throw std::runtime_error("create_subscriber");
    TopicReader<topics::FaultIndicatorsPubSubType, topics::FaultIndicators> indicators(
        *p, *s, topics::kIndicatorsTopic, "indicators", 1000, o.indicators);
    TopicReader<topics::StatusPubSubType, topics::Status> status(*p, *s, topics::kStatusTopic, "status", 1000, o.status);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.timeout_s);
    rc = 3;
    while (std::chrono::steady_clock::now() < deadline) {
      const bool more_indicators = indicators.drain();
      const bool more_status = status.drain();
      const bool writers_left = indicators.events().all_left() && status.events().all_left();
      const bool waiting_for_leave =
          o.until_unmatched && !(writers_left && participant_events.gone(indicators.events().writer_prefix()));
      if (!more_indicators && !more_status && !waiting_for_leave) {
        rc = 0;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  p->delete_contained_entities();
  factory->delete_participant(p);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fast DDS subscriber of torsion/indicators and torsion/status, generated from the IDL"};
  Options o;
  app.add_option("--profile", o.profile_file, "Fast DDS XML profile file (configs/dds/fastdds-loopback.xml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--profile-name", o.profile_name, "participant profile in that file");
  app.add_option("--domain", o.domain, "DDS domain")->check(CLI::Range(0, 230));
  app.add_option("--partition", o.partition, "partition of torsiond's writers");
  app.add_option("--indicators", o.indicators, "indicator samples to receive")->check(CLI::NonNegativeNumber);
  app.add_option("--status", o.status, "status samples to receive")->check(CLI::NonNegativeNumber);
  app.add_option("--timeout", o.timeout_s, "seconds before giving up (exit 3)")->check(CLI::PositiveNumber);
  app.add_flag("--until-unmatched", o.until_unmatched, "after the samples, wait until every writer has left");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::cerr << "torsion-fastdds-sub: " << e.what() << "\n";
    return 1;
  }
}
