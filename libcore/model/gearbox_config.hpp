// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameters of the virtual gearbox: the paper's single-stage planetary set with 5-DOF planet
// bearings (Xue, Howard et al. 2019, Appendix B) and the faults seeded into it (Section 3).
// All values are SI (m, kg, kg·m², N/m, N·s/m, N·m/rad, rad, s). configs/paper-gearbox.json is the
// shipped document; docs/model.md explains every value and cites the sources of those the paper
// leaves open. Defaults here equal that file, so a default-constructed GearboxConfig is the paper's
// gearbox.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "model/kinematics.hpp"

namespace torsion::model {

struct RigidBody {
  double mass_kg = 0;
  double inertia_kg_m2 = 0;
  double support_stiffness_n_m = 0;   // isotropic translational support to the housing
  double support_damping_n_s_m = 0;
};

struct TorsionalLink {
  double stiffness_n_m_rad = 0;
  double damping_n_m_s_rad = 0;
};

enum class MeshStiffnessModel { constant, trapezoidal };

struct MeshConfig {
  MeshStiffnessModel model = MeshStiffnessModel::trapezoidal;
  double sun_planet_mean_stiffness_n_m = 5e8;
  double ring_planet_mean_stiffness_n_m = 5e8;
  // Double-tooth stiffness over single-tooth stiffness (1 pair vs 2 pairs in contact).
  double double_to_single_ratio = 2.0;
  // Width of each single/double transition, as a fraction of the mesh period (0 = rectangular).
  double transition_fraction = 0.05;
  double damping_ratio = 0.03;        // viscous mesh damping, fraction of critical (per mesh)
  // Phase of the ring-planet mesh cycle relative to the sun-planet mesh cycle of the same planet,
  // as a fraction of the mesh period. Empty: computed from the tooth geometry (docs/model.md).
  std::optional<double> ring_sun_phase;
};

struct PlanetBearingConfig {
  BearingGeometry geometry;                 // n_b, D_b, D_p, α
  double bore_diameter_m = 0.05;            // Table B2 "inner race diameter" (bearing bore)
  double outside_diameter_m = 0.09;         // Table B2 "outer race diameter" (bearing OD)
  double inner_groove_curvature = 0.52;     // f_i = groove radius / D_b
  double outer_groove_curvature = 0.52;     // f_o
  double radial_clearance_m = 5e-6;         // c (eq. 1)
  double load_deflection_exponent = 1.5;    // n (eq. 6)
  // Hertz k_b (eq. 20); empty: computed from eqs 20-22 with the Brewe-Hamrock approximations.
  std::optional<double> contact_stiffness_n_m15;
  double inner_race_mass_kg = 0.25;         // Table B2 gives 0.5 kg for the bearing: split in two
  double outer_race_mass_kg = 0.25;
  double pin_stiffness_n_m = 5e8;           // k_ibs: inner race to carrier (eq. 16)
  double pin_damping_n_s_m = 2e3;           // q_ibs
  double bore_stiffness_n_m = 5e8;          // k_bp: outer race to planet bore (eqs 11, 14)
  double bore_damping_n_s_m = 2e3;          // c_bp
  double sprung_mass_kg = 0.05;             // m_br (eq. 15), radial
  double sprung_stiffness_n_m = 7.1e7;      // k_br
  double sprung_damping_n_s_m = 188.0;      // c_br
};

struct OperatingPoint {
  double input_torque_n_m = 100.0;          // T_in, constant (Section 4.2)
  double load_coefficient = 0.75;           // T_out = a |ω_out|^p  (NOTES.md: quadratic)
  double load_exponent = 2.0;
};

struct SimulationConfig {
  double output_rate_hz = 20000.0;
  double settle_s = 0.5;                    // simulated start-up before the first output sample
  double time_step_s = 0.0;                 // 0: chosen from the highest linearised mode
  double stability_safety = 0.75;           // fraction of the RK4 stability limit used when auto
  double max_time_step_s = 5e-5;
};

enum class FaultKind { inner_race, outer_race, ball };

// A localised spall (eqs 23-31). Angles are in the bearing's own frame, measured from the planet's
// radially outward direction, positive in the carrier's direction of rotation.
struct SpallConfig {
  FaultKind kind = FaultKind::inner_race;
  int planet = 1;                 // 1-based planet index
  int ball = 1;                   // 1-based ball index (ball faults)
  double depth_m = 1e-4;          // C_d; the drop is further limited by the ball's geometry
  double length_m = 1.5e-3;       // circumferential extent of the spall on its surface
  double taper = 0.5;             // Tukey window taper ratio (0 = rectangular, 1 = Hann)
  // Race faults: start of the defect (inner race: carrier frame; outer race: at t = 0, then it
  // turns with the planet). Ball faults: spin angle at t = 0. Empty: centred on the most loaded
  // ball of the solved steady state (the load zone), for ball faults 0.
  std::optional<double> angle_rad;
  // A fault that develops. t is the simulated time of the output (CarrierSample::t_s, 0 at the end
  // of the start-up transient). onset_s > 0: the bearing is healthy before onset_s (the spall is
  // not there, not even in the start-up); 0: present from the start, start-up included. From the
  // onset the depth is depth_m + growth_m_per_s·(t − onset_s), capped at the ball radius; the
  // relief the ball sees stays limited by the spall's length (eqs 28-30).
  double onset_s = 0.0;
  double growth_m_per_s = 0.0;    // the documents give it per hour ("growth_m_per_h", "growth_mm_per_h")
};

// The depth C_d of spall `s` at time t_s (uncapped; before the onset: depth_m).
[[nodiscard]] double spall_depth_at(const SpallConfig& s, double t_s) noexcept;

enum class SlipModel { none, jitter, memory };

// Rolling-element slippage (eq. 2): every ball's angle gets an extra random offset.
// jitter: the paper's (0.5 - rand)·Φ_slip, redrawn at update_hz. memory: a first-order
// (Ornstein-Uhlenbeck) process with the same standard deviation and correlation time
// correlation_time_s — the slip "with memory" the paper suggests (Section 6).
struct SlipConfig {
  SlipModel model = SlipModel::none;
  double amplitude_rad = 0.0157;  // Φ_slip: ~2 % of the ball spacing 2π/n_b
  double update_hz = 10000.0;
  double correlation_time_s = 0.01;
  std::vector<int> planets;       // 1-based; empty: every planet
  double onset_s = 0.0;           // > 0: no slip before this time (t as SpallConfig::onset_s)
};

struct FaultConfig {
  std::vector<SpallConfig> spalls;
  SlipConfig slip;
};

struct GearboxConfig {
  GearTeeth teeth;
  int planets = 3;
  std::vector<double> planet_angles_rad;    // empty: equally spaced, ψ_i = 2π(i-1)/N
  double module_m = 0.01;
  double pressure_angle_rad = 0.3490658503988659;  // 20°
  double elastic_modulus_pa = 210e9;
  double poisson_ratio = 0.3;
  RigidBody sun{2.38, 0.01, 1e5, 1e3};
  RigidBody planet{8.22, 0.138, 0.0, 0.0};  // supported by its bearing only
  RigidBody ring{22.713, 5.99, 1e10, 1e3};
  RigidBody carrier{52.0, 2.34, 1e10, 1e3};
  TorsionalLink ring_torsion{1e8, 1e3};     // k_rt, q_rt (eq. 18)
  double motor_inertia_kg_m2 = 0.02;
  double load_inertia_kg_m2 = 1.0;
  TorsionalLink input_coupling{1e5, 20.0};  // k_cp, q_cp (eq. 8)
  TorsionalLink output_coupling{1e6, 200.0};// k_cg, q_cg (eq. 17)
  MeshConfig mesh;
  PlanetBearingConfig bearing;
  OperatingPoint load;
  SimulationConfig simulation;
  FaultConfig faults;
};

// Reads a gearbox document (the configs/paper-gearbox.json shape) into `out`, reports every problem
// through the reader (type, range, unknown keys, and the physical checks of
// validate_gearbox_config with their keys) and calls r.finish().
void parse_gearbox_config(config::ObjectReader& r, GearboxConfig& out);
// The "faults" object alone: {"spalls": [...], "slip": {...}}.
void parse_fault_config(config::ObjectReader& r, FaultConfig& out);
// A spall's "angle_deg": degrees, or "load_zone" (empty: the solved load zone). Absent: unchanged.
void read_spall_angle(config::ObjectReader& r, std::optional<double>& angle_rad);

// Physical consistency: tooth counts (Z_r = Z_s + 2 Z_p, (Z_s+Z_r)/N integer for equal spacing,
// assembly condition for given angles), positive masses/inertias/stiffnesses, spalls on an existing
// planet and ball, inside the race and shorter than its circumference. `pointer` is the JSON pointer
// of the document root the problems are reported under ("" for a whole file).
void validate_gearbox_config(const GearboxConfig& c, config::Problems& problems,
                             const std::string& pointer = "");

// Loads and validates a file; throws config::ConfigError listing every problem.
GearboxConfig load_gearbox_config(const std::string& path);

// A spall of the given kind on `planet` with the defaults above.
SpallConfig default_spall(FaultKind kind, int planet = 1);

const char* to_string(FaultKind kind) noexcept;

}  // namespace torsion::model
