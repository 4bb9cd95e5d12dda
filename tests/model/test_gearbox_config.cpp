// SPDX-License-Identifier: Apache-2.0
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

using namespace torsion;
using namespace torsion::model;

namespace {
const std::string kPaperFile = std::string(TORSION_SOURCE_DIR) + "/configs/paper-gearbox.json";

config::Problems parse_text(const std::string& text, GearboxConfig& out) {
  config::Problems p;
  const auto doc = config::parse_document(text, p);
  if (!p.empty()) return p;
  config::ObjectReader r(doc, "", p);
  parse_gearbox_config(r, out);
  return p;
}

bool has_problem_at(const config::Problems& p, const std::string& pointer) {
  return std::any_of(p.list().begin(), p.list().end(), [&](const auto& x) { return x.pointer == pointer; });
}
}  // namespace

TEST(GearboxConfig, ShippedFileIsThePaperGearboxAndEqualsTheDefaults) {
  const GearboxConfig c = load_gearbox_config(kPaperFile);
  const GearboxConfig d;
  EXPECT_EQ(c.teeth.sun, 21);
  EXPECT_EQ(c.teeth.planet, 39);
  EXPECT_EQ(c.teeth.ring, 99);
  EXPECT_EQ(c.planets, 3);
  EXPECT_DOUBLE_EQ(c.module_m, 0.01);
  EXPECT_NEAR(c.pressure_angle_rad, 20 * std::numbers::pi / 180, 1e-12);
  EXPECT_DOUBLE_EQ(c.elastic_modulus_pa, 210e9);
  EXPECT_DOUBLE_EQ(c.sun.mass_kg, 2.38);
  EXPECT_DOUBLE_EQ(c.planet.inertia_kg_m2, 0.138);
  EXPECT_DOUBLE_EQ(c.ring.mass_kg, 22.713);
  EXPECT_DOUBLE_EQ(c.carrier.inertia_kg_m2, 2.34);
  EXPECT_DOUBLE_EQ(c.bearing.geometry.pitch_diameter_m, 0.07);
  EXPECT_EQ(c.bearing.geometry.rolling_elements, 8);
  EXPECT_DOUBLE_EQ(c.load.input_torque_n_m, 100.0);
  EXPECT_DOUBLE_EQ(c.load.load_coefficient, 0.75);
  EXPECT_DOUBLE_EQ(c.load.load_exponent, 2.0);  // quadratic load (NOTES.md)
  // The file and the struct defaults describe the same gearbox.
  EXPECT_DOUBLE_EQ(c.mesh.sun_planet_mean_stiffness_n_m, d.mesh.sun_planet_mean_stiffness_n_m);
  EXPECT_DOUBLE_EQ(c.bearing.pin_stiffness_n_m, d.bearing.pin_stiffness_n_m);
  EXPECT_DOUBLE_EQ(c.bearing.sprung_stiffness_n_m, d.bearing.sprung_stiffness_n_m);
  EXPECT_DOUBLE_EQ(c.bearing.sprung_damping_n_s_m, d.bearing.sprung_damping_n_s_m);
  EXPECT_DOUBLE_EQ(c.bearing.radial_clearance_m, d.bearing.radial_clearance_m);
  EXPECT_DOUBLE_EQ(c.ring_torsion.stiffness_n_m_rad, d.ring_torsion.stiffness_n_m_rad);
  EXPECT_DOUBLE_EQ(c.input_coupling.stiffness_n_m_rad, d.input_coupling.stiffness_n_m_rad);
  EXPECT_DOUBLE_EQ(c.output_coupling.damping_n_m_s_rad, d.output_coupling.damping_n_m_s_rad);
  EXPECT_DOUBLE_EQ(c.motor_inertia_kg_m2, d.motor_inertia_kg_m2);
  EXPECT_DOUBLE_EQ(c.load_inertia_kg_m2, d.load_inertia_kg_m2);
  EXPECT_DOUBLE_EQ(c.simulation.output_rate_hz, d.simulation.output_rate_hz);
  EXPECT_DOUBLE_EQ(c.faults.slip.amplitude_rad, d.faults.slip.amplitude_rad);
  EXPECT_TRUE(c.faults.spalls.empty());
}

TEST(GearboxConfig, NonIntegerPlanetSpacingIsRefusedAtPlanets) {
  GearboxConfig c;
  const auto p = parse_text(R"({"planets": 7})", c);  // (21 + 99) / 7 is not an integer
  ASSERT_TRUE(has_problem_at(p, "/planets")) << p.format("doc");
}

TEST(GearboxConfig, UnassemblablePlanetAngleNamesTheAngle) {
  GearboxConfig c;
  const auto p = parse_text(R"({"planets": 3, "planet_angles_deg": [0, 120, 241]})", c);
  EXPECT_TRUE(has_problem_at(p, "/planet_angles_deg/2")) << p.format("doc");
  EXPECT_FALSE(has_problem_at(p, "/planet_angles_deg/1"));
  GearboxConfig ok;
  EXPECT_TRUE(parse_text(R"({"planets": 3, "planet_angles_deg": [0, 117, 240]})", ok).empty());  // 117 * 120/360 = 39
}

TEST(GearboxConfig, EveryProblemComesOutInOnePass) {
  GearboxConfig c;
  const auto p = parse_text(R"({
    "sun": {"mass_kg": -2.0},
    "carrier": {"inertia_kg_m2": 0},
    "bearing": {"rolling_elements": 8, "colour": "red"},
    "mesh": {"model": "fem"},
    "faults": {"spalls": [{"kind": "crack"}]}
  })", c);
  EXPECT_TRUE(has_problem_at(p, "/sun/mass_kg")) << p.format("doc");
  EXPECT_TRUE(has_problem_at(p, "/carrier/inertia_kg_m2"));
  EXPECT_TRUE(has_problem_at(p, "/bearing/colour"));
  EXPECT_TRUE(has_problem_at(p, "/mesh/model"));
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/0/kind"));
  EXPECT_GE(p.size(), 5u);
}

TEST(GearboxConfig, SpallsMustFitTheirRaceBallAndPlanet) {
  GearboxConfig c;
  const auto p = parse_text(R"({"faults": {"spalls": [
      {"kind": "inner_race", "planet": 1, "length_m": 0.2},
      {"kind": "outer_race", "planet": 4},
      {"kind": "ball", "planet": 2, "ball": 9},
      {"kind": "ball", "planet": 2, "length_m": 0.012},
      {"kind": "inner_race", "depth_m": 0.006}
    ], "slip": {"model": "jitter", "planets": [0, 2]}}})", c);
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/0/length_m")) << p.format("doc");
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/1/planet"));
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/2/ball"));
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/3/length_m"));
  EXPECT_TRUE(has_problem_at(p, "/faults/spalls/4/depth_m"));
  EXPECT_TRUE(has_problem_at(p, "/faults/slip/planets/0"));
}

TEST(GearboxConfig, InconsistentGeometryIsRefused) {
  GearboxConfig c;
  const auto p = parse_text(R"({"teeth": {"sun": 21, "planet": 39, "ring": 100},
                                "bearing": {"element_diameter_m": 0.08, "outside_diameter_m": 0.085}})", c);
  EXPECT_TRUE(has_problem_at(p, "/teeth/ring")) << p.format("doc");
  EXPECT_TRUE(has_problem_at(p, "/bearing/element_diameter_m"));
  EXPECT_TRUE(has_problem_at(p, "/bearing/outside_diameter_m"));
}

TEST(GearboxConfig, FaultsParseWithAnglesAndDefaults) {
  GearboxConfig c;
  const auto p = parse_text(R"({"faults": {"spalls": [
      {"kind": "inner_race", "planet": 2, "depth_m": 2e-4, "length_m": 1e-3, "angle_deg": 30},
      {"kind": "outer_race", "angle_deg": "load_zone"}],
      "slip": {"model": "memory", "correlation_time_s": 0.02}}})", c);
  ASSERT_TRUE(p.empty()) << p.format("doc");
  ASSERT_EQ(c.faults.spalls.size(), 2u);
  EXPECT_EQ(c.faults.spalls[0].planet, 2);
  EXPECT_NEAR(*c.faults.spalls[0].angle_rad, std::numbers::pi / 6, 1e-12);
  EXPECT_FALSE(c.faults.spalls[1].angle_rad.has_value());
  EXPECT_EQ(c.faults.slip.model, SlipModel::memory);
  EXPECT_DOUBLE_EQ(c.faults.slip.correlation_time_s, 0.02);
}

TEST(GearboxConfig, LoadThrowsWithTheFileNameAndEveryProblem) {
  try {
    (void)load_gearbox_config("/nonexistent/gearbox.json");
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gearbox.json"), std::string::npos);
  }
}

TEST(GearboxConfig, SimulatorRefusesABadConfigurationBeforeSimulating) {
  GearboxConfig c;
  c.planets = 7;
  c.sun.mass_kg = -1;
  c.faults.spalls.push_back(default_spall(FaultKind::inner_race, 9));
  try {
    GearboxSimulator sim(c, 1);
    FAIL() << "expected ConfigError";
  } catch (const config::ConfigError& e) {
    const auto& list = e.problems();
    EXPECT_TRUE(std::any_of(list.begin(), list.end(), [](const auto& x) { return x.pointer == "/planets"; }));
    EXPECT_TRUE(std::any_of(list.begin(), list.end(),
                            [](const auto& x) { return x.pointer == "/faults/spalls/0/planet"; }));
    EXPECT_TRUE(std::any_of(list.begin(), list.end(), [](const auto& x) { return x.pointer == "/sun/mass_kg"; }));
  }
}
