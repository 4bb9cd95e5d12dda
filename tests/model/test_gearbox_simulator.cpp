// SPDX-License-Identifier: Apache-2.0
// Physical properties of the healthy virtual gearbox: torque balance, energy, spectrum,
// convergence in the step, determinism, and an allocation-free hot path.
#include "model/gearbox_simulator.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <vector>

#include "sim_helpers.hpp"
#include "spectrum_helpers.hpp"

using namespace torsion::model;
using namespace torsion::model::testing;

// Counting replacements of the global allocation functions (malloc-backed, hence the pragma:
// GCC cannot see that the replaced new and delete pair up).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

TEST(GearboxSimulator, SteadyCarrierSpeedFollowsTheTorqueBalance) {
  const auto c = test_config();
  const auto r = simulate(c, 1.0);
  // T_in (1 + Z_r/Z_s) = 0.75 ω²  →  ω = 27.60 rad/s (NOTES.md); nothing in the model is tuned to it.
  const double balance = std::sqrt(100.0 * (1 + 99.0 / 21.0) / 0.75);
  EXPECT_NEAR(balance, 27.60, 0.01);
  EXPECT_NEAR(r.mean / balance, 1.0, 0.01);
  EXPECT_NEAR(r.stats.static_speed_rad_s / balance, 1.0, 1e-3);
  EXPECT_NEAR(r.mean / r.stats.static_speed_rad_s, 1.0, 1e-3);  // no drift away from the solved state
  // The same law at another operating point: twice the torque, √2 times the speed.
  auto c2 = c;
  c2.load.input_torque_n_m = 200.0;
  const auto r2 = simulate(c2, 0.5);
  EXPECT_NEAR(r2.mean / (balance * std::sqrt(2.0)), 1.0, 0.01);
}

// A step of the drive's torque (the simulator plugin's torque_schedule): the model runs to the new
// torque balance through its own dynamics, in well under a second (linearised time constant
// J / (2 c w) ~ 0.1 s with the carrier-referred inertia).
TEST(GearboxSimulator, ATorqueStepSettlesAtTheNewTorqueBalance) {
  const auto c = test_config();
  GearboxSimulator sim(c);
  std::vector<CarrierSample> out(static_cast<std::size_t>(sim.sample_rate_hz()));  // 1 s
  sim.produce(out);
  sim.set_input_torque(70.0);
  sim.produce(out);  // the transient
  sim.produce(out);
  double mean = 0;
  for (const auto& s : out) mean += s.speed_rad_s;
  mean /= static_cast<double>(out.size());
  const double balance = std::sqrt(70.0 * (1 + 99.0 / 21.0) / 0.75);  // 23.09 rad/s
  EXPECT_NEAR(mean / balance, 1.0, 0.01) << mean;
  EXPECT_EQ(sim.stats().nonfinite_events, 0U);
}

TEST(GearboxSimulator, EnergyIsConservedWithoutDampingAtConstantMeshStiffness) {
  GearboxConfig c;
  c.simulation.settle_s = 0;
  c.mesh.model = MeshStiffnessModel::constant;
  c.mesh.damping_ratio = 0;
  for (auto* b : {&c.sun, &c.ring, &c.carrier}) b->support_damping_n_s_m = 0;
  c.ring_torsion.damping_n_m_s_rad = 0;
  c.input_coupling.damping_n_m_s_rad = 0;
  c.output_coupling.damping_n_m_s_rad = 0;
  c.bearing.pin_damping_n_s_m = c.bearing.bore_damping_n_s_m = c.bearing.sprung_damping_n_s_m = 0;
  GearboxSimulator sim(c, 1);
  const double e0 = sim.total_energy_j() - sim.external_work_j();
  std::vector<CarrierSample> s(200);
  double worst = 0;
  for (int k = 0; k < 30; ++k) {  // 0.3 s
    sim.produce(s);
    worst = std::max(worst, std::abs(sim.total_energy_j() - sim.external_work_j() - e0));
  }
  // Meanwhile the input delivers ~15.8 kW and the load takes it (4.7 kJ each way in 0.3 s), so a
  // wrong sign or lever arm anywhere in the power bookkeeping would show at the kJ level.
  std::printf("energy drift %.3e J of %.1f J\n", worst, e0);
  EXPECT_LT(worst / e0, 1e-6) << "energy drift " << worst << " J of " << e0 << " J";

  // The same bookkeeping with damping on must show the loss: the check can fail.
  GearboxConfig damped = c;
  damped.bearing.pin_damping_n_s_m = 1e5;
  damped.mesh.model = MeshStiffnessModel::constant;
  GearboxSimulator sim2(damped, 1);
  const double e1 = sim2.total_energy_j() - sim2.external_work_j();
  for (int k = 0; k < 30; ++k) sim2.produce(s);
  EXPECT_LT(sim2.total_energy_j() - sim2.external_work_j() - e1, 0.0);
}

TEST(GearboxSimulator, HealthySpectrumShowsTheRingMeshLineAndHarmonics) {
  const auto r = simulate(test_config(), 1.5);
  const auto s = amplitude_spectrum(r.speed, r.fs);
  for (int h = 1; h <= 3; ++h) {
    const double f = h * r.f.mesh_hz;  // Z_r f_c ≈ 435 Hz
    const double peak = s.peak(f, 1.5), floor = s.floor(f, 40.0, 4.0);
    EXPECT_GT(peak / floor, 100.0) << h << " x mesh at " << f << " Hz: " << peak << " vs floor " << floor;
  }
}

TEST(GearboxSimulator, HalvingTheStepChangesTheSpectrumBelow1kHzByLessThanOnePercent) {
  auto c = test_config();
  const auto a = simulate(c, 1.0);  // the step chosen from the modes
  c.simulation.time_step_s = a.stats.time_step_s / 2;
  const auto b = simulate(c, 1.0);
  EXPECT_GT(a.stats.time_step_s, 2e-5);
  const auto sa = amplitude_spectrum(a.speed, a.fs), sb = amplitude_spectrum(b.speed, b.fs);
  double num = 0, den = 0;
  for (std::size_t k = 1; k < sa.bin(1000.0); ++k) {
    num += (sa.amp[k] - sb.amp[k]) * (sa.amp[k] - sb.amp[k]);
    den += sa.amp[k] * sa.amp[k];
  }
  EXPECT_LT(std::sqrt(num / den), 0.01);
  EXPECT_NEAR(a.mean, b.mean, 1e-4 * a.mean);
}

TEST(GearboxSimulator, DeterministicPerSeedAndIndependentOfChunking) {
  auto c = test_config();
  c.simulation.settle_s = 0.05;
  c.faults.slip.model = SlipModel::jitter;
  GearboxSimulator a(c, 7), b(c, 7), d(c, 8);
  std::vector<CarrierSample> one(1000), chunk(7), other(1000);
  a.produce(one);
  std::size_t k = 0;
  while (k < one.size()) {
    const std::size_t n = std::min(chunk.size(), one.size() - k);
    b.produce(std::span(chunk).first(n));
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(chunk[i].speed_rad_s, one[k + i].speed_rad_s) << k + i;
      ASSERT_EQ(chunk[i].t_s, one[k + i].t_s);
    }
    k += n;
  }
  d.produce(other);
  double diff = 0;
  for (std::size_t i = 0; i < one.size(); ++i) diff = std::max(diff, std::abs(one[i].speed_rad_s - other[i].speed_rad_s));
  EXPECT_GT(diff, 0.0);  // another seed slips differently
  EXPECT_NEAR(one[1].t_s - one[0].t_s, 1.0 / 20000.0, 1e-12);
  EXPECT_GT(one[999].angle_rad, one[0].angle_rad);
}

TEST(GearboxSimulator, ProduceAllocatesNothing) {
  auto c = test_config();
  c.simulation.settle_s = 0.01;
  c.faults.slip.model = SlipModel::memory;
  c.faults.spalls.push_back(default_spall(FaultKind::inner_race, 1));
  c.faults.spalls.push_back(default_spall(FaultKind::ball, 2));
  GearboxSimulator sim(c, 3);
  std::vector<CarrierSample> s(2000);
  g_allocations = 0;
  g_counting = true;
  sim.produce(s);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_EQ(sim.stats().nonfinite_events, 0u);
}

TEST(GearboxSimulator, FaultsThatAppearAndGrowAllocateNothingEither) {
  auto c = test_config();
  c.simulation.settle_s = 0.01;
  c.faults.slip.model = SlipModel::jitter;
  c.faults.slip.onset_s = 0.05;
  auto inner = default_spall(FaultKind::inner_race, 1);
  inner.onset_s = 0.02;
  inner.depth_m = 2e-5;
  inner.growth_m_per_s = 1e-4;
  auto ball = default_spall(FaultKind::ball, 2);
  ball.onset_s = 0.07;
  c.faults.spalls = {inner, ball};
  GearboxSimulator sim(c, 3);
  std::vector<CarrierSample> s(2000);  // 0.1 s: every onset and several depth updates
  g_allocations = 0;
  g_counting = true;
  sim.produce(s);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0);
  EXPECT_TRUE(sim.spall_state(0).active && sim.spall_state(1).active);
  EXPECT_GT(sim.spall_state(0).relief_m, 2e-5);
  EXPECT_EQ(sim.stats().nonfinite_events, 0u);
}

TEST(GearboxSimulator, PlanetBearingLoadZoneFacesTheCarrierCentre) {
  GearboxSimulator sim(test_config(), 1);
  const double w = sim.stats().static_speed_rad_s;
  const GearboxConfig c;
  // Bearing load: centrifugal force of planet, outer race and sprung mass, plus both mesh forces.
  const double centrifugal = (c.planet.mass_kg + c.bearing.outer_race_mass_kg + c.bearing.sprung_mass_kg) * 0.3 * w * w;
  const double mesh = 2 * 100.0 / (3 * 0.105 * std::cos(20 * std::numbers::pi / 180)) * std::cos(20 * std::numbers::pi / 180);
  for (int p = 1; p <= 3; ++p) {
    const auto z = sim.load_zone(p);
    EXPECT_NEAR(z.radial_load_n / std::hypot(centrifugal, mesh), 1.0, 0.02);
    // The planet hangs on its pin: the loaded balls sit on the pin's side towards the carrier centre,
    // turned towards the trailing side by the tangential mesh load.
    EXPECT_GT(std::abs(z.angle_rad), std::numbers::pi / 2);
    EXPECT_NEAR(std::abs(z.angle_rad), std::numbers::pi - std::atan2(mesh, centrifugal), 0.05);
  }
}
