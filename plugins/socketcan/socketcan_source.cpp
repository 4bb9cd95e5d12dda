// SPDX-License-Identifier: Apache-2.0
#include "socketcan/socketcan_source.hpp"

#include <algorithm>
#include <system_error>

#include "socketcan/frame_convert.hpp"

namespace torsion::plugins::socketcan {
namespace {

std::uint32_t abi_flags(std::uint32_t io_flags) noexcept {
  std::uint32_t f = 0;
  if ((io_flags & io::kSampleGapBefore) != 0) f |= TORSION_SAMPLE_GAP_BEFORE;
  if ((io_flags & (io::kSampleSaturated | io::kSampleClipped)) != 0) f |= TORSION_SAMPLE_SATURATED;
  if ((io_flags & io::kSampleInvalid) != 0) f |= TORSION_SAMPLE_LINE_ERROR;
  return f;
}

}  // namespace

SocketCanSource::SocketCanSource(config::ObjectReader& options, const source::HostContext& host)
    : host_(host), rx_(SocketCanReader::kMaxBatch), pending_(kPendingCapacity) {
  parse_socketcan_options(options, options_);
  if (!options.problems().empty()) return;  // the wrapper reports them and destroys us
  decoder_ = std::make_unique<io::CanDecoder>(options_.mapping);
  channels_.resize(options_.channels.size());
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const auto& c = options_.channels[i];
    auto& info = channels_[i];
    info.name = c.name;
    info.clock = TORSION_CLOCK_MONOTONIC;  // kernel receive timestamps, converted
    info.nominal_rate_hz = c.nominal_rate_hz;
    const auto m = std::find_if(options_.mapping.channels.begin(), options_.mapping.channels.end(),
                                [&](const io::CanChannelMap& e) { return e.channel == i; });
    const bool ticks = m != options_.mapping.channels.end() && m->payload == io::CanPayload::ticks;
    info.kind = ticks ? TORSION_CHANNEL_ENCODER_TICKS : TORSION_CHANNEL_IAS;
    info.lines_per_rev = ticks ? c.lines_per_rev : 0;
    info.counter_clock_hz = ticks ? c.counter_clock_hz : 0.0;
  }
  reader_ = std::make_unique<SocketCanReader>(options_.socket);
}

SocketCanSource::~SocketCanSource() = default;

void SocketCanSource::start() {
  try {
    reader_->open();
  } catch (const std::system_error& e) {
    throw source::IoError(std::string("socketcan ") + options_.socket.interface + ": " + e.what());
  }
  decoder_->reset_sequences();
  pending_begin_ = pending_end_ = 0;
  last_link_ = LinkState::up;
  last_bus_ = reader_->bus_state();
  report_transitions();
}

void SocketCanSource::stop() {
  reader_->wake();
  reader_->close();
  pending_begin_ = pending_end_ = 0;
}

source::ReadStatus SocketCanSource::read(std::span<torsion_sample> out, std::size_t& count,
                                         std::chrono::milliseconds timeout) {
  count = 0;
  if (pending_begin_ == pending_end_) {
    pending_begin_ = pending_end_ = 0;
    const std::size_t n = reader_->read(rx_, timeout);
    if (reader_->link_state() != last_link_ || reader_->bus_state() != last_bus_) report_transitions();
    decode_frames(n);
  }
  const std::size_t n = std::min(out.size(), pending_end_ - pending_begin_);
  for (std::size_t i = 0; i < n; ++i) {
    const io::Sample& s = pending_[pending_begin_ + i];
    out[i] = torsion_sample{static_cast<std::uint64_t>(s.timestamp_ns), s.index, s.value,
                            static_cast<std::uint32_t>(s.channel), abi_flags(s.flags)};
  }
  pending_begin_ += n;
  count = n;
  return n > 0 ? source::ReadStatus::ok : source::ReadStatus::timeout;
}

void SocketCanSource::decode_frames(std::size_t n_frames) noexcept {
  for (std::size_t i = 0; i < n_frames; ++i) {
    const io::CanFrame f = from_kernel(rx_[i].frame, rx_[i].is_fd);
    const std::span<io::Sample> room(pending_.data() + pending_end_, pending_.size() - pending_end_);
    if (room.size() < io::kCanMaxSamplesPerFrame) ++truncated_samples_;  // cannot happen: sized for a full batch
    const io::CanDecodeResult r = decoder_->decode(f, static_cast<std::int64_t>(rx_[i].timestamp_ns), room);
    pending_end_ += r.count;
  }
}

void SocketCanSource::report_transitions() noexcept {
  const LinkState link = reader_->link_state();
  const BusState bus = reader_->bus_state();
  const auto& c = reader_->counters();
  try {
    if (link != last_link_) {
      if (link == LinkState::down) {
        host_.log(TORSION_LOG_WARN, "interface " + options_.socket.interface +
                                        " is down or gone; reopening with backoff (losses so far: " +
                                        std::to_string(c.link_down.load()) + ")");
      } else if (link == LinkState::up) {
        host_.log(TORSION_LOG_INFO, "interface " + options_.socket.interface + " is back (reopen " +
                                        std::to_string(c.reopens.load()) + ")");
      }
    }
    if (bus != last_bus_) {
      host_.log(bus == BusState::active ? TORSION_LOG_INFO : TORSION_LOG_WARN,
                "interface " + options_.socket.interface + ": bus state " + bus_state_name(bus));
    }
  } catch (...) {
  }
  last_link_ = link;
  last_bus_ = bus;
}

void SocketCanSource::fill_stats(torsion_source_stats& out) const noexcept {
  const io::CanDecodeStats& d = decoder_->stats();
  const SocketCanCounters& c = reader_->counters();
  std::uint32_t n = 0;
  const bool host_reads_kinds = out.struct_size >= sizeof(torsion_source_stats);
  torsion_counter_kind kind = TORSION_COUNTER_LOSS;
  const auto put = [&](const char* name, std::uint64_t v) {
    if (n >= TORSION_SOURCE_MAX_COUNTERS) return;
    if (host_reads_kinds) out.counter_kinds[n] = static_cast<std::uint8_t>(kind);
    out.counters[n++] = {name, v};
  };
  kind = TORSION_COUNTER_LOSS;  // samples
  put("sequence_gap", d.lost_samples + truncated_samples_);
  kind = TORSION_COUNTER_ERROR;  // frames / events
  put("unknown_id", d.count(io::CanReject::unknown_id));
  put("not_data", d.count(io::CanReject::not_data));
  put("bad_length", d.count(io::CanReject::bad_length));
  put("bad_header", d.count(io::CanReject::bad_header));
  put("impossible_count", d.count(io::CanReject::impossible_count));
  put("sequence_stale", d.count(io::CanReject::sequence_stale));
  put("kernel_queue_drop", c.kernel_drops.load(std::memory_order_relaxed));
  put("error_frame", c.error_frames.load(std::memory_order_relaxed));
  put("link_down", c.link_down.load(std::memory_order_relaxed));
  put("socket_error", c.read_errors.load(std::memory_order_relaxed) + c.malformed.load(std::memory_order_relaxed));
  kind = TORSION_COUNTER_INFO;
  put("frames", c.frames.load(std::memory_order_relaxed));
  put("bus_off", c.bus_off.load(std::memory_order_relaxed));
  put("error_passive", c.error_passive.load(std::memory_order_relaxed));
  put("reopens", c.reopens.load(std::memory_order_relaxed));
  put("latch_mismatch", d.latch_mismatches);
  out.counter_count = n;
  out.samples_lost = d.lost_samples + truncated_samples_;
  out.errors = d.rejected_total() + c.kernel_drops.load(std::memory_order_relaxed) +
               c.error_frames.load(std::memory_order_relaxed) + c.link_down.load(std::memory_order_relaxed) +
               c.read_errors.load(std::memory_order_relaxed) + c.malformed.load(std::memory_order_relaxed);
}

}  // namespace torsion::plugins::socketcan
