// SPDX-License-Identifier: Apache-2.0
#include "stream_sources.hpp"

#include <array>
#include <stdexcept>

namespace torsion::canplay {

model::FaultConfig fault_from_name(const std::string& name) {
  model::FaultConfig f;
  if (name == "none") return f;
  if (name == "inner") f.spalls.push_back(model::default_spall(model::FaultKind::inner_race, 1));
  else if (name == "outer") f.spalls.push_back(model::default_spall(model::FaultKind::outer_race, 1));
  else if (name == "ball") f.spalls.push_back(model::default_spall(model::FaultKind::ball, 1));
  else if (name == "slip") f.slip.model = model::SlipModel::jitter;
  else throw std::invalid_argument("--fault must be one of none, inner, outer, ball, slip (got '" + name + "')");
  return f;
}

SimulatedStream::SimulatedStream(const model::GearboxConfig& gearbox, const model::FaultConfig& faults,
                                 std::uint64_t seed, const encoder::EncoderConfig& enc)
    : sim_(gearbox, faults, seed), encoder_(enc), samples_(2048), sample_pos_(samples_.size()) {
  edges_.reserve(4096);
}

void SimulatedStream::refill() {
  sim_.produce(samples_);
  sample_pos_ = 0;
}

bool SimulatedStream::next_edge(Edge& out) {
  while (edge_pos_ >= edges_.size()) {
    edges_.clear();
    edge_pos_ = 0;
    refill();
    for (const auto& s : samples_) encoder_.push(encoder::CarrierState{s.t_s, s.angle_rad, s.speed_rad_s}, edges_);
    sample_pos_ = samples_.size();
  }
  const auto& e = edges_[edge_pos_++];
  out = Edge{e.t_s, e.ticks, 0};
  return true;
}

bool SimulatedStream::next_ias(IasPoint& out) {
  if (sample_pos_ >= samples_.size()) refill();
  const auto& s = samples_[sample_pos_++];
  out = IasPoint{s.t_s, s.speed_rad_s};
  return true;
}

TickFileStream::TickFileStream(const std::string& path, std::uint16_t channel)
    : in_(path, std::ios::binary), channel_(channel) {
  if (!in_) throw std::runtime_error("cannot open counter-card stream '" + path + "'");
  queue_.reserve(4096);
}

bool TickFileStream::fill() {
  std::array<char, 16384> buf{};
  queue_.clear();
  queue_pos_ = 0;
  while (queue_.empty()) {
    in_.read(buf.data(), buf.size());
    const auto got = static_cast<std::size_t>(in_.gcount());
    if (got == 0) return false;
    const bool ok = decoder_.feed(
        std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(buf.data()), got),
        [&](const io::CounterRecord& r) {
          if (r.channel == channel_) queue_.push_back(r);
        });
    if (!ok) {
      throw std::runtime_error(std::string("counter-card stream header: ") +
                               std::string(io::to_string(decoder_.header_error())));
    }
  }
  return true;
}

bool TickFileStream::next_edge(Edge& out) {
  for (;;) {
    if (queue_pos_ >= queue_.size() && !fill()) return false;
    const io::CounterRecord r = queue_[queue_pos_++];
    std::uint64_t lost = 0;
    if (last_seq_) lost = static_cast<std::uint32_t>(r.sequence - *last_seq_ - 1U);
    last_seq_ = r.sequence;
    std::uint32_t ticks = 0;
    if (r.kind == io::CounterKind::latch) {
      if (!have_latch_) {  // the first latch only sets the reference
        have_latch_ = true;
        last_latch_ = r.value;
        continue;
      }
      ticks = r.value - last_latch_;  // mod 2^32: wrap-around handled
      last_latch_ = r.value;
    } else {
      ticks = r.value;
    }
    if ((r.flags & io::kCounterGap) != 0 && lost == 0) lost = 1;
    ticks_total_ += ticks;
    const double clock = decoder_.header().counter_clock_hz > 0 ? decoder_.header().counter_clock_hz : 80e6;
    out = Edge{ticks_total_ / clock, ticks, lost};
    return true;
  }
}

}  // namespace torsion::canplay
