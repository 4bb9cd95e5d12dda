// SPDX-License-Identifier: Apache-2.0
#pragma once
// Options of the socketcan source (the "options" object of a source with "plugin": "socketcan").
//
//   { "interface": "can0",              // required: the SocketCAN interface (1..15 characters)
//     "fd": true,                       // receive CAN FD frames too (CAN_RAW_FD_FRAMES)
//     "error_frames": true,             // subscribe to controller error frames (counted, bus state)
//     "receive_buffer_bytes": 4194304,  // socket queue (~4600 frames); SO_RCVBUFFORCE when allowed,
//                                       //   else SO_RCVBUF (capped by net.core.rmem_max); 0 = default
//     "reopen": { "initial_s": 0.05,    // first retry after the interface went away, doubled ...
//                 "max_s": 2.0 },       // ... up to this (initial <= max)
//     "can": { "channels": [ ... ] },   // io::parse_can_mapping: CAN ids → channels, payload kind
//     "channels": [                     // one per source channel index 0..N-1 (optional: by default
//       { "name": "carrier",            //   "ch<i>" for every channel the mapping names)
//         "lines_per_rev": 5000,        // encoder_ticks channels: R ...
//         "counter_clock_hz": 80e6,     //   ... and f_counter of the counter that made the counts
//         "nominal_rate_hz": 0 } ] }    // expected samples (edges) per second, 0 = unknown
//
// Every channel index the mapping uses must be < the channel count and every channel must be
// mapped by exactly one CAN id. Kernel filters are set for exactly the mapped ids.

#include <cstdint>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "io/can_codec.hpp"
#include "socketcan/socket_can_reader.hpp"

namespace torsion::plugins::socketcan {

struct SocketCanChannel {
  std::string name;
  double nominal_rate_hz = 0.0;
  std::uint32_t lines_per_rev = 5000;
  double counter_clock_hz = 80e6;
};

struct SocketCanSourceOptions {
  SocketCanOptions socket;                // interface, fd, error frames, buffer, backoff; ids from `mapping`
  io::CanMapping mapping;
  std::vector<SocketCanChannel> channels;  // index = source channel
};

// Reads every key above with defaults, reports problems through `r` (with JSON pointers), calls
// r.finish().
void parse_socketcan_options(config::ObjectReader& r, SocketCanSourceOptions& out);

}  // namespace torsion::plugins::socketcan
