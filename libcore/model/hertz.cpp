// SPDX-License-Identifier: Apache-2.0
#include "model/hertz.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace torsion::model {

HertzContact hertz_point_contact(double ball_radius_m, double race_radius_rolling_m,
                                 double race_radius_transverse_m, double reduced_modulus_pa) {
  // Curvature sums; a concave race radius enters with a negative sign.
  const double cx = 1.0 / ball_radius_m + 1.0 / race_radius_rolling_m;
  const double cy = 1.0 / ball_radius_m + 1.0 / race_radius_transverse_m;
  if (!(cx > 0 && cy > 0)) throw std::invalid_argument("hertz_point_contact: non-conforming curvatures");
  HertzContact h;
  h.rx_m = 1.0 / cx;
  h.ry_m = 1.0 / cy;
  double ar = h.ry_m / h.rx_m;
  if (ar < 1.0) ar = 1.0 / ar;  // the fits are written for R_y >= R_x
  h.ellipticity = 1.0339 * std::pow(ar, 0.636);
  h.integral_e = 1.0003 + 0.5968 / ar;
  h.integral_f = 1.5277 + 0.6023 * std::log(ar);
  const double r = 1.0 / (cx + cy);
  h.stiffness_n_m15 = std::numbers::pi * h.ellipticity * reduced_modulus_pa *
                      std::sqrt(h.integral_e * r / (4.5 * std::pow(h.integral_f, 3)));  // eq. 21
  return h;
}

BallContactStiffness ball_contact_stiffness(const BearingGeometry& g, double fi, double fo, double e_pa,
                                            double nu) {
  const double rb = g.element_diameter_m / 2;
  const double ri = (g.pitch_diameter_m - g.element_diameter_m) / 2;
  const double ro = (g.pitch_diameter_m + g.element_diameter_m) / 2;
  const double e_reduced = e_pa / (1.0 - nu * nu);  // 2 / ((1-ν²)/E + (1-ν²)/E)
  BallContactStiffness s;
  s.inner = hertz_point_contact(rb, ri, -fi * g.element_diameter_m, e_reduced);
  s.outer = hertz_point_contact(rb, -ro, -fo * g.element_diameter_m, e_reduced);
  s.combined_n_m15 = std::pow(std::pow(s.inner.stiffness_n_m15, -2.0 / 3.0) +
                                  std::pow(s.outer.stiffness_n_m15, -2.0 / 3.0),
                              -1.5);  // eq. 20
  return s;
}

}  // namespace torsion::model
