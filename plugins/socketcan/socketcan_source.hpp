// SPDX-License-Identifier: Apache-2.0
#pragma once
// The socketcan source: CAN frames from a SocketCAN interface (SocketCanReader), decoded with the
// torsion wire format (io::CanDecoder) into samples. One channel per mapped CAN id: encoder tick
// counts (TORSION_CHANNEL_ENCODER_TICKS, value = n_i) or IAS (TORSION_CHANNEL_IAS, rad/s).
//
// Loss is never silent: sequence jumps flag the next sample TORSION_SAMPLE_GAP_BEFORE and count
// the lost samples (sequence_gap); kernel socket-queue drops, rejected frames per reason, error
// frames, interface losses and reopens, bus-off and error-passive events are counters in stats().
// Interface and bus state changes are logged through the host (rare events, never per frame).
// An outage shorter than the wire sequence range (2^16 edges for classic tick frames, 2^32 for FD)
// is measured exactly by the sequence jump; a longer one is undercounted modulo that range.

#include <array>
#include <memory>
#include <vector>

#include "io/can_codec.hpp"
#include "socketcan/socket_can_reader.hpp"
#include "socketcan/socketcan_options.hpp"
#include "source/plugin.hpp"

namespace torsion::plugins::socketcan {

class SocketCanSource final : public source::Source {
 public:
  SocketCanSource(config::ObjectReader& options, const source::HostContext& host);
  ~SocketCanSource() override;

  [[nodiscard]] const std::vector<source::ChannelInfo>& channels() const noexcept override { return channels_; }
  void start() override;
  source::ReadStatus read(std::span<torsion_sample> out, std::size_t& count,
                          std::chrono::milliseconds timeout) override;
  void stop() override;
  void fill_stats(torsion_source_stats& out) const noexcept override;

  [[nodiscard]] const SocketCanSourceOptions& options() const noexcept { return options_; }

 private:
  void decode_frames(std::size_t n_frames) noexcept;
  void report_transitions() noexcept;

  static constexpr std::size_t kPendingCapacity = SocketCanReader::kMaxBatch * io::kCanMaxSamplesPerFrame;

  source::HostContext host_;
  SocketCanSourceOptions options_;
  std::vector<source::ChannelInfo> channels_;
  std::unique_ptr<SocketCanReader> reader_;
  std::unique_ptr<io::CanDecoder> decoder_;
  std::vector<RxFrame> rx_;
  std::vector<io::Sample> pending_;
  std::size_t pending_begin_ = 0;
  std::size_t pending_end_ = 0;
  std::uint64_t truncated_samples_ = 0;  // decoder output that did not fit (cannot happen; counted)
  LinkState last_link_ = LinkState::closed;
  BusState last_bus_ = BusState::active;
};

}  // namespace torsion::plugins::socketcan
