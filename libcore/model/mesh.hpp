// SPDX-License-Identifier: Apache-2.0
#pragma once
// Involute geometry and time-varying mesh stiffness of the sun-planet and ring-planet meshes.
//
// Stiffness model: the contact-ratio ("rectangular wave") model with trapezoidal transitions.
// Over one mesh period (cycle position u in [0, 1), u = 0 when a new tooth pair enters contact)
// floor(ε)+1 pairs carry load while u < ε - floor(ε), floor(ε) pairs afterwards; the stiffness
// steps between k_low and k_high = ratio · k_low with linear ramps of width `transition` centred
// on the switch points, so the force stays continuous for the integrator. k_low follows from the
// configured mean stiffness. Phasing (Parker & Lin, J. Mech. Des. 126 (2004) 365): planet i's sun
// mesh runs at cycle Z_s (θ_s - θ_c - ψ_i)/2π and its ring mesh at Z_r (θ_c - θ_r + ψ_i)/2π; the
// ring mesh leads the sun mesh of the same planet by γ_rs (docs/model.md derives it).

#include <cmath>

#include "model/gearbox_config.hpp"

namespace torsion::model {

struct MeshGeometry {
  double sun_base_radius_m = 0, planet_base_radius_m = 0, ring_base_radius_m = 0;
  double carrier_radius_m = 0;      // r_c = m (Z_s + Z_p) / 2
  double base_pitch_m = 0;          // p_b = π m cos α
  double sun_planet_contact_ratio = 0;
  double ring_planet_contact_ratio = 0;
  // Cycle position of a pair at the pitch point (AP / p_b, mod 1) for each mesh.
  double sun_pitch_phase = 0, ring_pitch_phase = 0;
  double ring_sun_phase = 0;        // γ_rs, fraction of a mesh period
};

MeshGeometry mesh_geometry(const GearboxConfig& c);

class MeshStiffness {
 public:
  MeshStiffness() = default;
  MeshStiffness(MeshStiffnessModel model, double mean_n_m, double contact_ratio, double high_to_low,
                double transition);
  // Stiffness at cycle position `cycles` (any real; only the fractional part matters).
  [[nodiscard]] double at(double cycles) const noexcept {
    if (constant_) return mean_;
    const double u = cycles - std::floor(cycles);
    const double d = ramp(u) + ramp(u - 1.0) - ramp(u - switch_);
    return low_ + (high_ - low_) * d;
  }
  [[nodiscard]] double mean() const noexcept { return mean_; }
  [[nodiscard]] double low() const noexcept { return low_; }
  [[nodiscard]] double high() const noexcept { return high_; }

 private:
  [[nodiscard]] double ramp(double x) const noexcept {
    const double r = x * inv_width_ + 0.5;
    return r < 0 ? 0.0 : (r > 1 ? 1.0 : r);
  }
  bool constant_ = true;
  double mean_ = 0, low_ = 0, high_ = 0, switch_ = 0.5, inv_width_ = 1e9;
};

}  // namespace torsion::model
