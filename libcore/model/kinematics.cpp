// SPDX-License-Identifier: Apache-2.0
#include "model/kinematics.hpp"

#include <cmath>

namespace torsion::model {

BearingFrequencies bearing_frequencies(const BearingGeometry& b, double f_inner_hz, double f_outer_hz) {
  const double rho = b.element_diameter_m / b.pitch_diameter_m * std::cos(b.contact_angle_rad);
  BearingFrequencies f;
  f.cage_hz = 0.5 * f_inner_hz * (1.0 - rho) + 0.5 * f_outer_hz * (1.0 + rho);  // eqs 3-4
  f.bpfo_hz = b.rolling_elements * std::abs(f_outer_hz - f.cage_hz);
  f.bpfi_hz = b.rolling_elements * std::abs(f_inner_hz - f.cage_hz);
  f.outer_rel_hz = std::abs(f_outer_hz - f_inner_hz);
  f.ball_spin_hz = b.pitch_diameter_m / (2.0 * b.element_diameter_m) * f.outer_rel_hz * (1.0 - rho * rho);
  f.bsf_hz = 2.0 * f.ball_spin_hz;
  return f;
}

BearingFrequencies fixed_axis_bearing_frequencies(const BearingGeometry& b, double shaft_hz) {
  return bearing_frequencies(b, shaft_hz, 0.0);
}

double sun_to_carrier_ratio(const GearTeeth& z) {
  return 1.0 + static_cast<double>(z.ring) / static_cast<double>(z.sun);
}

PlanetaryFrequencies planetary_frequencies(const GearTeeth& z, const BearingGeometry& b, double carrier_hz) {
  PlanetaryFrequencies p;
  p.carrier_hz = carrier_hz;
  p.sun_hz = sun_to_carrier_ratio(z) * carrier_hz;
  p.planet_rel_carrier_hz = static_cast<double>(z.ring) / static_cast<double>(z.planet) * carrier_hz;  // eq. 33
  p.planet_abs_hz = carrier_hz - p.planet_rel_carrier_hz;
  p.mesh_hz = static_cast<double>(z.ring) * carrier_hz;  // eq. 34
  // In the carrier frame the inner race (on the pin) is still and the outer race (in the planet
  // bore) turns with the planet (eqs 35-39).
  p.bearing = bearing_frequencies(b, 0.0, p.planet_rel_carrier_hz);
  return p;
}

}  // namespace torsion::model
