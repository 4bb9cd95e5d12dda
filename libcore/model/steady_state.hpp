// SPDX-License-Identifier: Apache-2.0
#pragma once
// Start-up of the virtual gearbox: the static steady state in the carrier frame (all relative
// coordinates at rest, the carrier turning at a constant speed that is itself an unknown), and the
// linearised modes there that fix the RK4 step. Internal to libcore/model.

#include <vector>

#include "model/planetary_model.hpp"

namespace torsion::model {

struct SteadyState {
  std::vector<double> y;        // full state (work entry 0), θ_c = 0
  double speed_rad_s = 0;       // carrier speed Ω
  double residual = 0;          // largest |acceleration| left, scaled (see .cpp)
  int iterations = 0;
};

// Analytic first guess (torque balance, mesh loads, bearing deflections planet by planet) polished
// by Newton's method on all n accelerations with Ω as the unknown in θ_c's place. Uses the mean
// mesh stiffness. Throws std::runtime_error if Newton does not converge.
SteadyState solve_steady_state(PlanetaryModel& model);

// Jacobian of the right-hand side at y (finite differences, mean mesh stiffness).
std::vector<double> linearise(PlanetaryModel& model, const std::vector<double>& y);

struct ModeSummary {
  double highest_mode_hz = 0;       // largest |λ| / 2π
  double rk4_stable_step_s = 0;     // largest h with every λ h inside the RK4 stability region
};
ModeSummary linear_modes(PlanetaryModel& model, const std::vector<double>& y);

}  // namespace torsion::model
