// SPDX-License-Identifier: Apache-2.0
#include "model/mesh.hpp"

#include <cmath>
#include <numbers>

namespace torsion::model {

namespace {
double frac(double x) { return x - std::floor(x); }
}  // namespace

MeshGeometry mesh_geometry(const GearboxConfig& c) {
  const double m = c.module_m;
  const double a = c.pressure_angle_rad;
  const double rs = m * c.teeth.sun / 2, rp = m * c.teeth.planet / 2, rr = m * c.teeth.ring / 2;
  MeshGeometry g;
  // Base radii from the module (Table B1's 197/366/930 mm are these values rounded): keeping
  // r_b ∝ Z exactly makes the rigid-body rolling motion strain-free (docs/model.md).
  g.sun_base_radius_m = rs * std::cos(a);
  g.planet_base_radius_m = rp * std::cos(a);
  g.ring_base_radius_m = rr * std::cos(a);
  g.carrier_radius_m = rs + rp;
  g.base_pitch_m = std::numbers::pi * m * std::cos(a);
  // Standard full-depth teeth: addendum = m (external tips at r + m, ring tips at r - m).
  const double ras = rs + m, rap = rp + m, rar = rr - m;
  const double sqs = std::sqrt(ras * ras - g.sun_base_radius_m * g.sun_base_radius_m);
  const double sqp = std::sqrt(rap * rap - g.planet_base_radius_m * g.planet_base_radius_m);
  const double sqr = std::sqrt(rar * rar - g.ring_base_radius_m * g.ring_base_radius_m);
  g.sun_planet_contact_ratio = (sqs + sqp - (rs + rp) * std::sin(a)) / g.base_pitch_m;
  g.ring_planet_contact_ratio = (sqp - sqr + (rr - rp) * std::sin(a)) / g.base_pitch_m;
  // Sun drives the planet: contact starts at the planet tip. In the carrier frame the planet drives
  // the ring: contact starts at the ring tip. AP = distance from the start of contact to the pitch point.
  const double ap_s = sqp - g.planet_base_radius_m * std::tan(a);
  const double ap_r = g.ring_base_radius_m * std::tan(a) - sqr;
  g.sun_pitch_phase = frac(ap_s / g.base_pitch_m);
  g.ring_pitch_phase = frac(ap_r / g.base_pitch_m);
  // Both meshes load the planet flank facing against the carrier's rotation; the ring mesh sits half
  // a planet revolution from the sun mesh and the contacted flank is half a tooth thickness away
  // on the other side of the tooth: γ_rs = 1/2 - Z_p/2 + (AP_r - AP_s)/p_b (mod 1).
  g.ring_sun_phase = c.mesh.ring_sun_phase
                         ? *c.mesh.ring_sun_phase
                         : frac(0.5 - 0.5 * c.teeth.planet + g.ring_pitch_phase - g.sun_pitch_phase);
  return g;
}

MeshStiffness::MeshStiffness(MeshStiffnessModel model, double mean_n_m, double contact_ratio,
                             double high_to_low, double transition)
    : constant_(model == MeshStiffnessModel::constant), mean_(mean_n_m) {
  const double n_low = std::floor(contact_ratio);
  switch_ = contact_ratio - n_low;  // fraction of the period with one more pair in contact
  low_ = mean_n_m / (1.0 + (high_to_low - 1.0) * switch_);
  high_ = high_to_low * low_;
  inv_width_ = transition > 1e-9 ? 1.0 / transition : 1e9;
  if (switch_ < 1e-9) constant_ = true;  // integer contact ratio: the pair count never changes
}

}  // namespace torsion::model
