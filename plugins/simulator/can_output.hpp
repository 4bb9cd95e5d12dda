// SPDX-License-Identifier: Apache-2.0
#pragma once
// The simulator's CAN output ("can" options, simulator_options.hpp): the stream the model thread
// produces, encoded in the torsion CAN wire format and sent by a sender thread of its own, so that a
// slow, busy or dead bus never stalls the model.
//
//   model thread ──push_edge/push_ias──► CanTickEncoder / CanIasEncoder ──frames──► SPSC frame queue
//   sender thread ◄── pops ──┘  FrameSink (SocketCAN interface and/or candump -L log)
//
// Channel 0 (encoder edges) travels as tick counts n_i = latch_i − latch_(i−1): the first edge of
// the run (counted from the counter start) is not sent, so the CAN stream carries exactly the n_i
// the host forms from the directly delivered latches, with the same edge sequence numbers.
// Channel 1 (IAS) travels with its sample index.
//
// Batching: a frame leaves when full (4 edges classic, 50 FD); a partial frame leaves at the end of
// the model chunk after which it would otherwise wait longer than batch_timeout_ms (stream time =
// wall time in realtime mode), so CAN adds at most batch_timeout_ms to the direct path's latency.
//
// Frames that are not sent are counted per reason in the source's counters (kind error: they are
// frames, not host samples; the receiving side sees them as sequence gaps):
//   can_frames_sent      (info)  frames handed to the interface (or to the log when there is none)
//   can_batch_flushes    (info)  partial frames sent on the batching timeout
//   can_queue_overrun    (error) realtime: the sender fell behind, the frame queue was full
//   can_bus_busy         (error) the transmit queue stayed full for busy_timeout_ms
//   can_interface_down   (error) ENETDOWN/ENODEV/ENXIO: interface down or gone (logged once per episode)
//   can_send_error       (error) any other send failure, or the log file failed
//   can_discarded_at_stop(info)  frames still queued when stop() gave up draining (after 500 ms)
// In free-running mode the model thread waits for room in the frame queue instead of dropping
// (the sender always drains it: sent, or dropped and counted), so it runs as fast as the bus allows.

#include <atomic>
#include <cstdint>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "io/can_codec.hpp"
#include "io/spsc_ring.hpp"
#include "simulator/simulator_options.hpp"
#include "socketcan/frame_sink.hpp"
#include "source/plugin.hpp"

namespace torsion::plugins::simulator {

class CanOutput {
 public:
  // Opens the interface and/or the log file. Throws source::IoError naming the interface (no
  // PF_CAN, no such interface, no FD MTU) or the file. Registers its counters in `counters`.
  // `block_when_full`: free-running mode (wait for queue room instead of dropping).
  CanOutput(const CanOutputOptions& options, source::CounterSet& counters, const source::HostContext& host,
            bool block_when_full);
  ~CanOutput();
  CanOutput(const CanOutput&) = delete;
  CanOutput& operator=(const CanOutput&) = delete;

  void start();  // starts the sender thread
  // Sends the partial frames, drains the queue (at most ~500 ms), joins the sender thread. Call
  // after the model thread has stopped (it owns the encoders while running).
  void stop() noexcept;

  // Model thread. `t_s`: stream time of the sample (seconds since the run started).
  void push_edge(std::uint64_t edge_index, std::uint32_t ticks, std::uint32_t latch, bool first_edge, double t_s,
                 const std::atomic<bool>& stop) noexcept;
  void push_ias(std::uint64_t index, double speed_rad_s, double t_s, const std::atomic<bool>& stop) noexcept;
  // At the end of each model chunk: flushes partial frames that would wait past the batching
  // timeout before the next chunk (`chunk_period_s` later).
  void end_chunk(double t_s, double chunk_period_s, const std::atomic<bool>& stop) noexcept;

 private:
  struct Batch {  // when the pending frame of one encoder started filling
    bool open = false;
    double since_s = 0.0;
  };
  void enqueue(const io::CanFrame& f, const std::atomic<bool>& stop) noexcept;
  void note_push(Batch& b, bool emitted, double t_s) noexcept;
  void flush_all(const std::atomic<bool>& stop) noexcept;
  void run_sender() noexcept;
  void send(const io::CanFrame& f) noexcept;

  CanOutputOptions opt_;
  source::CounterSet& counters_;
  source::HostContext host_;
  bool block_;
  std::unique_ptr<socketcan::FrameSink> can_;
  std::ofstream log_file_;
  std::unique_ptr<socketcan::FrameSink> log_;
  io::SpscRing<io::CanFrame> queue_;

  const io::CanChannelMap* tick_map_ = nullptr;
  const io::CanChannelMap* ias_map_ = nullptr;
  std::optional<io::CanTickEncoder> ticks_;  // made at the first edge that has a tick count
  std::optional<io::CanIasEncoder> ias_;
  Batch tick_batch_, ias_batch_;

  std::size_t sent_ = 0, flushes_ = 0, overrun_ = 0, busy_ = 0, down_ = 0, send_error_ = 0, discarded_ = 0;
  bool failing_ = false;  // sender thread: inside an episode of failed sends (logged once)

  std::thread sender_;
  std::atomic<bool> finish_{false};
  std::atomic<std::int64_t> drain_deadline_ns_{0};
  std::atomic<bool> never_stop_{false};  // for the final flush, after the model thread has stopped
};

}  // namespace torsion::plugins::simulator
