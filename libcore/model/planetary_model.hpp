// SPDX-License-Identifier: Apache-2.0
#pragma once
// The equations of motion of the virtual gearbox (paper eqs 1-19, 23-31) as a first-order system
// y' = f(y), written down in docs/model.md. Internal to libcore/model: the public face is
// GearboxSimulator.
//
// Generalised coordinates q (n = 11 + 8N for N planets, 35 for the paper's three):
//   rotations  ξ_m, ξ_s (motor, sun: θ - G_s θ_c), θ_c (carrier, absolute), ξ_out (θ_out - θ_c),
//              θ_r (ring, absolute, held by k_rt), ξ_p,i (planet i: θ_p - G_p θ_c),
//   translations in the frame turning with the carrier: sun, ring, carrier (x, y); per planet:
//              planet (x, y), inner race (x, y), outer race (x, y), sprung mass u (radial).
// with G_s = 1 + Z_r/Z_s and G_p = 1 - Z_r/Z_p, so every ξ stays bounded at steady rotation.
// y = [q, q', W] where W is the work done by the input torque minus the work taken by the load.
// Everything depends on the state only (cage and spalls follow the planet angle), so the model is
// autonomous apart from the slip offsets, which the integrator changes between steps.

#include <cmath>
#include <cstddef>
#include <vector>

#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"
#include "model/hertz.hpp"
#include "model/mesh.hpp"

namespace torsion::model {

class PlanetaryModel {
 public:
  explicit PlanetaryModel(const GearboxConfig& c);

  [[nodiscard]] int planets() const noexcept { return np_; }
  [[nodiscard]] int balls() const noexcept { return nb_; }
  [[nodiscard]] std::size_t dof() const noexcept { return n_; }
  [[nodiscard]] std::size_t state_size() const noexcept { return 2 * n_ + 1; }

  // Coordinate indices into q.
  static constexpr std::size_t kXiMotor = 0, kXiSun = 1, kThetaCarrier = 2, kXiLoad = 3, kThetaRing = 4;
  [[nodiscard]] std::size_t xi_planet(int i) const noexcept { return 5 + static_cast<std::size_t>(i); }
  [[nodiscard]] std::size_t sun_xy() const noexcept { return tr0_; }
  [[nodiscard]] std::size_t ring_xy() const noexcept { return tr0_ + 2; }
  [[nodiscard]] std::size_t carrier_xy() const noexcept { return tr0_ + 4; }
  [[nodiscard]] std::size_t planet_xy(int i) const noexcept { return tr0_ + 6 + 7 * static_cast<std::size_t>(i); }
  [[nodiscard]] std::size_t inner_xy(int i) const noexcept { return planet_xy(i) + 2; }
  [[nodiscard]] std::size_t outer_xy(int i) const noexcept { return planet_xy(i) + 4; }
  [[nodiscard]] std::size_t sprung_u(int i) const noexcept { return planet_xy(i) + 6; }

  // f = dy/dt. No allocation, no exceptions.
  void rhs(const double* y, double* f) noexcept;

  // Mesh stiffness at its mean (the static solve and the linearised modes use this).
  void set_mean_mesh_stiffness(bool on) noexcept { mean_mesh_ = on; }
  // Extra angle of every ball (slippage), per planet, nb_ values each. Set between steps.
  [[nodiscard]] double* ball_offsets(int planet) noexcept { return &ball_off_[static_cast<std::size_t>(planet * nb_)]; }
  void refresh_ball_offsets(int planet) noexcept;

  // Spalls with every angle resolved (0-based planet/ball).
  struct Spall {
    FaultKind kind = FaultKind::inner_race;
    int planet = 0;
    int ball = 0;
    double start_rad = 0;     // race faults: window start; ball faults: spin angle at φ_rel = 0
    double width_rad = 0;     // window width in the ball-angle (race) or spin-angle (ball) sense
    double drop_m = 0;        // race faults: maximum relief
    double outer_drop_m = 0;  // ball faults: relief against the outer race (eqs 27-28)
    double inner_drop_m = 0;  // ball faults: relief against the inner race (eqs 29-30)
    double taper = 0.5;
    // What the geometry of a spall of this length allows, whatever its depth (eqs 28-30): race
    // faults: the largest relief; ball faults: the flat's own drop, and the race terms of eqs 27, 29.
    double limit_m = 0;
    double outer_race_m = 0;
    double inner_race_m = 0;
    double depth_m = 0;       // C_d the reliefs were computed from (apply_depth)
    bool active = true;       // an inactive spall is not there (a scheduled fault before its onset)
  };
  void set_spalls(std::vector<Spall> spalls);
  // Resolves a configured spall against a solved state y (load zone for default angles), at the
  // configured depth, active.
  [[nodiscard]] Spall resolve(const SpallConfig& s, const double* y) const;
  // A spall's reliefs for depth C_d = depth_m (each limited by the geometry, as in resolve()).
  static void apply_depth(Spall& s, double depth_m) noexcept;
  // Switches spall `index` (of set_spalls) on or off and sets its depth; between steps, no
  // allocation. A planet without an active spall costs what a healthy one does.
  void set_spall_state(std::size_t index, bool active, double depth_m) noexcept;
  // The drive's torque T_in (eq. 8's input torque) from now on: a step of its setpoint.
  void set_input_torque(double torque_n_m) noexcept { c_.load.input_torque_n_m = torque_n_m; }
  [[nodiscard]] const std::vector<Spall>& spalls() const noexcept { return all_spalls_; }  // as set, by index

  [[nodiscard]] double energy(const double* y) const noexcept;
  [[nodiscard]] LoadZone load_zone(const double* y, int planet) const noexcept;

  // Kinematic gains and geometry.
  [[nodiscard]] double sun_ratio() const noexcept { return g_s_; }     // G_s
  [[nodiscard]] double planet_ratio() const noexcept { return g_p_; }  // G_p
  [[nodiscard]] const MeshGeometry& mesh() const noexcept { return geo_; }
  [[nodiscard]] const BallContactStiffness& contact() const noexcept { return contact_; }
  [[nodiscard]] double planet_angle(int i) const noexcept { return psi_[static_cast<std::size_t>(i)]; }
  [[nodiscard]] double load_torque(double omega) const noexcept;
  [[nodiscard]] const GearboxConfig& config() const noexcept { return c_; }

  // Ball contact force for deflection delta (>0): k_b δ^n; n = 1.5 takes a fast path.
  [[nodiscard]] double contact_force(double delta) const noexcept {
    return exponent_ == 1.5 ? kb_ * delta * std::sqrt(delta) : kb_ * std::pow(delta, exponent_);
  }

 private:
  void cage_sincos(std::size_t planet, double angle, double& c, double& s) noexcept;
  [[nodiscard]] double spall_relief(const Spall& s, double ball_angle_local, double phi_rel) const noexcept;
  [[nodiscard]] double relative_planet_angle(const double* q, int i) const noexcept {
    return q[xi_planet(i)] - zr_over_zp_ * q[kThetaCarrier];
  }

  GearboxConfig c_;
  int np_ = 0, nb_ = 0;
  std::size_t n_ = 0, tr0_ = 0;
  double g_s_ = 0, g_p_ = 0, zr_over_zp_ = 0, zs_ = 0, zr_ = 0;
  MeshGeometry geo_;
  BallContactStiffness contact_;
  double kb_ = 0, clearance_ = 0, exponent_ = 1.5;
  double cage_ratio_ = 0;  // κ: cage turns κ times the outer race, in the carrier frame (eq. 35)
  double spin_ratio_ = 0;  // ball spin / outer race, in the carrier frame (eq. 36)
  double c_sp_ = 0, c_rp_ = 0;
  MeshStiffness k_sp_, k_rp_;
  bool mean_mesh_ = false;
  std::vector<double> psi_, cos_psi_, sin_psi_;
  std::vector<double> nsp_x_, nsp_y_, nrp_x_, nrp_y_;  // lines of action per planet (force on the planet)
  std::vector<double> ball_off_, ball_ang_, ball_cos_, ball_sin_, ball_base_cos_, ball_base_sin_;  // nb per planet
  void collect_active_spalls() noexcept;

  std::vector<Spall> all_spalls_;  // as set_spalls() gave them, active or not
  std::vector<Spall> spalls_;      // the active ones, in that order: what rhs() sees
  std::vector<int> faulty_;        // per planet: number of active spalls on it
  // Scratch, sized once.
  std::vector<double> fx_, fy_;  // per 2-D body force accumulators
  std::vector<double> tau_p_;
  struct CageCache {
    double angle = 0, cos = 1, sin = 0;
  };
  std::vector<CageCache> cage_cache_;
};

}  // namespace torsion::model
