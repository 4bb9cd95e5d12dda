// SPDX-License-Identifier: Apache-2.0
#include "model/planetary_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace torsion::model {

namespace {
constexpr double kTwoPi = 2 * std::numbers::pi;

double wrap_2pi(double a) noexcept { return a - kTwoPi * std::floor(a / kTwoPi); }

// Tukey window on x in [0, 1] (Liu's spall profile, ref. [38]); 0 outside.
double tukey(double x, double taper) noexcept {
  if (x <= 0 || x >= 1) return 0;
  if (taper <= 0) return 1;
  const double h = taper / 2;
  if (x < h) return 0.5 * (1 - std::cos(std::numbers::pi * x / h));
  if (x > 1 - h) return 0.5 * (1 - std::cos(std::numbers::pi * (1 - x) / h));
  return 1;
}

// Drop of a ball of radius rb over a chord of half-length x on a race of signed radius r
// (convex inner race: r > 0 adds; concave outer race: r < 0 subtracts) — eqs 28 and 30.
double chord_drop(double rb, double x) { return rb - std::sqrt(std::max(rb * rb - x * x, 0.0)); }
double race_drop(double r, double x) { return r - std::sqrt(std::max(r * r - x * x, 0.0)); }
}  // namespace

PlanetaryModel::PlanetaryModel(const GearboxConfig& c) : c_(c) {
  np_ = c.planets;
  nb_ = c.bearing.geometry.rolling_elements;
  n_ = static_cast<std::size_t>(11 + 8 * np_);
  tr0_ = static_cast<std::size_t>(5 + np_);
  zs_ = c.teeth.sun;
  zr_ = c.teeth.ring;
  g_s_ = 1.0 + zr_ / zs_;
  zr_over_zp_ = zr_ / c.teeth.planet;
  g_p_ = 1.0 - zr_over_zp_;
  geo_ = mesh_geometry(c);
  contact_ = ball_contact_stiffness(c.bearing.geometry, c.bearing.inner_groove_curvature,
                                    c.bearing.outer_groove_curvature, c.elastic_modulus_pa, c.poisson_ratio);
  kb_ = c.bearing.contact_stiffness_n_m15 ? *c.bearing.contact_stiffness_n_m15 : contact_.combined_n_m15;
  clearance_ = c.bearing.radial_clearance_m;
  exponent_ = c.bearing.load_deflection_exponent;
  const auto& g = c.bearing.geometry;
  const double rho = g.element_diameter_m / g.pitch_diameter_m * std::cos(g.contact_angle_rad);
  cage_ratio_ = 0.5 * (1 + rho);                                                     // eq. 35
  spin_ratio_ = g.pitch_diameter_m / (2 * g.element_diameter_m) * (1 - rho * rho);   // eq. 36

  // Mesh damping from a damping ratio on the torsional equivalent mass of each pair.
  const double ms = c.sun.inertia_kg_m2 / (geo_.sun_base_radius_m * geo_.sun_base_radius_m);
  const double mp = c.planet.inertia_kg_m2 / (geo_.planet_base_radius_m * geo_.planet_base_radius_m);
  const double mr = c.ring.inertia_kg_m2 / (geo_.ring_base_radius_m * geo_.ring_base_radius_m);
  c_sp_ = 2 * c.mesh.damping_ratio * std::sqrt(c.mesh.sun_planet_mean_stiffness_n_m * ms * mp / (ms + mp));
  c_rp_ = 2 * c.mesh.damping_ratio * std::sqrt(c.mesh.ring_planet_mean_stiffness_n_m * mr * mp / (mr + mp));
  k_sp_ = MeshStiffness(c.mesh.model, c.mesh.sun_planet_mean_stiffness_n_m, geo_.sun_planet_contact_ratio,
                        c.mesh.double_to_single_ratio, c.mesh.transition_fraction);
  k_rp_ = MeshStiffness(c.mesh.model, c.mesh.ring_planet_mean_stiffness_n_m, geo_.ring_planet_contact_ratio,
                        c.mesh.double_to_single_ratio, c.mesh.transition_fraction);

  for (int i = 0; i < np_; ++i) {
    const double a = c.planet_angles_rad.empty() ? kTwoPi * i / np_ : c.planet_angles_rad[static_cast<std::size_t>(i)];
    psi_.push_back(a);
    cos_psi_.push_back(std::cos(a));
    sin_psi_.push_back(std::sin(a));
    // Sun on planet: cos α t + sin α e (drives it forward, pushes it outward); ring on planet:
    // cos α t - sin α e; e radial, t tangential (docs/model.md).
    const double ca = std::cos(c.pressure_angle_rad), sa = std::sin(c.pressure_angle_rad);
    nsp_x_.push_back(-ca * std::sin(a) + sa * std::cos(a));
    nsp_y_.push_back(ca * std::cos(a) + sa * std::sin(a));
    nrp_x_.push_back(-ca * std::sin(a) - sa * std::cos(a));
    nrp_y_.push_back(ca * std::cos(a) - sa * std::sin(a));
  }
  const auto nballs = static_cast<std::size_t>(np_ * nb_);
  ball_off_.assign(nballs, 0.0);
  ball_cos_.assign(nballs, 1.0);
  ball_sin_.assign(nballs, 0.0);
  ball_ang_.assign(nballs, 0.0);
  for (int j = 0; j < nb_; ++j) {
    ball_base_cos_.push_back(std::cos(kTwoPi * j / nb_));
    ball_base_sin_.push_back(std::sin(kTwoPi * j / nb_));
  }
  for (int i = 0; i < np_; ++i) refresh_ball_offsets(i);
  faulty_.assign(static_cast<std::size_t>(np_), 0);
  fx_.assign(static_cast<std::size_t>(3 + 3 * np_), 0.0);
  fy_.assign(fx_.size(), 0.0);
  tau_p_.assign(static_cast<std::size_t>(np_), 0.0);
  cage_cache_.assign(static_cast<std::size_t>(np_), CageCache{});
}

void PlanetaryModel::refresh_ball_offsets(int planet) noexcept {
  // Slip offsets are small (~1e-2 rad): rotate the ball's nominal (cos, sin) by a Taylor series;
  // this runs at the slip update rate for every ball, so libm calls would show in the profile.
  for (int j = 0; j < nb_; ++j) {
    const auto k = static_cast<std::size_t>(planet * nb_ + j);
    const double base = kTwoPi * j / nb_;
    const double d = ball_off_[k];
    ball_ang_[k] = base + d;
    if (std::abs(d) < 0.02) {
      const double d2 = d * d;
      const double cd = 1 - d2 * (0.5 - d2 * (1.0 / 24 - d2 / 720));
      const double sd = d * (1 - d2 * (1.0 / 6 - d2 * (1.0 / 120 - d2 / 5040)));
      const double cb = ball_base_cos_[static_cast<std::size_t>(j)], sb = ball_base_sin_[static_cast<std::size_t>(j)];
      ball_cos_[k] = cb * cd - sb * sd;
      ball_sin_[k] = sb * cd + cb * sd;
    } else {
      ball_cos_[k] = std::cos(base + d);
      ball_sin_[k] = std::sin(base + d);
    }
  }
}

void PlanetaryModel::cage_sincos(std::size_t planet, double angle, double& c, double& s) noexcept {
  // The cage turns ~1e-3 rad per step: rotate a cached (cos, sin) by the small difference with a
  // 7th-order Taylor series (error < 1e-16 for |d| < 0.02) instead of a libm call per evaluation.
  CageCache& k = cage_cache_[planet];
  const double d = angle - k.angle;
  if (!(std::abs(d) < 0.02)) {
    k.angle = angle;
    k.cos = std::cos(angle);
    k.sin = std::sin(angle);
    c = k.cos;
    s = k.sin;
    return;
  }
  const double d2 = d * d;
  const double cd = 1 - d2 * (0.5 - d2 * (1.0 / 24 - d2 / 720));
  const double sd = d * (1 - d2 * (1.0 / 6 - d2 * (1.0 / 120 - d2 / 5040)));
  c = k.cos * cd - k.sin * sd;
  s = k.sin * cd + k.cos * sd;
}

void PlanetaryModel::set_spalls(std::vector<Spall> spalls) {
  all_spalls_ = std::move(spalls);
  spalls_.clear();
  spalls_.reserve(all_spalls_.size());  // collect_active_spalls() then never allocates
  collect_active_spalls();
}

void PlanetaryModel::collect_active_spalls() noexcept {
  spalls_.clear();
  std::fill(faulty_.begin(), faulty_.end(), 0);
  for (const auto& s : all_spalls_) {
    if (!s.active) continue;
    spalls_.push_back(s);  // within the reserved capacity
    faulty_[static_cast<std::size_t>(s.planet)]++;
  }
}

void PlanetaryModel::apply_depth(Spall& s, double depth_m) noexcept {
  s.depth_m = depth_m;
  switch (s.kind) {
    case FaultKind::inner_race:
    case FaultKind::outer_race:
      s.drop_m = std::min(depth_m, s.limit_m);
      break;
    case FaultKind::ball: {
      const double flat = std::min(depth_m, s.limit_m);
      s.outer_drop_m = std::max(flat - s.outer_race_m, 0.0);  // eq. 27
      s.inner_drop_m = flat + s.inner_race_m;                  // eq. 29
      break;
    }
  }
}

void PlanetaryModel::set_spall_state(std::size_t index, bool active, double depth_m) noexcept {
  Spall& s = all_spalls_[index];
  apply_depth(s, depth_m);
  s.active = active;
  collect_active_spalls();
}

double PlanetaryModel::load_torque(double omega) const noexcept {
  const double a = std::abs(omega);
  const double p = c_.load.load_exponent;
  const double mag = p == 2.0 ? a * a : std::pow(a, p);
  return std::copysign(c_.load.load_coefficient * mag, omega);
}

double PlanetaryModel::spall_relief(const Spall& s, double local, double phi_rel) const noexcept {
  switch (s.kind) {
    case FaultKind::inner_race:  // fixed in the carrier frame (eq. 24)
      return s.drop_m * tukey(wrap_2pi(local - s.start_rad) / s.width_rad, s.taper);
    case FaultKind::outer_race:  // turns with the outer race: Φ_d = φ_rel + Φ_d0
      return s.drop_m * tukey(wrap_2pi(local - s.start_rad - phi_rel) / s.width_rad, s.taper);
    case FaultKind::ball: {      // eqs 25-31: outer race at spin 0, inner race at spin π
      const double spin = wrap_2pi(s.start_rad - spin_ratio_ * phi_rel);
      if (spin < std::numbers::pi) return s.outer_drop_m * tukey(spin / s.width_rad, s.taper);
      return s.inner_drop_m * tukey((spin - std::numbers::pi) / s.width_rad, s.taper);
    }
  }
  return 0;
}

PlanetaryModel::Spall PlanetaryModel::resolve(const SpallConfig& s, const double* y) const {
  const auto& g = c_.bearing.geometry;
  const double rb = g.element_diameter_m / 2;
  const double ri = (g.pitch_diameter_m - g.element_diameter_m) / 2;
  const double ro = (g.pitch_diameter_m + g.element_diameter_m) / 2;
  const double x = s.length_m / 2;
  Spall r;
  r.kind = s.kind;
  r.planet = s.planet - 1;
  r.ball = s.ball - 1;
  r.taper = s.taper;
  const LoadZone zone = load_zone(y, r.planet);
  switch (s.kind) {
    case FaultKind::inner_race:
      r.width_rad = s.length_m / ri;
      r.limit_m = chord_drop(rb, x) + race_drop(ri, x);
      r.start_rad = s.angle_rad ? *s.angle_rad : zone.angle_rad - r.width_rad / 2;
      break;
    case FaultKind::outer_race:
      r.width_rad = s.length_m / ro;
      r.limit_m = chord_drop(rb, x) - race_drop(ro, x);
      // Positions are relative to the outer race, which has turned by φ_rel at the solved state.
      r.start_rad = (s.angle_rad ? *s.angle_rad : zone.angle_rad - r.width_rad / 2) -
                    relative_planet_angle(y, r.planet);
      break;
    case FaultKind::ball:
      // A flat of chord 2x on the ball (eq. 28); the window is the spin angle it spans.
      r.width_rad = s.length_m / rb;
      r.limit_m = chord_drop(rb, x);
      r.outer_race_m = race_drop(ro, x);
      r.inner_race_m = race_drop(ri, x);
      r.start_rad = (s.angle_rad ? *s.angle_rad : 0.0) + spin_ratio_ * relative_planet_angle(y, r.planet);
      break;
  }
  apply_depth(r, s.depth_m);
  return r;
}

void PlanetaryModel::rhs(const double* y, double* f) noexcept {
  const std::size_t n = n_;
  const double* q = y;
  const double* v = y + n;
  double* acc = f + n;
  for (std::size_t k = 0; k < n; ++k) f[k] = v[k];

  const double om = v[kThetaCarrier];
  const double theta_c = q[kThetaCarrier];
  std::fill(fx_.begin(), fx_.end(), 0.0);
  std::fill(fy_.begin(), fy_.end(), 0.0);
  double* fx = fx_.data();
  double* fy = fy_.data();

  // Torsional couplings, ring torsion and load (eqs 8, 17-19), absolute-angle torques.
  const double t_in = c_.load.input_torque_n_m;
  const double t_s = c_.input_coupling.stiffness_n_m_rad * (q[kXiMotor] - q[kXiSun]) +
                     c_.input_coupling.damping_n_m_s_rad * (v[kXiMotor] - v[kXiSun]);
  const double t_c = -c_.output_coupling.stiffness_n_m_rad * q[kXiLoad] -
                     c_.output_coupling.damping_n_m_s_rad * v[kXiLoad];
  const double omega_out = v[kXiLoad] + om;
  const double omega_m = v[kXiMotor] + g_s_ * om;
  const double t_load = load_torque(omega_out);
  double tau_m = t_in - t_s;
  double tau_s = t_s;
  double tau_c = -t_c;
  const double tau_out = t_c - t_load;
  double tau_r = -c_.ring_torsion.stiffness_n_m_rad * q[kThetaRing] - c_.ring_torsion.damping_n_m_s_rad * v[kThetaRing];

  // Supports of sun, ring, carrier (isotropic, to the housing).
  const std::size_t is = sun_xy(), ir = ring_xy(), ic = carrier_xy();
  fx[0] = -c_.sun.support_stiffness_n_m * q[is] - c_.sun.support_damping_n_s_m * v[is];
  fy[0] = -c_.sun.support_stiffness_n_m * q[is + 1] - c_.sun.support_damping_n_s_m * v[is + 1];
  fx[1] = -c_.ring.support_stiffness_n_m * q[ir] - c_.ring.support_damping_n_s_m * v[ir];
  fy[1] = -c_.ring.support_stiffness_n_m * q[ir + 1] - c_.ring.support_damping_n_s_m * v[ir + 1];
  fx[2] = -c_.carrier.support_stiffness_n_m * q[ic] - c_.carrier.support_damping_n_s_m * v[ic];
  fy[2] = -c_.carrier.support_stiffness_n_m * q[ic + 1] - c_.carrier.support_damping_n_s_m * v[ic + 1];

  const double rbs = geo_.sun_base_radius_m, rbp = geo_.planet_base_radius_m, rbr = geo_.ring_base_radius_m;
  const double sun_cycles0 = (zs_ * q[kXiSun] + zr_ * theta_c) / kTwoPi;  // Z_s (θ_s - θ_c) / 2π
  const double ring_cycles0 = zr_ * (theta_c - q[kThetaRing]) / kTwoPi;
  double sprung_inertia = 0, sprung_coriolis = 0;
  const auto& b = c_.bearing;

  for (int i = 0; i < np_; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double ce = cos_psi_[ui], se = sin_psi_[ui];
    const std::size_t ip = planet_xy(i), ii = inner_xy(i), io = outer_xy(i), iu = sprung_u(i);
    const std::size_t bp = 3 + 3 * ui, bi = bp + 1, bo = bp + 2;
    double tau_p = 0;
    const double nspx = nsp_x_[ui], nspy = nsp_y_[ui], nrpx = nrp_x_[ui], nrpy = nrp_y_[ui];
    const double xi_p = q[xi_planet(i)], w_p = v[xi_planet(i)];

    // Sun-planet mesh (eq. 10).
    {
      const double d = rbs * q[kXiSun] + rbp * xi_p + (q[is] - q[ip]) * nspx + (q[is + 1] - q[ip + 1]) * nspy;
      const double dd = rbs * v[kXiSun] + rbp * w_p + (v[is] - v[ip]) * nspx + (v[is + 1] - v[ip + 1]) * nspy;
      const double k = mean_mesh_ ? k_sp_.mean() : k_sp_.at(sun_cycles0 - zs_ * psi_[ui] / kTwoPi);
      const double fm = k * d + c_sp_ * dd;
      tau_s -= fm * rbs;
      tau_p -= fm * rbp;
      tau_c += fm * (rbs + rbp);
      fx[0] -= fm * nspx;
      fy[0] -= fm * nspy;
      fx[bp] += fm * nspx;
      fy[bp] += fm * nspy;
    }
    // Ring-planet mesh (eq. 12).
    {
      const double d = rbr * q[kThetaRing] - rbp * xi_p + (q[ir] - q[ip]) * nrpx + (q[ir + 1] - q[ip + 1]) * nrpy;
      const double dd = rbr * v[kThetaRing] - rbp * w_p + (v[ir] - v[ip]) * nrpx + (v[ir + 1] - v[ip + 1]) * nrpy;
      const double k = mean_mesh_ ? k_rp_.mean()
                                  : k_rp_.at(ring_cycles0 + zr_ * psi_[ui] / kTwoPi + geo_.ring_sun_phase);
      const double fm = k * d + c_rp_ * dd;
      tau_r -= fm * rbr;
      tau_p += fm * rbp;
      tau_c += fm * (rbr - rbp);
      fx[1] -= fm * nrpx;
      fy[1] -= fm * nrpy;
      fx[bp] += fm * nrpx;
      fy[bp] += fm * nrpy;
    }
    // Pin: inner race to carrier (eq. 16).
    {
      const double px = b.pin_stiffness_n_m * (q[ii] - q[ic]) + b.pin_damping_n_s_m * (v[ii] - v[ic]);
      const double py = b.pin_stiffness_n_m * (q[ii + 1] - q[ic + 1]) + b.pin_damping_n_s_m * (v[ii + 1] - v[ic + 1]);
      fx[bi] -= px;
      fy[bi] -= py;
      fx[2] += px;
      fy[2] += py;
    }
    // Bore: outer race to planet (eqs 11, 14).
    {
      const double px = b.bore_stiffness_n_m * (q[io] - q[ip]) + b.bore_damping_n_s_m * (v[io] - v[ip]);
      const double py = b.bore_stiffness_n_m * (q[io + 1] - q[ip + 1]) + b.bore_damping_n_s_m * (v[io + 1] - v[ip + 1]);
      fx[bo] -= px;
      fy[bo] -= py;
      fx[bp] += px;
      fy[bp] += py;
    }
    // Sprung mass on the outer race, radial (eqs 14-15).
    {
      const double rel = q[iu] - (q[io] * ce + q[io + 1] * se);
      const double rel_v = v[iu] - (v[io] * ce + v[io + 1] * se);
      const double fs = b.sprung_stiffness_n_m * rel + b.sprung_damping_n_s_m * rel_v;
      fx[bo] += fs * ce;
      fy[bo] += fs * se;
      const double r = geo_.carrier_radius_m + q[iu];
      acc[iu] = -fs / b.sprung_mass_kg + om * om * r;
      sprung_inertia += b.sprung_mass_kg * r * r;
      sprung_coriolis += 2 * b.sprung_mass_kg * r * v[iu] * om;
    }
    // Balls (eqs 1-7, 23-31). The cage follows the outer race: Φ_cage = ψ + κ φ_rel.
    {
      const double phi_rel = xi_p - zr_over_zp_ * theta_c;
      const double cage = psi_[ui] + cage_ratio_ * phi_rel;
      double cc = 0, sc = 0;
      cage_sincos(ui, cage, cc, sc);
      const double dx = q[ii] - q[io], dy = q[ii + 1] - q[io + 1];
      double sx = 0, sy = 0, dvdphi = 0;
      const double* bc = &ball_cos_[ui * static_cast<std::size_t>(nb_)];
      const double* bs = &ball_sin_[ui * static_cast<std::size_t>(nb_)];
      const bool faulty = faulty_[ui] != 0;
      for (int j = 0; j < nb_; ++j) {
        const double cj = cc * bc[j] - sc * bs[j];
        const double sj = sc * bc[j] + cc * bs[j];
        double delta = dx * cj + dy * sj - clearance_;
        if (faulty) {
          const double local = cage_ratio_ * phi_rel + ball_ang_[ui * static_cast<std::size_t>(nb_) + static_cast<std::size_t>(j)];
          for (const auto& sp : spalls_) {
            if (sp.planet != i || (sp.kind == FaultKind::ball && sp.ball != j)) continue;
            delta -= spall_relief(sp, local, phi_rel);
          }
        }
        if (delta > 0) {
          const double fb = contact_force(delta);
          sx += fb * cj;
          sy += fb * sj;
          dvdphi += fb * (dy * cj - dx * sj);
        }
      }
      fx[bi] -= sx;
      fy[bi] -= sy;
      fx[bo] += sx;
      fy[bo] += sy;
      // The contact energy depends on φ_rel through the cage angle: its torque on planet and carrier.
      const double tq = -dvdphi * cage_ratio_;
      tau_p += tq;
      tau_c -= tq;
    }
    tau_p_[ui] = tau_p;
  }

  // Carrier (eq. 17 in the form that conserves energy, docs/model.md): its own torque minus the
  // moment of every force acting on the bodies that ride in its frame.
  double moment = 0;
  moment += q[is] * fy[0] - q[is + 1] * fx[0];
  moment += q[ir] * fy[1] - q[ir + 1] * fx[1];
  moment += q[ic] * fy[2] - q[ic + 1] * fx[2];
  const double rc = geo_.carrier_radius_m;
  for (int i = 0; i < np_; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double x0 = rc * cos_psi_[ui], y0 = rc * sin_psi_[ui];
    const std::size_t bp = 3 + 3 * ui;
    const std::size_t pos[3] = {planet_xy(i), inner_xy(i), outer_xy(i)};
    for (std::size_t k = 0; k < 3; ++k) {
      moment += (x0 + q[pos[k]]) * fy[bp + k] - (y0 + q[pos[k] + 1]) * fx[bp + k];
    }
  }
  const double om_dot = (tau_c - moment - sprung_coriolis) / (c_.carrier.inertia_kg_m2 + sprung_inertia);
  acc[kThetaCarrier] = om_dot;
  acc[kXiMotor] = tau_m / c_.motor_inertia_kg_m2 - g_s_ * om_dot;
  acc[kXiSun] = tau_s / c_.sun.inertia_kg_m2 - g_s_ * om_dot;
  acc[kXiLoad] = tau_out / c_.load_inertia_kg_m2 - om_dot;
  acc[kThetaRing] = tau_r / c_.ring.inertia_kg_m2;
  for (int i = 0; i < np_; ++i) {
    acc[xi_planet(i)] = tau_p_[static_cast<std::size_t>(i)] / c_.planet.inertia_kg_m2 - g_p_ * om_dot;
  }

  // Translations in the rotating frame: q'' = Q/m + Ω² r - Ω' J r - 2 Ω J q'  (J = 90° turn).
  const double om2 = om * om;
  auto translate = [&](std::size_t k, std::size_t body, double mass, double x0, double y0) {
    const double X = x0 + q[k], Y = y0 + q[k + 1];
    acc[k] = fx[body] / mass + om2 * X + om_dot * Y + 2 * om * v[k + 1];
    acc[k + 1] = fy[body] / mass + om2 * Y - om_dot * X - 2 * om * v[k];
  };
  translate(is, 0, c_.sun.mass_kg, 0, 0);
  translate(ir, 1, c_.ring.mass_kg, 0, 0);
  translate(ic, 2, c_.carrier.mass_kg, 0, 0);
  for (int i = 0; i < np_; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double x0 = rc * cos_psi_[ui], y0 = rc * sin_psi_[ui];
    translate(planet_xy(i), 3 + 3 * ui, c_.planet.mass_kg, x0, y0);
    translate(inner_xy(i), 4 + 3 * ui, b.inner_race_mass_kg, x0, y0);
    translate(outer_xy(i), 5 + 3 * ui, b.outer_race_mass_kg, x0, y0);
  }
  // Power of the external torques: input on the motor, load on the output inertia.
  f[2 * n] = t_in * omega_m - t_load * omega_out;
}

double PlanetaryModel::energy(const double* y) const noexcept {
  const double* q = y;
  const double* v = y + n_;
  const double om = v[kThetaCarrier];
  double t = 0;
  auto rot = [&](double inertia, double w) { t += 0.5 * inertia * w * w; };
  rot(c_.motor_inertia_kg_m2, v[kXiMotor] + g_s_ * om);
  rot(c_.sun.inertia_kg_m2, v[kXiSun] + g_s_ * om);
  rot(c_.carrier.inertia_kg_m2, om);
  rot(c_.load_inertia_kg_m2, v[kXiLoad] + om);
  rot(c_.ring.inertia_kg_m2, v[kThetaRing]);
  for (int i = 0; i < np_; ++i) rot(c_.planet.inertia_kg_m2, v[xi_planet(i)] + g_p_ * om);
  auto trans = [&](std::size_t k, double mass, double x0, double y0) {
    const double X = x0 + q[k], Y = y0 + q[k + 1];
    const double vx = v[k] - om * Y, vy = v[k + 1] + om * X;  // q' + Ω J r
    t += 0.5 * mass * (vx * vx + vy * vy);
  };
  trans(sun_xy(), c_.sun.mass_kg, 0, 0);
  trans(ring_xy(), c_.ring.mass_kg, 0, 0);
  trans(carrier_xy(), c_.carrier.mass_kg, 0, 0);
  const double rc = geo_.carrier_radius_m;
  const auto& b = c_.bearing;
  double u = 0;
  auto spring = [&](double k, double d) { u += 0.5 * k * d * d; };
  for (int i = 0; i < np_; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    const double ce = cos_psi_[ui], se = sin_psi_[ui];
    const double x0 = rc * ce, y0 = rc * se;
    trans(planet_xy(i), c_.planet.mass_kg, x0, y0);
    trans(inner_xy(i), b.inner_race_mass_kg, x0, y0);
    trans(outer_xy(i), b.outer_race_mass_kg, x0, y0);
    const double r = rc + q[sprung_u(i)];
    t += 0.5 * b.sprung_mass_kg * (v[sprung_u(i)] * v[sprung_u(i)] + om * om * r * r);
    const std::size_t is = sun_xy(), ir = ring_xy(), ic = carrier_xy(), ip = planet_xy(i), ii = inner_xy(i),
                      io = outer_xy(i);
    const double nspx = nsp_x_[ui], nspy = nsp_y_[ui], nrpx = nrp_x_[ui], nrpy = nrp_y_[ui];
    const double dsp = geo_.sun_base_radius_m * q[kXiSun] + geo_.planet_base_radius_m * q[xi_planet(i)] +
                       (q[is] - q[ip]) * nspx + (q[is + 1] - q[ip + 1]) * nspy;
    const double drp = geo_.ring_base_radius_m * q[kThetaRing] - geo_.planet_base_radius_m * q[xi_planet(i)] +
                       (q[ir] - q[ip]) * nrpx + (q[ir + 1] - q[ip + 1]) * nrpy;
    spring(k_sp_.mean(), dsp);
    spring(k_rp_.mean(), drp);
    spring(b.pin_stiffness_n_m, q[ii] - q[ic]);
    spring(b.pin_stiffness_n_m, q[ii + 1] - q[ic + 1]);
    spring(b.bore_stiffness_n_m, q[io] - q[ip]);
    spring(b.bore_stiffness_n_m, q[io + 1] - q[ip + 1]);
    spring(b.sprung_stiffness_n_m, q[sprung_u(i)] - (q[io] * ce + q[io + 1] * se));
    const double phi_rel = q[xi_planet(i)] - zr_over_zp_ * q[kThetaCarrier];
    const double cage = psi_[ui] + cage_ratio_ * phi_rel;
    for (int j = 0; j < nb_; ++j) {
      const double a = cage + kTwoPi * j / nb_ + ball_off_[ui * static_cast<std::size_t>(nb_) + static_cast<std::size_t>(j)];
      const double delta = (q[ii] - q[io]) * std::cos(a) + (q[ii + 1] - q[io + 1]) * std::sin(a) - clearance_;
      if (delta > 0) u += kb_ / (exponent_ + 1) * std::pow(delta, exponent_ + 1);
    }
  }
  spring(c_.input_coupling.stiffness_n_m_rad, q[kXiMotor] - q[kXiSun]);
  spring(c_.output_coupling.stiffness_n_m_rad, q[kXiLoad]);
  spring(c_.ring_torsion.stiffness_n_m_rad, q[kThetaRing]);
  spring(c_.sun.support_stiffness_n_m, q[sun_xy()]);
  spring(c_.sun.support_stiffness_n_m, q[sun_xy() + 1]);
  spring(c_.ring.support_stiffness_n_m, q[ring_xy()]);
  spring(c_.ring.support_stiffness_n_m, q[ring_xy() + 1]);
  spring(c_.carrier.support_stiffness_n_m, q[carrier_xy()]);
  spring(c_.carrier.support_stiffness_n_m, q[carrier_xy() + 1]);
  return t + u;
}

LoadZone PlanetaryModel::load_zone(const double* y, int planet) const noexcept {
  const double* q = y;
  const auto ui = static_cast<std::size_t>(planet);
  const std::size_t ii = inner_xy(planet), io = outer_xy(planet);
  const double dx = q[ii] - q[io], dy = q[ii + 1] - q[io + 1];
  const double ce = cos_psi_[ui], se = sin_psi_[ui];
  LoadZone z;
  // Most compressed direction: along the inner race's displacement relative to the outer race,
  // expressed in the bearing frame (from the radial outward direction, + with the carrier).
  z.angle_rad = std::atan2(dy * ce - dx * se, dx * ce + dy * se);
  const double mag = std::hypot(dx, dy);
  z.max_ball_load_n = mag > clearance_ ? contact_force(mag - clearance_) : 0.0;
  const double phi_rel = q[xi_planet(planet)] - zr_over_zp_ * q[kThetaCarrier];
  const double cage = psi_[ui] + cage_ratio_ * phi_rel;
  double sx = 0, sy = 0;
  for (int j = 0; j < nb_; ++j) {
    const double a = cage + kTwoPi * j / nb_;
    const double delta = dx * std::cos(a) + dy * std::sin(a) - clearance_;
    if (delta > 0) {
      sx += contact_force(delta) * std::cos(a);
      sy += contact_force(delta) * std::sin(a);
    }
  }
  z.radial_load_n = std::hypot(sx, sy);
  return z;
}

}  // namespace torsion::model
