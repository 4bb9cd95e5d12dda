// SPDX-License-Identifier: Apache-2.0
// Building blocks of the virtual gearbox against independent calculations: Hertz contact
// (eqs 20-22) and the mesh stiffness / contact-ratio model.
#include "model/hertz.hpp"
#include "model/mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

using namespace torsion::model;

namespace {
// Complete elliptic integrals by the arithmetic-geometric mean (exact to rounding).
double ellint_k(double e) {
  double a = 1, b = std::sqrt(1 - e * e);
  for (int i = 0; i < 40; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  return std::numbers::pi / (2 * a);
}
double ellint_e(double e) {  // Simpson's rule on sqrt(1 - e² sin² t), plenty for a smooth integrand
  const int n = 2000;
  double s = 0;
  for (int i = 0; i <= n; ++i) {
    const double t = std::numbers::pi / 2 * i / n;
    const double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    s += w * std::sqrt(1 - e * e * std::sin(t) * std::sin(t));
  }
  return s * (std::numbers::pi / 2 / n) / 3;
}
// Exact ellipticity k = a/b for curvature ratio α_r = R_y/R_x (Hamrock & Dowson):
// α_r = (k² ℰ - ℱ) / (ℱ - ℰ) with e² = 1 - 1/k².
double exact_ellipticity(double ar) {
  double lo = 1.0001, hi = 50;
  for (int i = 0; i < 100; ++i) {
    const double k = 0.5 * (lo + hi);
    const double e = std::sqrt(1 - 1 / (k * k));
    const double r = (k * k * ellint_e(e) - ellint_k(e)) / (ellint_k(e) - ellint_e(e));
    (r < ar ? lo : hi) = k;
  }
  return 0.5 * (lo + hi);
}
}  // namespace

TEST(Hertz, SphereOnFlatIsClassicalHertz) {
  // F = (4/3) E* sqrt(R) δ^1.5, E* = E / (2 (1 - ν²)) for two steel bodies.
  const double e = 210e9, nu = 0.3, rb = 0.005;
  const auto h = hertz_point_contact(rb, 1e9, 1e9, e / (1 - nu * nu));
  const double classic = 4.0 / 3.0 * e / (2 * (1 - nu * nu)) * std::sqrt(rb);
  // The Brewe-Hamrock fits are a few per cent off at α_r = 1 (k 1.034 instead of 1).
  EXPECT_NEAR(h.stiffness_n_m15 / classic, 1.0, 0.10);
}

TEST(Hertz, BreweHamrockFitsMatchTheExactEllipseForThePlanetBearing) {
  const BearingGeometry g;
  const auto s = ball_contact_stiffness(g, 0.52, 0.52, 210e9, 0.3);
  for (const auto* h : {&s.inner, &s.outer}) {
    const double ar = h->ry_m / h->rx_m;
    const double k = exact_ellipticity(ar);
    const double ecc = std::sqrt(1 - 1 / (k * k));
    EXPECT_NEAR(h->ellipticity / k, 1.0, 0.03) << "α_r " << ar;
    EXPECT_NEAR(h->integral_e / ellint_e(ecc), 1.0, 0.01);
    EXPECT_NEAR(h->integral_f / ellint_k(ecc), 1.0, 0.03);
  }
  // Curvature sums of the raceways: R_x = r_b r_race / (r_b ± r_race).
  EXPECT_NEAR(s.inner.rx_m, 0.005 * 0.03 / 0.035, 1e-12);
  EXPECT_NEAR(s.outer.rx_m, 0.005 * 0.04 / 0.035, 1e-12);
  // eq. 20: series combination of the two contacts.
  const double kb = std::pow(std::pow(s.inner.stiffness_n_m15, -2.0 / 3) + std::pow(s.outer.stiffness_n_m15, -2.0 / 3), -1.5);
  EXPECT_NEAR(s.combined_n_m15 / kb, 1.0, 1e-12);
  EXPECT_GT(s.combined_n_m15, 5e9);  // a 10 mm steel ball: ~1e10 N/m^1.5
  EXPECT_LT(s.combined_n_m15, 2e10);
}

TEST(Mesh, ContactRatiosAndBaseRadiiOfThePaperGears) {
  const GearboxConfig c;
  const auto g = mesh_geometry(c);
  // Table B1 base diameters (rounded to the mm).
  EXPECT_NEAR(2 * g.sun_base_radius_m, 0.197, 0.0006);
  EXPECT_NEAR(2 * g.planet_base_radius_m, 0.366, 0.0006);
  EXPECT_NEAR(2 * g.ring_base_radius_m, 0.930, 0.0006);
  EXPECT_NEAR(g.carrier_radius_m, 0.30, 1e-12);
  // Textbook contact ratio of standard gears (addendum = module), written out independently.
  const double a = 20 * std::numbers::pi / 180, pb = std::numbers::pi * 0.01 * std::cos(a);
  const double rbs = 0.105 * std::cos(a), rbp = 0.195 * std::cos(a), rbr = 0.495 * std::cos(a);
  const double eps_sp = (std::sqrt(0.115 * 0.115 - rbs * rbs) + std::sqrt(0.205 * 0.205 - rbp * rbp) - 0.3 * std::sin(a)) / pb;
  const double eps_rp = (std::sqrt(0.205 * 0.205 - rbp * rbp) - std::sqrt(0.485 * 0.485 - rbr * rbr) + 0.3 * std::sin(a)) / pb;
  EXPECT_NEAR(g.sun_planet_contact_ratio, eps_sp, 1e-9);
  EXPECT_NEAR(g.ring_planet_contact_ratio, eps_rp, 1e-9);
  EXPECT_NEAR(g.sun_planet_contact_ratio, 1.64, 0.01);
  EXPECT_GT(g.ring_planet_contact_ratio, g.sun_planet_contact_ratio);  // internal meshes overlap more
  EXPECT_LT(g.ring_planet_contact_ratio, 2.0);
  EXPECT_GE(g.ring_sun_phase, 0.0);
  EXPECT_LT(g.ring_sun_phase, 1.0);
}

TEST(Mesh, StiffnessWaveKeepsItsMeanAndStepsBetweenPairCounts) {
  const MeshStiffness k(MeshStiffnessModel::trapezoidal, 5e8, 1.64, 2.0, 0.05);
  double sum = 0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) sum += k.at(3.0 + (i + 0.5) / n);
  EXPECT_NEAR(sum / n / 5e8, 1.0, 1e-6);
  EXPECT_NEAR(k.high() / k.low(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(k.at(0.3), k.high());   // two pairs for u < ε - 1 = 0.64
  EXPECT_DOUBLE_EQ(k.at(0.8), k.low());    // one pair afterwards
  EXPECT_NEAR(k.at(0.64), 0.5 * (k.low() + k.high()), 1.0);  // trapezoid centred on the switch
  EXPECT_NEAR(k.at(-0.2), k.at(0.8), 1e-6);                  // periodic
  // Continuous at the wrap.
  EXPECT_NEAR(k.at(0.9999999), k.at(1.0000001), 1e-2 * k.low());
  const MeshStiffness flat(MeshStiffnessModel::constant, 5e8, 1.64, 2.0, 0.05);
  EXPECT_DOUBLE_EQ(flat.at(0.3), 5e8);
}
