// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one object an acquisition thread and an analysis thread share per channel: the SPSC sample
// ring and the producer-side counters. Producer-side atomics are written by the acquisition thread
// only (plain load+store), read by anyone.

#include <atomic>
#include <cstdint>
#include <string>

#include "io/sample.hpp"
#include "io/spsc_ring.hpp"

namespace torsion::daemon::pipeline {

struct ChannelLink {
  ChannelLink(std::string channel_name, const io::RingConfig& ring_cfg, io::SampleKind sample_kind)
      : name(std::move(channel_name)), kind(sample_kind), ring(ring_cfg) {}

  const std::string name;
  const io::SampleKind kind;  // how the analysis side interprets Sample::value
  io::SpscRing<io::Sample> ring;

  // Producer side (acquisition thread).
  std::atomic<std::uint64_t> samples_in{0};      // offered to the ring
  std::atomic<std::uint64_t> sequence_gaps{0};   // sequence jumps in the plugin's numbering
  std::atomic<std::uint64_t> sequence_lost{0};   // samples inside those jumps
  std::atomic<std::uint64_t> disorders{0};       // sequence not increasing
  std::atomic<std::uint64_t> flagged_gaps{0};    // samples the plugin flagged GAP_BEFORE
  std::atomic<double> input_rate_hz{0.0};
  std::atomic<std::int64_t> last_data_ns{0};     // steady clock of the last sample (0: none yet)
  std::atomic<bool> source_failed{false};        // the source cannot deliver (load/create/start error)

  static void bump(std::atomic<std::uint64_t>& c, std::uint64_t n = 1) noexcept {
    c.store(c.load(std::memory_order_relaxed) + n, std::memory_order_relaxed);
  }
};

}  // namespace torsion::daemon::pipeline
