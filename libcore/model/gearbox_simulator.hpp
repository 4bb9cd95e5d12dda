// SPDX-License-Identifier: Apache-2.0
#pragma once
// The virtual gearbox as a stream: the paper's lumped-parameter planetary model (eqs 1-31,
// docs/model.md) integrated with a fixed-step RK4, producing the carrier's angle and
// instantaneous angular speed at the configured output rate.
//
// Construction does all the work that may fail or allocate: validation (throws
// config::ConfigError with every problem), the static steady state (the speed is one of the
// unknowns), the linearised modes that fix the step, and the start-up transient
// (SimulationConfig::settle_s). After that produce() is noexcept and allocation-free, and the
// output is a deterministic function of (config, faults, seed) — also across produce() call
// boundaries: two calls of 500 samples give the same samples as one call of 1000.
//
// Faults follow their schedule (SpallConfig::onset_s, growth_m_per_s; SlipConfig::onset_s): a
// fault with an onset is absent until then — the output up to the onset is bit for bit the
// healthy gearbox's with the same seed — and appears between two steps; a growing spall's depth
// is updated every 10 ms of simulated time. Without a scheduled event the only cost per step is
// one comparison.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "model/gearbox_config.hpp"
#include "model/kinematics.hpp"

namespace torsion::model {

// One output sample of the carrier (the encoder's shaft).
struct CarrierSample {
  double t_s = 0;          // simulated time since the end of the start-up transient
  double angle_rad = 0;    // carrier absolute angle, continuous (not wrapped)
  double speed_rad_s = 0;  // carrier instantaneous angular speed
};

struct SimulatorStats {
  std::uint64_t rhs_evals = 0;       // right-hand-side evaluations, start-up included
  std::uint64_t steps = 0;           // integrator steps, start-up included
  std::uint64_t startup_rhs_evals = 0;
  double time_step_s = 0;            // fixed RK4 step in use
  double highest_mode_hz = 0;        // highest linearised natural frequency at the steady state
  double startup_wall_s = 0;         // wall time of construction (solve + modes + settle)
  double static_speed_rad_s = 0;     // carrier speed of the static (mean-stiffness) solution
  std::uint64_t nonfinite_events = 0;// steps whose state became non-finite (output then frozen)
};

// Where each planet bearing is loaded in the solved steady state (used to place default spalls).
struct LoadZone {
  double angle_rad = 0;        // direction of the most compressed ball, bearing frame (see SpallConfig)
  double max_ball_load_n = 0;  // load on the most loaded ball
  double radial_load_n = 0;    // magnitude of the resultant bearing load
};

// A spall of the fault schedule now (between produce() calls).
struct SpallState {
  bool active = false;   // false before its onset (then depth and relief are 0)
  double depth_m = 0;    // C_d now: depth_m + growth since the onset, capped at the ball radius
  double relief_m = 0;   // the largest drop a ball sees in it: the depth limited by the geometry,
                         // as of the last update (every 10 ms while it still changes)
};

class GearboxSimulator {
 public:
  // Uses config.faults.
  GearboxSimulator(const GearboxConfig& config, std::uint64_t seed = 1);
  // Overrides config.faults with `faults`.
  GearboxSimulator(const GearboxConfig& config, const FaultConfig& faults, std::uint64_t seed = 1);
  ~GearboxSimulator();
  GearboxSimulator(GearboxSimulator&&) noexcept;
  GearboxSimulator& operator=(GearboxSimulator&&) noexcept;
  GearboxSimulator(const GearboxSimulator&) = delete;
  GearboxSimulator& operator=(const GearboxSimulator&) = delete;

  // Fills every element of `out` with the next samples; returns out.size(). Never blocks,
  // never allocates. If the state ever became non-finite (a broken custom configuration), the
  // last finite sample is repeated and stats().nonfinite_events counts it.
  std::size_t produce(std::span<CarrierSample> out) noexcept;

  [[nodiscard]] double sample_rate_hz() const noexcept;
  [[nodiscard]] double time_s() const noexcept;  // t_s of the next sample
  // Steps the input torque T_in between produce() calls (a drive's new setpoint): the speed then
  // follows the model's dynamics to the new torque balance, T_in (1 + Z_r/Z_s) = T_out(w).
  void set_input_torque(double torque_n_m) noexcept;
  [[nodiscard]] const SimulatorStats& stats() const noexcept;
  [[nodiscard]] const GearboxConfig& config() const noexcept;
  [[nodiscard]] const FaultConfig& faults() const noexcept;  // with default angles resolved
  [[nodiscard]] LoadZone load_zone(int planet) const;         // 1-based
  // State of faults().spalls[index] as of the last integrator step.
  [[nodiscard]] SpallState spall_state(std::size_t index) const;
  // Kinematic frequencies at the static steady-state carrier speed.
  [[nodiscard]] PlanetaryFrequencies frequencies() const;

  // Energy bookkeeping, for tests: kinetic + potential energy of the whole model now (J), and the
  // work done on it by the input torque minus the work taken by the load since construction.
  [[nodiscard]] double total_energy_j() const noexcept;
  [[nodiscard]] double external_work_j() const noexcept;

  class Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace torsion::model
