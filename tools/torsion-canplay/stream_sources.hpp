// SPDX-License-Identifier: Apache-2.0
#pragma once
// What torsion-canplay plays: encoder edges (tick counts n_i, with the edge's time for pacing) or
// IAS samples, either simulated (virtual gearbox → virtual encoder) or read from a recorded
// counter-card stream (docs/counter-card-format.md).

#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "encoder/virtual_encoder.hpp"
#include "io/counter_record.hpp"
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"

namespace torsion::canplay {

struct Edge {
  double t_s = 0.0;            // when the edge happened (pacing), since the stream's start
  std::uint32_t ticks = 0;     // n_i
  std::uint64_t lost_before = 0;  // edges the recording says were lost just before this one
};

struct IasPoint {
  double t_s = 0.0;
  double speed_rad_s = 0.0;
};

// Parses --fault: none | inner | outer | ball | slip. Throws std::invalid_argument.
model::FaultConfig fault_from_name(const std::string& name);

// The virtual gearbox with its encoder and counter card.
class SimulatedStream {
 public:
  SimulatedStream(const model::GearboxConfig& gearbox, const model::FaultConfig& faults, std::uint64_t seed,
                  const encoder::EncoderConfig& enc);
  bool next_edge(Edge& out);       // never ends
  bool next_ias(IasPoint& out);    // carrier speed at the simulator's output rate
  [[nodiscard]] double sample_rate_hz() const noexcept { return sim_.sample_rate_hz(); }
  [[nodiscard]] const model::GearboxSimulator& simulator() const noexcept { return sim_; }

 private:
  void refill();
  model::GearboxSimulator sim_;
  encoder::VirtualEncoder encoder_;
  std::vector<model::CarrierSample> samples_;
  std::size_t sample_pos_ = 0;
  std::vector<encoder::EncoderEdge> edges_;
  std::size_t edge_pos_ = 0;
};

// A recorded counter-card stream (TCNT header + records) of one channel.
class TickFileStream {
 public:
  TickFileStream(const std::string& path, std::uint16_t channel);  // throws std::runtime_error
  bool next_edge(Edge& out);  // false at the end of the file
  [[nodiscard]] const io::CounterStreamHeader& header() const noexcept { return decoder_.header(); }
  [[nodiscard]] const io::CounterDecodeStats& stats() const noexcept { return decoder_.stats(); }

 private:
  bool fill();
  std::ifstream in_;
  std::uint16_t channel_;
  io::CounterStreamDecoder decoder_;
  std::vector<io::CounterRecord> queue_;
  std::size_t queue_pos_ = 0;
  bool have_latch_ = false;
  std::uint32_t last_latch_ = 0;
  std::optional<std::uint32_t> last_seq_;
  double ticks_total_ = 0.0;
};

}  // namespace torsion::canplay
