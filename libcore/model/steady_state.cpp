// SPDX-License-Identifier: Apache-2.0
#include "model/steady_state.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace torsion::model {

namespace {

// Ball set of one bearing: the inner-minus-outer race displacement d whose contact forces on the
// outer race add up to `load` (a 2-D Newton solve from Stribeck's estimate).
void solve_ball_set(const PlanetaryModel& m, int planet, double lx, double ly, double& dx, double& dy) {
  const auto& b = m.config().bearing;
  const int nb = m.balls();
  const double kb = m.contact().combined_n_m15;
  const double load = std::hypot(lx, ly);
  const double kb_eff = b.contact_stiffness_n_m15 ? *b.contact_stiffness_n_m15 : kb;
  double mag = std::pow(5.0 * load / (nb * kb_eff), 2.0 / 3.0) + b.radial_clearance_m;
  dx = lx / std::max(load, 1e-9) * mag;
  dy = ly / std::max(load, 1e-9) * mag;
  const double psi = m.planet_angle(planet);
  for (int it = 0; it < 60; ++it) {
    double sx = 0, sy = 0, jxx = 0, jxy = 0, jyy = 0;
    for (int j = 0; j < nb; ++j) {
      const double a = psi + 2 * std::numbers::pi * j / nb;
      const double c = std::cos(a), s = std::sin(a);
      const double delta = dx * c + dy * s - b.radial_clearance_m;
      if (delta <= 0) continue;
      const double f = m.contact_force(delta);
      const double kf = b.load_deflection_exponent * f / delta;
      sx += f * c;
      sy += f * s;
      jxx += kf * c * c;
      jxy += kf * c * s;
      jyy += kf * s * s;
    }
    const double rx = sx - lx, ry = sy - ly;
    const double det = jxx * jyy - jxy * jxy;
    if (det <= 0) {  // nothing in contact yet: push further along the load
      dx *= 1.5;
      dy *= 1.5;
      continue;
    }
    const double ux = (jyy * rx - jxy * ry) / det, uy = (jxx * ry - jxy * rx) / det;
    dx -= ux;
    dy -= uy;
    if (std::hypot(ux, uy) < 1e-15) break;
  }
}

std::vector<double> initial_guess(const PlanetaryModel& m, double omega) {
  const auto& c = m.config();
  const auto& g = m.mesh();
  const std::size_t n = m.dof();
  std::vector<double> y(2 * n + 1, 0.0);
  double* q = y.data();
  y[n + PlanetaryModel::kThetaCarrier] = omega;
  const int np = m.planets();
  const double t_in = c.load.input_torque_n_m;
  const double f_mesh = t_in / (np * g.sun_base_radius_m);  // per mesh, sun and ring alike
  q[PlanetaryModel::kThetaRing] = -np * f_mesh * g.ring_base_radius_m / c.ring_torsion.stiffness_n_m_rad;
  q[PlanetaryModel::kXiLoad] = -m.load_torque(omega) / c.output_coupling.stiffness_n_m_rad;
  const double ca = std::cos(c.pressure_angle_rad), sa = std::sin(c.pressure_angle_rad);
  const double rc = g.carrier_radius_m, om2 = omega * omega;
  const auto& b = c.bearing;
  double xi_s = 0;
  for (int i = 0; i < np; ++i) {
    const double psi = m.planet_angle(i), ce = std::cos(psi), se = std::sin(psi);
    // Load on the planet: both meshes push along +t (the radial parts cancel) plus centrifugal force.
    const double wx = 2 * f_mesh * ca * -se + c.planet.mass_kg * om2 * rc * ce;
    const double wy = 2 * f_mesh * ca * ce + c.planet.mass_kg * om2 * rc * se;
    const double extra = (b.outer_race_mass_kg + b.sprung_mass_kg) * om2 * rc;
    const double bx = -(wx + extra * ce), by = -(wy + extra * se);  // balls on the outer race
    double dx = 0, dy = 0;
    solve_ball_set(m, i, bx, by, dx, dy);
    const double pinx = -bx + b.inner_race_mass_kg * om2 * rc * ce;
    const double piny = -by + b.inner_race_mass_kg * om2 * rc * se;
    const std::size_t ii = m.inner_xy(i), io = m.outer_xy(i), ip = m.planet_xy(i);
    q[ii] = pinx / b.pin_stiffness_n_m;
    q[ii + 1] = piny / b.pin_stiffness_n_m;
    q[io] = q[ii] - dx;
    q[io + 1] = q[ii + 1] - dy;
    q[ip] = q[io] + wx / b.bore_stiffness_n_m;
    q[ip + 1] = q[io + 1] + wy / b.bore_stiffness_n_m;
    const double ur = q[io] * ce + q[io + 1] * se;
    q[m.sprung_u(i)] = (b.sprung_stiffness_n_m * ur + b.sprung_mass_kg * om2 * rc) /
                       (b.sprung_stiffness_n_m - b.sprung_mass_kg * om2);
    // Mesh deflections F/k fix the planet's and the sun's rotation offsets (eqs 10, 12).
    const double nspx = ca * -se + sa * ce, nspy = ca * ce + sa * se;
    const double nrpx = ca * -se - sa * ce, nrpy = ca * ce - sa * se;
    const double d_rp = f_mesh / c.mesh.ring_planet_mean_stiffness_n_m;
    const double d_sp = f_mesh / c.mesh.sun_planet_mean_stiffness_n_m;
    const double xi_p = (g.ring_base_radius_m * q[PlanetaryModel::kThetaRing] -
                         (q[ip] * nrpx + q[ip + 1] * nrpy) - d_rp) / g.planet_base_radius_m;
    q[m.xi_planet(i)] = xi_p;
    xi_s += (d_sp - g.planet_base_radius_m * xi_p + (q[ip] * nspx + q[ip + 1] * nspy)) / g.sun_base_radius_m;
  }
  q[PlanetaryModel::kXiSun] = xi_s / np;
  q[PlanetaryModel::kXiMotor] = q[PlanetaryModel::kXiSun] + t_in / c.input_coupling.stiffness_n_m_rad;
  return y;
}

// Per-unknown scale: metres and radians of deflection ~1e-6, the speed ~1.
double unknown_scale(std::size_t k) { return k == PlanetaryModel::kThetaCarrier ? 1.0 : 1e-6; }

void residual(PlanetaryModel& m, const Eigen::VectorXd& z, std::vector<double>& y, std::vector<double>& f,
              Eigen::VectorXd& r) {
  const std::size_t n = m.dof();
  std::fill(y.begin(), y.end(), 0.0);
  for (std::size_t k = 0; k < n; ++k) y[k] = z[static_cast<Eigen::Index>(k)];
  y[PlanetaryModel::kThetaCarrier] = 0.0;
  y[n + PlanetaryModel::kThetaCarrier] = z[PlanetaryModel::kThetaCarrier];
  m.rhs(y.data(), f.data());
  for (std::size_t k = 0; k < n; ++k) r[static_cast<Eigen::Index>(k)] = f[n + k];
}

}  // namespace

SteadyState solve_steady_state(PlanetaryModel& m) {
  const auto& c = m.config();
  const std::size_t n = m.dof();
  const auto ni = static_cast<Eigen::Index>(n);
  m.set_mean_mesh_stiffness(true);
  // Torque balance: the load takes G_s T_in at the carrier (eq. 19 at rest, NOTES.md).
  const double t_out = m.sun_ratio() * c.load.input_torque_n_m;
  double omega = c.load.load_coefficient > 0 ? std::pow(t_out / c.load.load_coefficient, 1.0 / c.load.load_exponent)
                                             : 1.0;
  if (!(omega > 0) || !std::isfinite(omega)) omega = 1.0;
  std::vector<double> y = initial_guess(m, omega);
  std::vector<double> f(y.size()), yt(y.size());
  Eigen::VectorXd z(ni), r(ni), rt(ni), dz(ni);
  for (std::size_t k = 0; k < n; ++k) z[static_cast<Eigen::Index>(k)] = y[k];
  z[PlanetaryModel::kThetaCarrier] = omega;
  Eigen::MatrixXd jac(ni, ni);
  SteadyState out;
  residual(m, z, yt, f, r);
  double norm = r.norm();
  bool converged = false;
  for (int it = 0; it < 50 && !converged; ++it) {
    out.iterations = it + 1;
    for (Eigen::Index k = 0; k < ni; ++k) {
      const double h = 1e-4 * unknown_scale(static_cast<std::size_t>(k)) +
                       1e-7 * std::abs(z[k]);
      Eigen::VectorXd zp = z;
      zp[k] += h;
      residual(m, zp, yt, f, rt);
      jac.col(k) = (rt - r) / h;
    }
    dz = jac.fullPivLu().solve(-r);
    double step = 1.0;
    for (int ls = 0; ls < 30; ++ls) {
      Eigen::VectorXd zn = z + step * dz;
      residual(m, zn, yt, f, rt);
      if (rt.allFinite() && rt.norm() < norm * (1 - 1e-4 * step)) {
        z = zn;
        r = rt;
        norm = rt.norm();
        break;
      }
      step *= 0.5;
      if (ls == 29) step = 0;
    }
    double worst = 0;
    for (Eigen::Index k = 0; k < ni; ++k)
      worst = std::max(worst, std::abs(step * dz[k]) / unknown_scale(static_cast<std::size_t>(k)));
    if (worst < 1e-7 || step == 0) converged = worst < 1e-4 || norm < 1e-6;
    if (step == 0) break;
  }
  if (!converged) {
    m.set_mean_mesh_stiffness(false);
    throw std::runtime_error("gearbox steady state: Newton did not converge (residual " + std::to_string(norm) +
                             " after " + std::to_string(out.iterations) + " iterations)");
  }
  residual(m, z, yt, f, r);
  m.set_mean_mesh_stiffness(false);
  out.y = yt;
  out.speed_rad_s = z[PlanetaryModel::kThetaCarrier];
  out.residual = r.lpNorm<Eigen::Infinity>();
  return out;
}

std::vector<double> linearise(PlanetaryModel& m, const std::vector<double>& y) {
  const std::size_t ns = 2 * m.dof();
  std::vector<double> jac(ns * ns);
  std::vector<double> f0(y.size()), f1(y.size()), yp = y;
  m.set_mean_mesh_stiffness(true);
  m.rhs(y.data(), f0.data());
  for (std::size_t k = 0; k < ns; ++k) {
    const double h = (k < m.dof() ? 1e-10 : 1e-7) + 1e-8 * std::abs(y[k]);
    yp[k] = y[k] + h;
    m.rhs(yp.data(), f1.data());
    yp[k] = y[k];
    for (std::size_t r = 0; r < ns; ++r) jac[r * ns + k] = (f1[r] - f0[r]) / h;
  }
  m.set_mean_mesh_stiffness(false);
  return jac;
}

ModeSummary linear_modes(PlanetaryModel& m, const std::vector<double>& y) {
  const std::size_t ns = 2 * m.dof();
  const auto jac = linearise(m, y);
  Eigen::MatrixXd a(static_cast<Eigen::Index>(ns), static_cast<Eigen::Index>(ns));
  for (std::size_t r = 0; r < ns; ++r)
    for (std::size_t k = 0; k < ns; ++k) a(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(k)) = jac[r * ns + k];
  Eigen::EigenSolver<Eigen::MatrixXd> es(a, false);
  const auto& ev = es.eigenvalues();
  ModeSummary s;
  for (Eigen::Index k = 0; k < ev.size(); ++k) s.highest_mode_hz = std::max(s.highest_mode_hz, std::abs(ev[k]));
  s.highest_mode_hz /= 2 * std::numbers::pi;
  auto stable = [&](double h) {
    for (Eigen::Index k = 0; k < ev.size(); ++k) {
      const std::complex<double> z = ev[k] * h;
      const std::complex<double> r = 1.0 + z * (1.0 + z * (0.5 + z * (1.0 / 6 + z / 24.0)));
      // Modes that grow by themselves (FD noise on the neutral rigid-body modes) may keep their growth.
      const double allowed = std::exp(std::max(ev[k].real(), 0.0) * h) * (1 + 1e-9) + 1e-9;
      if (std::abs(r) > allowed) return false;
    }
    return true;
  };
  double lo = 0, hi = 1e-2;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (stable(mid) ? lo : hi) = mid;
  }
  s.rk4_stable_step_s = lo;
  return s;
}

}  // namespace torsion::model
