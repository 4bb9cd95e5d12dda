// SPDX-License-Identifier: Apache-2.0
// The virtual gearbox through the virtual encoder and counter card (libcore/encoder): tick counts
// → eq. 40 → IAS reproduces the simulated carrier speed within the counter's quantisation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "model/gearbox_simulator.hpp"
#include "sim_helpers.hpp"

using namespace torsion;

TEST(ModelEncoder, TickCountsGiveTheSimulatedSpeedWithinQuantisation) {
  auto c = model::testing::test_config();
  c.faults.spalls.push_back(model::default_spall(model::FaultKind::inner_race, 1));
  model::GearboxSimulator sim(c, 1);
  std::vector<model::CarrierSample> s(static_cast<std::size_t>(0.5 * sim.sample_rate_hz()));
  sim.produce(s);
  encoder::EncoderConfig ec;  // R = 5000, 80 MHz
  encoder::VirtualEncoder enc(ec);
  std::vector<encoder::EncoderEdge> edges;
  for (const auto& x : s) enc.push(encoder::CarrierState{x.t_s, x.angle_rad, x.speed_rad_s}, edges);
  const double revs = (s.back().angle_rad - s.front().angle_rad) / (2 * std::numbers::pi);
  ASSERT_NEAR(static_cast<double>(edges.size()), revs * 5000, 2.0);
  encoder::IasFromTicks ias(ec);
  const double pitch = 2 * std::numbers::pi / 5000;
  double mean = 0;
  std::size_t checked = 0;
  for (std::size_t i = 1; i < edges.size(); ++i) {
    const auto out = ias.push_ticks(edges[i].ticks);
    const double true_mean = pitch / (edges[i].t_s - edges[i - 1].t_s);  // the trajectory's own mean speed
    const double n = static_cast<double>(edges[i].ticks);
    // eq. 40 with n within one tick of f·Δt: |ω - ω_true| <= ω_true / (n - 1).
    ASSERT_LE(std::abs(out.speed_rad_s - true_mean), true_mean / (n - 1)) << "edge " << i;
    EXPECT_EQ(out.flags & encoder::kIasBadMask, 0u) << "edge " << i;
    mean += out.speed_rad_s;
    ++checked;
  }
  mean /= static_cast<double>(checked);
  double sim_mean = 0;
  for (const auto& x : s) sim_mean += x.speed_rad_s;
  sim_mean /= static_cast<double>(s.size());
  // Angle-domain and time-domain means differ only by the (tiny) speed variance weighting.
  EXPECT_NEAR(mean / sim_mean, 1.0, 1e-4);
}
