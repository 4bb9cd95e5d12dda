// SPDX-License-Identifier: Apache-2.0
#include "daemon/dds/entity.hpp"

#include <thread>

#include "config/json_reader.hpp"

namespace torsion::daemon::dds {
namespace {

std::string describe(const std::string& what, dds_return_t rc) {
  return "dds: " + what + " failed: " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
}

dds_qos_t* partition_qos(const std::string& partition) {
  dds_qos_t* qos = dds_create_qos();
  if (!partition.empty()) dds_qset_partition1(qos, partition.c_str());
  return qos;
}

// Polls a matched-status getter; discovery on loopback completes in milliseconds.
template <class Get>
bool wait_until(Get&& get, std::uint32_t count, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    if (get() >= count) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

DdsError::DdsError(const std::string& what, dds_return_t rc)
    : std::runtime_error(describe(what, rc)), code_(rc) {}

dds_entity_t check(dds_entity_t rc, const std::string& what) {
  if (rc < 0) throw DdsError(what, rc);
  return rc;
}

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    reset();
    handle_ = std::exchange(other.handle_, 0);
  }
  return *this;
}

void Entity::reset() noexcept {
  if (handle_ > 0) (void)dds_delete(handle_);
  handle_ = 0;
}

// A profile Cyclone refuses is a config error (exit 2, no restart loop), not a runtime failure.
Domain::Domain(const DdsConfig& config) try : Domain(config.domain_id, domain_config_string(config)) {
} catch (const DdsError& e) {
  if (config.network == "loopback" || e.code() == DDS_RETCODE_PRECONDITION_NOT_MET) throw;
  throw config::ConfigError(config.network, {{"/dds/network", std::string("Cyclone DDS refused the profile: ") + e.what()}});
}

Domain::Domain(std::uint32_t domain_id, const std::string& config_string) : id_(domain_id) {
  const dds_entity_t rc = dds_create_domain(domain_id, config_string.c_str());
  if (rc == DDS_RETCODE_PRECONDITION_NOT_MET) {
    throw DdsError("dds_create_domain(" + std::to_string(domain_id) +
                       "): the domain already exists in this process", rc);
  }
  entity_ = Entity(check(rc, "dds_create_domain(" + std::to_string(domain_id) +
                                 ") with the configured network profile"));
}

Participant::Participant(const Domain& domain)
    : domain_id_(domain.id()),
      entity_(check(dds_create_participant(domain.id(), nullptr, nullptr),
                    "dds_create_participant(" + std::to_string(domain.id()) + ")")) {}

Topic::Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
             const std::string& name, const Qos& qos)
    : name_(name),
      entity_(check(dds_create_topic(participant.handle(), &descriptor, name.c_str(), qos.get(),
                                     nullptr),
                    "dds_create_topic(" + name + ")")) {}

Entity make_publisher(const Participant& participant, const std::string& partition) {
  dds_qos_t* qos = partition_qos(partition);
  const dds_entity_t rc = dds_create_publisher(participant.handle(), qos, nullptr);
  dds_delete_qos(qos);
  return Entity(check(rc, "dds_create_publisher(partition '" + partition + "')"));
}

Entity make_subscriber(const Participant& participant, const std::string& partition) {
  dds_qos_t* qos = partition_qos(partition);
  const dds_entity_t rc = dds_create_subscriber(participant.handle(), qos, nullptr);
  dds_delete_qos(qos);
  return Entity(check(rc, "dds_create_subscriber(partition '" + partition + "')"));
}

Writer::Writer(dds_entity_t publisher, const Topic& topic, const Qos& qos)
    : entity_(check(dds_create_writer(publisher, topic.handle(), qos.get(), nullptr),
                    "dds_create_writer(" + topic.name() + ")")) {}

bool Writer::write(const void* sample) noexcept {
  return dds_write(entity_.handle(), sample) == DDS_RETCODE_OK;
}

bool Writer::write(const void* sample, dds_time_t source_timestamp) noexcept {
  return dds_write_ts(entity_.handle(), sample, source_timestamp) == DDS_RETCODE_OK;
}

std::uint32_t Writer::matched() const noexcept {
  dds_publication_matched_status_t status{};
  if (dds_get_publication_matched_status(entity_.handle(), &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

bool Writer::wait_for_readers(std::uint32_t count, std::chrono::nanoseconds timeout) const {
  return wait_until([this] { return matched(); }, count, timeout);
}

Reader::Reader(dds_entity_t subscriber, const Topic& topic, const Qos& qos)
    : entity_(check(dds_create_reader(subscriber, topic.handle(), qos.get(), nullptr),
                    "dds_create_reader(" + topic.name() + ")")) {}

std::uint32_t Reader::matched() const noexcept {
  dds_subscription_matched_status_t status{};
  if (dds_get_subscription_matched_status(entity_.handle(), &status) != DDS_RETCODE_OK) return 0;
  return status.current_count;
}

bool Reader::wait_for_writers(std::uint32_t count, std::chrono::nanoseconds timeout) const {
  return wait_until([this] { return matched(); }, count, timeout);
}

WaitSet::WaitSet(const Participant& participant)
    : waitset_(check(dds_create_waitset(participant.handle()), "dds_create_waitset")),
      guard_(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {
  check(dds_waitset_attach(waitset_.handle(), guard_.handle(), 0), "dds_waitset_attach(guard)");
}

void WaitSet::attach_data(const Reader& reader) {
  if (attached_ >= static_cast<int>(std::size(conditions_))) {
    throw DdsError("WaitSet::attach_data: too many readers", DDS_RETCODE_OUT_OF_RESOURCES);
  }
  Entity condition(check(dds_create_readcondition(reader.handle(), DDS_ANY_STATE),
                         "dds_create_readcondition"));
  check(dds_waitset_attach(waitset_.handle(), condition.handle(), reader.handle()),
        "dds_waitset_attach(readcondition)");
  conditions_[attached_++] = std::move(condition);
}

int WaitSet::wait(std::chrono::nanoseconds timeout) {
  const dds_return_t rc = dds_waitset_wait(waitset_.handle(), nullptr, 0, timeout.count());
  check(rc, "dds_waitset_wait");
  // A triggered guard stays triggered until reset; reset it so later waits block again.
  bool triggered = false;
  (void)dds_take_guardcondition(guard_.handle(), &triggered);
  return rc;
}

void WaitSet::trigger() noexcept { (void)dds_set_guardcondition(guard_.handle(), true); }

}  // namespace torsion::daemon::dds
