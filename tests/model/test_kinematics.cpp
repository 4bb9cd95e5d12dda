// SPDX-License-Identifier: Apache-2.0
#include "model/kinematics.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace torsion::model;

// The paper's gearbox at ω_c = 27.5 rad/s: values from NOTES.md (eqs 32-39).
TEST(Kinematics, PaperPlanetBearingInCarrierFrame) {
  const double fc = 27.5 / (2 * std::numbers::pi);
  const auto p = planetary_frequencies(GearTeeth{}, BearingGeometry{}, fc);
  EXPECT_NEAR(p.carrier_hz, 4.377, 1e-3);
  EXPECT_NEAR(p.planet_rel_carrier_hz, 11.110, 2e-3);
  EXPECT_NEAR(p.bearing.cage_hz, 6.349, 2e-3);
  EXPECT_NEAR(p.bearing.bpfo_hz, 38.09, 1e-2);
  EXPECT_NEAR(p.bearing.bpfi_hz, 50.79, 1e-2);
  EXPECT_NEAR(p.bearing.bsf_hz, 76.18, 2e-2);
  EXPECT_NEAR(p.mesh_hz, 433.3, 0.1);
  EXPECT_NEAR(p.sun_hz / p.carrier_hz, 1.0 + 99.0 / 21.0, 1e-12);
}

// data/README.md: characteristic orders of the CWRU 6205 and the MFPT bearing.
TEST(Kinematics, FixedAxisOrdersOfMeasuredRigs) {
  const BearingGeometry cwru{9, 0.3126 * 0.0254, 1.537 * 0.0254, 0.0};
  const auto c = fixed_axis_bearing_frequencies(cwru, 1.0);
  EXPECT_NEAR(c.bpfo_hz, 3.5848, 1e-3);
  EXPECT_NEAR(c.bpfi_hz, 5.4152, 1e-3);
  EXPECT_NEAR(c.bsf_hz, 2 * 2.3568, 2e-3);  // the table lists f_b; BSF as used here is 2 f_b
  EXPECT_NEAR(c.cage_hz, 0.3983, 1e-3);
  const BearingGeometry mfpt{8, 0.235 * 0.0254, 1.245 * 0.0254, 0.0};
  const auto m = fixed_axis_bearing_frequencies(mfpt, 1.0);
  EXPECT_NEAR(m.bpfo_hz, 3.245, 2e-3);
  EXPECT_NEAR(m.bpfi_hz, 4.755, 2e-3);
  EXPECT_NEAR(m.cage_hz, 0.4056, 1e-3);
}
