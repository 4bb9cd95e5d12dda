// SPDX-License-Identifier: Apache-2.0
#pragma once
// The channel every end-to-end test and benchmark of the pipeline analyses: the carrier of the
// paper's planetary gearbox (21/39/99 teeth, 3 planets) read by the 5000-line encoder, the planet
// bearing with its rotating outer race, the windows of configs/torsiond.json (65536 lines, hop
// half of it). A faulty gearbox from the start is judged by its absolute scores (no baseline).
// Callers change what their test is about (ring policy, hysteresis, speed).
#include <cstddef>
#include <string>

#include "daemon/pipeline/pipeline_config.hpp"

namespace torsion::test {

inline daemon::pipeline::ChannelSpec paper_carrier_channel(const std::string& name, std::size_t source,
                                                           double carrier_speed_hz = 4.377) {
  daemon::pipeline::ChannelSpec c;
  c.name = name;
  c.source = source;
  c.source_channel = 0;
  c.input = daemon::pipeline::ChannelInput::encoder_ticks;
  c.window.length = 65536;
  c.window.hop = 32768;
  c.ring.capacity = 1 << 20;
  c.ring.overrun = io::OverrunPolicy::drop_newest;
  c.machine.rotating_race = diag::RotatingRace::outer;
  c.machine.bearing.rolling_elements = 8;
  c.machine.bearing.element_diameter_m = 0.01;
  c.machine.bearing.pitch_diameter_m = 0.07;
  c.machine.has_gearbox = true;
  c.machine.gearbox.teeth = {21, 39, 99};
  c.machine.gearbox.planets = 3;
  c.machine.gearbox.carrier_speed_hz = carrier_speed_hz;
  c.diagnosis.use_baseline = false;
  return c;
}

}  // namespace torsion::test
