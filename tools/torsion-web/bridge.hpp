// SPDX-License-Identifier: Apache-2.0
#pragma once
// The DDS side: one reader per torsion topic, in the participant torsion-sub would create (the
// config's domain, partition and network, by default the embedded loopback profile), with the
// writers' QoS (topics.hpp). poll() never blocks, so the web server's single thread calls it on
// a timer and no lock is needed anywhere.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "daemon/dds/dds_config.hpp"
#include "daemon/dds/topics.hpp"

namespace torsion::tools::web {

// A sample ready to publish: its topic, instance key (the DDS key: "carrier", "carrier/envelope",
// the node), DDS source timestamp (ns) and JSON text.
using SampleSink = std::function<void(daemon::dds::TopicKind, const std::string& key, std::int64_t source_ns,
                                      std::string json)>;

class DdsBridge {
 public:
  explicit DdsBridge(const daemon::dds::DdsConfig& config);
  ~DdsBridge();
  DdsBridge(const DdsBridge&) = delete;
  DdsBridge& operator=(const DdsBridge&) = delete;

  // Takes every sample waiting on the four readers; returns how many. Throws DdsError.
  std::size_t poll(const SampleSink& sink);

 private:
  struct Readers;
  std::unique_ptr<Readers> readers_;
};

}  // namespace torsion::tools::web
