// SPDX-License-Identifier: Apache-2.0
#pragma once
// Options of the simulator source (a source's "options" object in the daemon config):
//
//   { "gearbox": "",              // gearbox JSON (configs/paper-gearbox.json shape); "" = the shipped
//                                 //   <data_dir>/configs/paper-gearbox.json
//     "fault": "config",          // config | none | inner | outer | ball | slip: "config" keeps the
//                                 //   gearbox file's faults, the others replace them with the default
//                                 //   spall (model::default_spall) or slip on `planet`, from t = 0
//                                 //   (a one-entry schedule with onset 0)
//     "planet": 1,                // 1-based planet carrying the fault
//     "faults": [ ... ],          // instead of "fault"/"planet": a fault schedule
//                                 //   (model/fault_schedule.hpp): faults that appear at onset_s
//                                 //   (simulated s), grow, several at once, e.g.
//                                 //   [{"kind": "inner", "planet": 1, "onset_s": 60, "depth_mm": 0.05,
//                                 //     "growth_mm_per_h": 0.5}]; [] = healthy
//     "torque_schedule": [ ... ], // steps of the drive's input torque T_in at simulated times, e.g.
//                                 //   [{"at_s": 40, "input_torque_n_m": 70}]: two operating points (the
//                                 //   carrier speed follows the torque balance, w ~ sqrt(T_in) with the
//                                 //   quadratic load); an entry at 0 replaces the gearbox file's torque
//     "seed": 1,                  // model randomness (slip)
//     "mode": "realtime",         // realtime: paced to the wall clock | free_running: as fast as the
//                                 //   model runs, blocking (never dropping) when the reader is slow
//     "speed_factor": 1.0,        // time compression k: the gearbox runs k times faster (all speeds and
//                                 //   frequencies x k, orders unchanged): k x the edge rate
//     "loop_s": 0,                // > 0: simulate this many seconds once at start-up and replay them
//                                 //   cyclically (angle continued) — for rates the live model cannot reach
//     "emit_ias": false,          // also deliver the model's IAS on channel 1 (output rate x k)
//     "encoder": { ... },         // encoder::EncoderConfig: lines_per_rev, counter_clock_hz, line errors
//     "initial_counter": 0,       // counter value at the first sample (exercise wrap-around)
//     "buffer_samples": 262144,   // plugin-internal queue between the model thread and read()
//     "can": { ... } }            // also send the stream as CAN frames (CanOutputOptions below)
//
// "can" (absent = no CAN output): the simulator's stream encoded in the torsion CAN wire format
// (docs/can-wire-format.md) and sent on a SocketCAN interface and/or written as a candump -L log:
//
//   { "interface": "vcan0",       // SocketCAN interface to send on ("" = none)
//     "log": "",                  // candump -L log file to write as well/instead ("" = none);
//                                 //   at least one of interface and log
//     "channels": [ { "id": "0x120", "channel": 0, "payload": "ticks", "fd": true } ],
//                                 // io::CanMapping: channel 0 (edges) needs payload "ticks",
//                                 //   channel 1 (IAS, needs emit_ias) "ias_f32" or "ias_i16"
//     "deliver": true,            // true: samples also go to the host (read()) as without "can", so a
//                                 //   daemon can analyse the direct and the CAN-received channel side
//                                 //   by side; false: CAN only — read() delivers nothing (the
//                                 //   channels are still declared: they describe what the CAN ids
//                                 //   carry), and the daemon shows the source as stalled
//     "batch_timeout_ms": 5,      // a partial frame is sent rather than held longer than this
//     "busy_timeout_ms": 20,      // a frame waits this long for a full transmit queue, then is dropped
//     "queue_frames": 8192 }      // frames between the model thread and the sender thread

#include <cstdint>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "encoder/encoder_config.hpp"
#include "io/can_codec.hpp"
#include "model/fault_schedule.hpp"
#include "model/gearbox_config.hpp"

namespace torsion::plugins::simulator {

enum class FaultChoice { config, none, inner, outer, ball, slip };
enum class Mode { realtime, free_running };

struct CanOutputOptions {
  bool enabled = false;  // the "can" object is present
  std::string interface;
  std::string log;
  io::CanMapping mapping;
  bool deliver = true;
  double batch_timeout_ms = 5.0;
  double busy_timeout_ms = 20.0;
  std::size_t queue_frames = 8192;
  [[nodiscard]] bool any_fd() const noexcept;
  [[nodiscard]] const io::CanChannelMap* find(std::uint16_t channel) const noexcept;
};

// One step of the input torque (the "torque_schedule" option).
struct TorqueStep {
  double at_s = 0;             // simulated seconds; strictly increasing along the schedule
  double input_torque_n_m = 0; // > 0
};

struct SimulatorOptions {
  std::string gearbox;
  FaultChoice fault = FaultChoice::config;
  int planet = 1;
  bool has_schedule = false;         // "faults" given: it replaces the gearbox file's faults
  model::FaultSchedule schedule;
  std::vector<TorqueStep> torque_schedule;
  std::uint64_t seed = 1;
  Mode mode = Mode::realtime;
  double speed_factor = 1.0;
  double loop_s = 0.0;
  bool emit_ias = false;
  // The paper's encoder and card, with a real encoder's edge jitter (the model's IAS is exact; a
  // measured one never is: docs/model.md, "Measurement noise"). "edge_jitter_s": 0 makes it ideal.
  encoder::EncoderConfig encoder = [] {
    encoder::EncoderConfig e;
    e.edge_jitter_s = encoder::kTypicalEdgeJitterS;
    return e;
  }();
  std::uint32_t initial_counter = 0;
  std::size_t buffer_samples = 262144;
  CanOutputOptions can;
};

// Reads every key with defaults, reports problems through `r`, calls r.finish().
void parse_simulator_options(config::ObjectReader& r, SimulatorOptions& out);

// The gearbox file (default: <data_dir>/configs/paper-gearbox.json) with the fault choice or the
// schedule applied. Throws config::ConfigError (the file's problems) or std::runtime_error.
model::GearboxConfig resolve_gearbox(const SimulatorOptions& o, const std::string& data_dir);

// The checks of the fault choice against the gearbox (the planet exists; a schedule's entries fit
// it), reported through `r` (the options' reader) at the options' pointers. True when all is well.
bool check_faults(const SimulatorOptions& o, const model::GearboxConfig& g, config::ObjectReader& r);

}  // namespace torsion::plugins::simulator
