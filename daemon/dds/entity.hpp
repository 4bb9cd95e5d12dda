// SPDX-License-Identifier: Apache-2.0
#pragma once
// A thin RAII layer over Cyclone DDS's C API (Debian ships no C++ binding).
//
// Every entity owns its handle and deletes it (and, as DDS does, its children) on destruction.
// Construction failures throw DdsError naming the call and the DDS return code. Writing and taking
// are noexcept and report failure through their return value, so the publishing loop counts
// instead of throwing.
//
// A Domain must be created first: participants are only ever created inside a Domain built from
// an explicit configuration string, so Cyclone never falls back to its network-wide default.

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <utility>

#include <dds/dds.h>

#include "daemon/dds/dds_config.hpp"

namespace torsion::daemon::dds {

class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& what, dds_return_t rc);
  [[nodiscard]] dds_return_t code() const noexcept { return code_; }

 private:
  dds_return_t code_;
};

// Throws DdsError when rc is negative (a DDS error); returns rc otherwise.
dds_entity_t check(dds_entity_t rc, const std::string& what);

class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) noexcept : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(std::exchange(other.handle_, 0)) {}
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity() { reset(); }

  [[nodiscard]] dds_entity_t handle() const noexcept { return handle_; }
  explicit operator bool() const noexcept { return handle_ > 0; }
  void reset() noexcept;

 private:
  dds_entity_t handle_ = 0;
};

// RAII dds_qos_t.
class Qos {
 public:
  Qos() : qos_(dds_create_qos()) {}
  Qos(Qos&& other) noexcept : qos_(std::exchange(other.qos_, nullptr)) {}
  Qos& operator=(Qos&&) = delete;
  Qos(const Qos&) = delete;
  Qos& operator=(const Qos&) = delete;
  ~Qos() { if (qos_ != nullptr) dds_delete_qos(qos_); }
  [[nodiscard]] dds_qos_t* get() const noexcept { return qos_; }

 private:
  dds_qos_t* qos_;
};

// A DDS domain created from the config (loopback profile, or the named profile file). Only one
// Domain per domain id may exist in a process at a time.
class Domain {
 public:
  explicit Domain(const DdsConfig& config);
  Domain(std::uint32_t domain_id, const std::string& config_string);
  [[nodiscard]] std::uint32_t id() const noexcept { return id_; }
  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }

 private:
  std::uint32_t id_;
  Entity entity_;
};

class Participant {
 public:
  explicit Participant(const Domain& domain);
  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }
  [[nodiscard]] std::uint32_t domain_id() const noexcept { return domain_id_; }

 private:
  std::uint32_t domain_id_;
  Entity entity_;
};

class Topic {
 public:
  Topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
        const std::string& name, const Qos& qos);
  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string name_;
  Entity entity_;
};

// Publisher or subscriber entity carrying the partition.
Entity make_publisher(const Participant& participant, const std::string& partition);
Entity make_subscriber(const Participant& participant, const std::string& partition);

class Writer {
 public:
  Writer(dds_entity_t publisher, const Topic& topic, const Qos& qos);
  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }
  // Writes one sample of the topic's type; false on failure (timeout, out of resources).
  [[nodiscard]] bool write(const void* sample) noexcept;
  [[nodiscard]] bool write(const void* sample, dds_time_t source_timestamp) noexcept;
  // Current number of matched readers.
  [[nodiscard]] std::uint32_t matched() const noexcept;
  // Blocks until at least `count` readers matched or the timeout expires; true when matched.
  [[nodiscard]] bool wait_for_readers(std::uint32_t count, std::chrono::nanoseconds timeout) const;

 private:
  Entity entity_;
};

class Reader {
 public:
  Reader(dds_entity_t subscriber, const Topic& topic, const Qos& qos);
  [[nodiscard]] dds_entity_t handle() const noexcept { return entity_.handle(); }
  [[nodiscard]] std::uint32_t matched() const noexcept;
  [[nodiscard]] bool wait_for_writers(std::uint32_t count, std::chrono::nanoseconds timeout) const;

  // Takes up to max_samples (loaned), calls on_sample(const T&, const dds_sample_info_t&) for each
  // valid one, and returns the loan. Returns the number of valid samples, or a negative DDS code.
  template <class T, class F>
  int take_each(F&& on_sample, std::uint32_t max_samples = 64) noexcept(noexcept(
      on_sample(std::declval<const T&>(), std::declval<const dds_sample_info_t&>())));

 private:
  static constexpr std::uint32_t kMaxLoan = 256;
  Entity entity_;
};

// Waits on one reader's data (any sample state). Wakes early when trigger() is called.
class WaitSet {
 public:
  explicit WaitSet(const Participant& participant);
  void attach_data(const Reader& reader);
  // Returns the number of triggered conditions (0 on timeout); throws DdsError on failure.
  int wait(std::chrono::nanoseconds timeout);
  // Makes a concurrent or the next wait() return (e.g. on shutdown). Thread-safe.
  void trigger() noexcept;

 private:
  Entity waitset_;
  Entity guard_;
  Entity conditions_[8];
  int attached_ = 0;
};

template <class T, class F>
int Reader::take_each(F&& on_sample, std::uint32_t max_samples) noexcept(noexcept(
    on_sample(std::declval<const T&>(), std::declval<const dds_sample_info_t&>()))) {
  if (max_samples > kMaxLoan) max_samples = kMaxLoan;
  void* samples[kMaxLoan] = {};
  dds_sample_info_t infos[kMaxLoan];
  const dds_return_t n = dds_take(entity_.handle(), samples, infos, max_samples, max_samples);
  if (n < 0) return n;
  struct LoanGuard {  // returns the loan even when on_sample throws
    dds_entity_t reader;
    void** buffer;
    dds_return_t count;
    ~LoanGuard() { if (count > 0) (void)dds_return_loan(reader, buffer, count); }
  } guard{entity_.handle(), samples, n};
  int valid = 0;
  for (dds_return_t i = 0; i < n; ++i) {
    if (!infos[i].valid_data) continue;
    ++valid;
    on_sample(*static_cast<const T*>(samples[i]), infos[i]);
  }
  return valid;
}

}  // namespace torsion::daemon::dds
