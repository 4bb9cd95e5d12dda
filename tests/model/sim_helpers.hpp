// SPDX-License-Identifier: Apache-2.0
#pragma once
// Runs the virtual gearbox for the model tests.

#include <numbers>
#include <vector>

#include "model/gearbox_simulator.hpp"

namespace torsion::model::testing {

struct Run {
  std::vector<double> speed;  // carrier IAS, rad/s
  double fs = 0;
  PlanetaryFrequencies f;
  SimulatorStats stats;
  double mean = 0;
};

inline Run simulate(const GearboxConfig& c, double seconds, std::uint64_t seed = 1) {
  GearboxSimulator sim(c, seed);
  std::vector<CarrierSample> s(static_cast<std::size_t>(seconds * sim.sample_rate_hz()));
  sim.produce(s);
  Run r;
  r.fs = sim.sample_rate_hz();
  r.stats = sim.stats();
  r.speed.reserve(s.size());
  for (const auto& x : s) r.speed.push_back(x.speed_rad_s);
  for (double w : r.speed) r.mean += w;
  r.mean /= static_cast<double>(r.speed.size());
  r.f = planetary_frequencies(c.teeth, c.bearing.geometry, r.mean / (2 * std::numbers::pi));
  return r;
}

// Shorter start-up for tests: the static solve leaves little to settle.
inline GearboxConfig test_config() {
  GearboxConfig c;
  c.simulation.settle_s = 0.3;
  return c;
}

}  // namespace torsion::model::testing
