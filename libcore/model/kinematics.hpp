// SPDX-License-Identifier: Apache-2.0
#pragma once
// Kinematics of a single-stage planetary gear set with a fixed ring, and the characteristic
// frequencies of its planet bearings in the carrier frame (paper eqs 32-39), plus the ordinary
// fixed-axis bearing frequencies. Pure functions of geometry and speed: shared by the virtual
// gearbox (libcore/model), the fault families of the diagnostic chain (libcore/diag), and the tools.

namespace torsion::model {

struct GearTeeth {
  int sun = 21;     // Z_s
  int planet = 39;  // Z_p
  int ring = 99;    // Z_r
};

struct BearingGeometry {
  int rolling_elements = 8;          // n_b
  double element_diameter_m = 0.01;  // D_b
  double pitch_diameter_m = 0.07;    // D_p
  double contact_angle_rad = 0.0;    // α
};

// Characteristic frequencies of a rolling bearing whose races turn at f_inner and f_outer (Hz,
// signed, in whatever frame both are measured). A fault on a race is struck once per element
// passing it, so each race's defect frequency is n_b times its speed relative to the cage.
struct BearingFrequencies {
  double cage_hz = 0;        // f_cg
  double bpfo_hz = 0;        // n_b |f_o - f_cg|: defect on the outer race
  double bpfi_hz = 0;        // n_b |f_i - f_cg|: defect on the inner race
  double ball_spin_hz = 0;   // f_b: element about its own axis, relative to the cage
  double bsf_hz = 0;         // 2 f_b: a ball defect strikes both races once per spin
  double outer_rel_hz = 0;   // |f_o - f_i|: the race speed that modulates a rotating race's fault
};

// eqs 3-4 and 35-39 in general form: cage f_cg = f_i (1 - ρ)/2 + f_o (1 + ρ)/2, ρ = (D_b/D_p) cos α;
// ball spin f_b = (D_p / (2 D_b)) |f_o - f_i| (1 - ρ²).
BearingFrequencies bearing_frequencies(const BearingGeometry& b, double f_inner_hz, double f_outer_hz);

// Ordinary fixed-axis bearing: inner race turning at shaft_hz, outer race still.
BearingFrequencies fixed_axis_bearing_frequencies(const BearingGeometry& b, double shaft_hz);

// Everything a planet bearing shows in the carrier frame when the carrier turns at f_c.
struct PlanetaryFrequencies {
  double carrier_hz = 0;          // f_c (eq. 32)
  double sun_hz = 0;              // absolute sun speed (1 + Z_r/Z_s) f_c
  double planet_rel_carrier_hz = 0;  // f_o^c = (Z_r/Z_p) f_c: planet (and outer race) relative to carrier (eq. 33)
  double planet_abs_hz = 0;       // absolute planet speed f_c - f_o^c (negative: spins against the carrier)
  double mesh_hz = 0;             // Z_r f_c: sun-planet and ring-planet mesh frequency (eq. 34)
  BearingFrequencies bearing;     // in the carrier frame: inner race fixed, outer race at f_o^c (eqs 35-39)
};

PlanetaryFrequencies planetary_frequencies(const GearTeeth& z, const BearingGeometry& b, double carrier_hz);

// Speed ratio sun : carrier for a fixed ring, 1 + Z_r/Z_s (eq. 32 rearranged).
double sun_to_carrier_ratio(const GearTeeth& z);

}  // namespace torsion::model
