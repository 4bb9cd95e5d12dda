// SPDX-License-Identifier: Apache-2.0
#pragma once
// Hertzian point contact of a ball between two raceways (paper eqs 20-22).
// The ellipticity parameters use the Brewe-Hamrock (1977) curve fits, as given in Hamrock &
// Dowson, "Ball Bearing Lubrication" (1981) and Harris & Kotzalas, "Rolling Bearing Analysis":
//   α_r = R_y / R_x,  k = 1.0339 α_r^0.636,  ℰ = 1.0003 + 0.5968 / α_r,  ℱ = 1.5277 + 0.6023 ln α_r,
// and the load-deflection law F = K δ^1.5 with K = π k E' sqrt(ℰ R / (4.5 ℱ³)) (eq. 21),
// 1/R = 1/R_x + 1/R_y, E' = E / (1 - ν²) for two bodies of the same steel.

#include "model/kinematics.hpp"

namespace torsion::model {

struct HertzContact {
  double rx_m = 0;          // effective radius in the rolling direction
  double ry_m = 0;          // effective radius across the groove
  double ellipticity = 0;   // k
  double integral_e = 0;    // ℰ (second kind)
  double integral_f = 0;    // ℱ (first kind)
  double stiffness_n_m15 = 0;  // K in F = K δ^1.5
};

struct BallContactStiffness {
  HertzContact inner;       // ball on the (convex) inner raceway, eq. 21
  HertzContact outer;       // ball on the (concave) outer raceway, eq. 22
  double combined_n_m15 = 0;  // k_b, eq. 20: [K_i^(-2/3) + K_o^(-2/3)]^(-3/2)
};

// Raceway radii from the geometry: inner (D_p - D_b)/2, outer (D_p + D_b)/2 (contact angle 0).
BallContactStiffness ball_contact_stiffness(const BearingGeometry& g, double inner_groove_curvature,
                                            double outer_groove_curvature, double elastic_modulus_pa,
                                            double poisson_ratio);

// One contact from its principal radii (convex positive, concave negative, in each direction).
HertzContact hertz_point_contact(double ball_radius_m, double race_radius_rolling_m,
                                 double race_radius_transverse_m, double reduced_modulus_pa);

}  // namespace torsion::model
