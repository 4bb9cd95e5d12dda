// SPDX-License-Identifier: Apache-2.0
#include "model/gearbox_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace torsion::model {

namespace {

using config::ObjectReader;
using config::Range;

constexpr double kDeg = std::numbers::pi / 180.0;

void read_body(ObjectReader r, RigidBody& b, bool support) {
  r.optional("mass_kg", b.mass_kg, Range::positive());
  r.optional("inertia_kg_m2", b.inertia_kg_m2, Range::positive());
  if (support) {
    r.optional("support_stiffness_n_m", b.support_stiffness_n_m, Range::non_negative());
    r.optional("support_damping_n_s_m", b.support_damping_n_s_m, Range::non_negative());
  }
  r.finish();
}

void read_link(ObjectReader r, TorsionalLink& l) {
  r.optional("stiffness_n_m_rad", l.stiffness_n_m_rad, Range::positive());
  r.optional("damping_n_m_s_rad", l.damping_n_m_s_rad, Range::non_negative());
  r.finish();
}

void read_optional_number(ObjectReader& r, std::string_view key, std::optional<double>& out, Range range,
                          double scale = 1.0) {
  if (!r.has(key)) return;
  double v = 0;
  r.optional(key, v, range);
  out = v * scale;
}

void read_mesh(ObjectReader r, MeshConfig& m) {
  r.optional_enum("model", m.model,
                  {{"constant", MeshStiffnessModel::constant}, {"trapezoidal", MeshStiffnessModel::trapezoidal}});
  r.optional("sun_planet_mean_stiffness_n_m", m.sun_planet_mean_stiffness_n_m, Range::positive());
  r.optional("ring_planet_mean_stiffness_n_m", m.ring_planet_mean_stiffness_n_m, Range::positive());
  r.optional("double_to_single_ratio", m.double_to_single_ratio, Range::closed(1.0, 4.0));
  r.optional("transition_fraction", m.transition_fraction, Range::closed(0.0, 0.5));
  r.optional("damping_ratio", m.damping_ratio, Range::closed(0.0, 1.0));
  read_optional_number(r, "ring_sun_phase", m.ring_sun_phase, Range::closed(0.0, 1.0));
  r.finish();
}

void read_bearing(ObjectReader r, PlanetBearingConfig& b) {
  r.optional("rolling_elements", b.geometry.rolling_elements, Range::closed(3, 64));
  r.optional("element_diameter_m", b.geometry.element_diameter_m, Range::positive());
  r.optional("pitch_diameter_m", b.geometry.pitch_diameter_m, Range::positive());
  double alpha_deg = b.geometry.contact_angle_rad / kDeg;
  r.optional("contact_angle_deg", alpha_deg, Range::closed(0.0, 45.0));
  b.geometry.contact_angle_rad = alpha_deg * kDeg;
  r.optional("bore_diameter_m", b.bore_diameter_m, Range::positive());
  r.optional("outside_diameter_m", b.outside_diameter_m, Range::positive());
  r.optional("inner_groove_curvature", b.inner_groove_curvature, {0.5, 1.0, true, false});
  r.optional("outer_groove_curvature", b.outer_groove_curvature, {0.5, 1.0, true, false});
  r.optional("radial_clearance_m", b.radial_clearance_m, Range::closed(-1e-4, 1e-3));
  r.optional("load_deflection_exponent", b.load_deflection_exponent, Range::closed(1.0, 2.0));
  read_optional_number(r, "contact_stiffness_n_m15", b.contact_stiffness_n_m15, Range::positive());
  r.optional("inner_race_mass_kg", b.inner_race_mass_kg, Range::positive());
  r.optional("outer_race_mass_kg", b.outer_race_mass_kg, Range::positive());
  r.optional("pin_stiffness_n_m", b.pin_stiffness_n_m, Range::positive());
  r.optional("pin_damping_n_s_m", b.pin_damping_n_s_m, Range::non_negative());
  r.optional("bore_stiffness_n_m", b.bore_stiffness_n_m, Range::positive());
  r.optional("bore_damping_n_s_m", b.bore_damping_n_s_m, Range::non_negative());
  r.optional("sprung_mass_kg", b.sprung_mass_kg, Range::positive());
  r.optional("sprung_stiffness_n_m", b.sprung_stiffness_n_m, Range::positive());
  r.optional("sprung_damping_n_s_m", b.sprung_damping_n_s_m, Range::non_negative());
  r.finish();
}

void read_spall(ObjectReader r, SpallConfig& s) {
  r.required_enum("kind", s.kind,
                  {{"inner_race", FaultKind::inner_race}, {"outer_race", FaultKind::outer_race},
                   {"ball", FaultKind::ball}});
  r.optional("planet", s.planet, Range::at_least(1));
  r.optional("ball", s.ball, Range::at_least(1));
  r.optional("depth_m", s.depth_m, Range::positive());
  r.optional("length_m", s.length_m, Range::positive());
  r.optional("taper", s.taper, Range::closed(0.0, 1.0));
  r.optional("onset_s", s.onset_s, Range::non_negative());
  double growth_m_per_h = s.growth_m_per_s * 3600.0;
  r.optional("growth_m_per_h", growth_m_per_h, Range::non_negative());
  s.growth_m_per_s = growth_m_per_h / 3600.0;
  read_spall_angle(r, s.angle_rad);
  r.finish();
}

void read_slip(ObjectReader r, SlipConfig& s) {
  r.optional_enum("model", s.model,
                  {{"none", SlipModel::none}, {"jitter", SlipModel::jitter}, {"memory", SlipModel::memory}});
  r.optional("amplitude_rad", s.amplitude_rad, Range::non_negative());
  r.optional("update_hz", s.update_hz, Range::positive());
  r.optional("correlation_time_s", s.correlation_time_s, Range::positive());
  r.optional("onset_s", s.onset_s, Range::non_negative());
  if (const auto* a = r.array("planets")) {
    s.planets.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      const auto& e = (*a)[i];
      if (!e.is_number_integer() || e.get<std::int64_t>() < 1) {
        r.problems().add(r.pointer_of("planets") + "/" + std::to_string(i),
                         "expected a 1-based planet index, got " + config::describe_value(e));
      } else {
        s.planets.push_back(e.get<int>());
      }
    }
  }
  r.finish();
}

std::string ptr(const std::string& root, const char* rest) { return root + rest; }

bool is_integer(double v) { return std::abs(v - std::round(v)) < 1e-9; }

// Tooth counts, planet positions and their clearance; returns the number of planets placed.
int check_gear_set(const GearboxConfig& c, config::Problems& p, const std::string& root) {
  const auto& z = c.teeth;
  if (z.ring != z.sun + 2 * z.planet) {
    p.add(ptr(root, "/teeth/ring"), "ring teeth must equal sun + 2 × planet teeth for a coaxial set (" +
                                         std::to_string(z.sun + 2 * z.planet) + "), got " +
                                         std::to_string(z.ring));
  }
  if (c.planets < 1) p.add(ptr(root, "/planets"), "need at least one planet");
  const double sum = z.sun + z.ring;
  if (c.planet_angles_rad.empty()) {
    if (c.planets >= 1 && !is_integer(sum / c.planets)) {
      std::ostringstream m;
      m << "equally spaced planets need (Z_s + Z_r)/N to be an integer: (" << z.sun << " + " << z.ring
        << ")/" << c.planets << " = " << sum / c.planets
        << "; change the planet count or give planet_angles_deg";
      p.add(ptr(root, "/planets"), m.str());
    }
  } else {
    if (static_cast<int>(c.planet_angles_rad.size()) != c.planets) {
      p.add(ptr(root, "/planet_angles_deg"), "needs one angle per planet (" + std::to_string(c.planets) +
                                                 "), got " + std::to_string(c.planet_angles_rad.size()));
    }
    for (std::size_t i = 0; i < c.planet_angles_rad.size(); ++i) {
      const double n = sum * c.planet_angles_rad[i] / (2 * std::numbers::pi);
      if (!is_integer(n)) {
        std::ostringstream m;
        m << "planet at " << c.planet_angles_rad[i] / kDeg << " deg cannot be assembled: (Z_s + Z_r)·ψ/360° = "
          << n << " must be an integer (nearest valid: " << std::round(n) * 360.0 / sum << " deg)";
        p.add(ptr(root, "/planet_angles_deg/") + std::to_string(i), m.str());
      }
    }
  }
  const double rc = c.module_m * (z.sun + z.planet) / 2;
  const double rp_tip = c.module_m * (z.planet + 2) / 2;
  const int np = static_cast<int>(c.planet_angles_rad.empty() ? c.planets : c.planet_angles_rad.size());
  if (np >= 2) {
    // Neighbouring planets must not touch: tip circles closer than their centre distance.
    double min_gap = 2 * std::numbers::pi / np;
    if (!c.planet_angles_rad.empty()) {
      min_gap = 2 * std::numbers::pi;
      for (std::size_t i = 0; i < c.planet_angles_rad.size(); ++i)
        for (std::size_t j = 0; j < c.planet_angles_rad.size(); ++j)
          if (i != j) {
            double d = std::fmod(std::abs(c.planet_angles_rad[i] - c.planet_angles_rad[j]), 2 * std::numbers::pi);
            min_gap = std::min(min_gap, std::min(d, 2 * std::numbers::pi - d));
          }
    }
    if (2 * rc * std::sin(min_gap / 2) <= 2 * rp_tip) {
      p.add(ptr(root, c.planet_angles_rad.empty() ? "/planets" : "/planet_angles_deg"),
            "neighbouring planets overlap: centre distance " + std::to_string(2 * rc * std::sin(min_gap / 2)) +
                " m is not more than twice the planet tip radius " + std::to_string(rp_tip) + " m");
    }
  }
  return np;
}

// Values a parsed document already had range-checked; configurations built in code get the same.
void check_positive(const GearboxConfig& c, config::Problems& p, const std::string& root) {
  auto positive = [&](const char* key, double v) {
    if (!(v > 0) || !std::isfinite(v)) p.add(ptr(root, key), "must be > 0, got " + std::to_string(v));
  };
  positive("/sun/mass_kg", c.sun.mass_kg);
  positive("/sun/inertia_kg_m2", c.sun.inertia_kg_m2);
  positive("/planet/mass_kg", c.planet.mass_kg);
  positive("/planet/inertia_kg_m2", c.planet.inertia_kg_m2);
  positive("/ring/mass_kg", c.ring.mass_kg);
  positive("/ring/inertia_kg_m2", c.ring.inertia_kg_m2);
  positive("/ring/torsional_stiffness_n_m_rad", c.ring_torsion.stiffness_n_m_rad);
  positive("/carrier/mass_kg", c.carrier.mass_kg);
  positive("/carrier/inertia_kg_m2", c.carrier.inertia_kg_m2);
  positive("/motor/inertia_kg_m2", c.motor_inertia_kg_m2);
  positive("/load/inertia_kg_m2", c.load_inertia_kg_m2);
  positive("/couplings/input/stiffness_n_m_rad", c.input_coupling.stiffness_n_m_rad);
  positive("/couplings/output/stiffness_n_m_rad", c.output_coupling.stiffness_n_m_rad);
  positive("/mesh/sun_planet_mean_stiffness_n_m", c.mesh.sun_planet_mean_stiffness_n_m);
  positive("/mesh/ring_planet_mean_stiffness_n_m", c.mesh.ring_planet_mean_stiffness_n_m);
  positive("/bearing/inner_race_mass_kg", c.bearing.inner_race_mass_kg);
  positive("/bearing/outer_race_mass_kg", c.bearing.outer_race_mass_kg);
  positive("/bearing/sprung_mass_kg", c.bearing.sprung_mass_kg);
  positive("/bearing/pin_stiffness_n_m", c.bearing.pin_stiffness_n_m);
  positive("/bearing/bore_stiffness_n_m", c.bearing.bore_stiffness_n_m);
  positive("/bearing/sprung_stiffness_n_m", c.bearing.sprung_stiffness_n_m);
  positive("/simulation/output_rate_hz", c.simulation.output_rate_hz);
}

// The planet bearing fits its balls, its pin and its planet.
void check_bearing(const GearboxConfig& c, config::Problems& p, const std::string& root) {
  const auto& z = c.teeth;
  const auto& b = c.bearing;
  const auto& g = b.geometry;
  if (g.element_diameter_m >= g.pitch_diameter_m) {
    p.add(ptr(root, "/bearing/element_diameter_m"), "ball diameter must be smaller than the pitch diameter");
  }
  if (g.rolling_elements * g.element_diameter_m >= std::numbers::pi * g.pitch_diameter_m) {
    p.add(ptr(root, "/bearing/rolling_elements"), "the balls do not fit on the pitch circle");
  }
  const double inner_raceway = g.pitch_diameter_m - g.element_diameter_m;
  const double outer_raceway = g.pitch_diameter_m + g.element_diameter_m;
  if (b.bore_diameter_m >= inner_raceway) {
    p.add(ptr(root, "/bearing/bore_diameter_m"), "bore must be smaller than the inner raceway diameter D_p - D_b = " +
                                                     std::to_string(inner_raceway) + " m");
  }
  if (b.outside_diameter_m <= outer_raceway) {
    p.add(ptr(root, "/bearing/outside_diameter_m"), "outside diameter must exceed the outer raceway diameter D_p + D_b = " +
                                                        std::to_string(outer_raceway) + " m");
  }
  const double planet_root = c.module_m * (z.planet - 2.5) / 2;
  if (b.outside_diameter_m / 2 >= planet_root) {
    p.add(ptr(root, "/bearing/outside_diameter_m"), "bearing does not fit inside the planet (root radius " +
                                                        std::to_string(planet_root) + " m)");
  }
}

// Spalls on an existing planet and ball, fitting their race; slip on existing planets; time courses.
void check_faults(const GearboxConfig& c, config::Problems& p, const std::string& root, int np) {
  const auto& g = c.bearing.geometry;
  const double inner_raceway = g.pitch_diameter_m - g.element_diameter_m;
  const double outer_raceway = g.pitch_diameter_m + g.element_diameter_m;
  for (std::size_t i = 0; i < c.faults.spalls.size(); ++i) {
    const auto& s = c.faults.spalls[i];
    const std::string sp = root + "/faults/spalls/" + std::to_string(i);
    if (s.planet < 1 || s.planet > np) {
      p.add(sp + "/planet", "planet " + std::to_string(s.planet) + " does not exist (1.." + std::to_string(np) + ")");
    }
    double circumference = std::numbers::pi * g.element_diameter_m;
    if (s.kind == FaultKind::inner_race) circumference = std::numbers::pi * inner_raceway;
    if (s.kind == FaultKind::outer_race) circumference = std::numbers::pi * outer_raceway;
    if (s.kind == FaultKind::ball) {
      if (s.ball < 1 || s.ball > g.rolling_elements) {
        p.add(sp + "/ball", "ball " + std::to_string(s.ball) + " does not exist (1.." +
                                std::to_string(g.rolling_elements) + ")");
      }
      // The paper's geometry (eqs 28-30) needs a chord shorter than the ball diameter.
      if (s.length_m >= g.element_diameter_m) {
        p.add(sp + "/length_m", "a ball spall must be shorter than the ball diameter " +
                                    std::to_string(g.element_diameter_m) + " m");
      }
    } else if (s.length_m >= circumference) {
      p.add(sp + "/length_m", "spall of " + std::to_string(s.length_m) +
                                  " m does not fit on the race (circumference " + std::to_string(circumference) + " m)");
    }
    if (s.depth_m >= g.element_diameter_m / 2) {
      p.add(sp + "/depth_m", "spall deeper than the ball radius is not a spall");
    }
    if (s.angle_rad && !std::isfinite(*s.angle_rad)) p.add(sp + "/angle_deg", "angle must be finite");
    if (!(s.onset_s >= 0) || !std::isfinite(s.onset_s)) p.add(sp + "/onset_s", "onset must be a time >= 0 s");
    if (!(s.growth_m_per_s >= 0) || !std::isfinite(s.growth_m_per_s))
      p.add(sp + "/growth_m_per_h", "growth must be >= 0 (a spall does not heal)");
  }
  if (!(c.faults.slip.onset_s >= 0) || !std::isfinite(c.faults.slip.onset_s))
    p.add(root + "/faults/slip/onset_s", "onset must be a time >= 0 s");
  for (std::size_t i = 0; i < c.faults.slip.planets.size(); ++i) {
    const int pl = c.faults.slip.planets[i];
    if (pl < 1 || pl > np) {
      p.add(root + "/faults/slip/planets/" + std::to_string(i),
            "planet " + std::to_string(pl) + " does not exist (1.." + std::to_string(np) + ")");
    }
  }
}

}  // namespace

const char* to_string(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::inner_race: return "inner_race";
    case FaultKind::outer_race: return "outer_race";
    case FaultKind::ball: return "ball";
  }
  return "?";
}

void read_spall_angle(config::ObjectReader& r, std::optional<double>& angle_rad) {
  const auto* v = r.raw("angle_deg");
  if (v == nullptr) return;
  if (v->is_string() && v->get<std::string>() == "load_zone") {
    angle_rad.reset();
  } else if (v->is_number()) {
    angle_rad = v->get<double>() * kDeg;
  } else {
    r.report("angle_deg", "expected a number (degrees) or \"load_zone\", got " + config::describe_value(*v));
  }
}

double spall_depth_at(const SpallConfig& s, double t_s) noexcept {
  return s.depth_m + s.growth_m_per_s * std::max(t_s - s.onset_s, 0.0);
}

SpallConfig default_spall(FaultKind kind, int planet) {
  SpallConfig s;
  s.kind = kind;
  s.planet = planet;
  return s;
}

void parse_fault_config(ObjectReader& r, FaultConfig& out) {
  if (const auto* a = r.array("spalls")) {
    out.spalls.clear();
    for (std::size_t i = 0; i < a->size(); ++i) {
      SpallConfig s;
      read_spall(ObjectReader((*a)[i], r.pointer_of("spalls") + "/" + std::to_string(i), r.problems()), s);
      out.spalls.push_back(s);
    }
  }
  read_slip(r.object("slip"), out.slip);
  r.finish();
}

void parse_gearbox_config(ObjectReader& r, GearboxConfig& out) {
  {
    auto t = r.object("teeth");
    t.optional("sun", out.teeth.sun, Range::at_least(6));
    t.optional("planet", out.teeth.planet, Range::at_least(6));
    t.optional("ring", out.teeth.ring, Range::at_least(12));
    t.finish();
  }
  r.optional("planets", out.planets, Range::closed(1, 12));
  {
    std::vector<double> deg;
    r.optional("planet_angles_deg", deg);
    out.planet_angles_rad.clear();
    for (double d : deg) out.planet_angles_rad.push_back(d * kDeg);
  }
  r.optional("module_m", out.module_m, Range::positive());
  double pa_deg = out.pressure_angle_rad / kDeg;
  r.optional("pressure_angle_deg", pa_deg, {0.0, 45.0, true, true});
  out.pressure_angle_rad = pa_deg * kDeg;
  r.optional("elastic_modulus_pa", out.elastic_modulus_pa, Range::positive());
  r.optional("poisson_ratio", out.poisson_ratio, {0.0, 0.5, false, true});
  read_body(r.object("sun"), out.sun, true);
  read_body(r.object("planet"), out.planet, false);
  {
    auto ring = r.object("ring");
    ring.optional("mass_kg", out.ring.mass_kg, Range::positive());
    ring.optional("inertia_kg_m2", out.ring.inertia_kg_m2, Range::positive());
    ring.optional("support_stiffness_n_m", out.ring.support_stiffness_n_m, Range::non_negative());
    ring.optional("support_damping_n_s_m", out.ring.support_damping_n_s_m, Range::non_negative());
    ring.optional("torsional_stiffness_n_m_rad", out.ring_torsion.stiffness_n_m_rad, Range::positive());
    ring.optional("torsional_damping_n_m_s_rad", out.ring_torsion.damping_n_m_s_rad, Range::non_negative());
    ring.finish();
  }
  read_body(r.object("carrier"), out.carrier, true);
  {
    auto m = r.object("motor");
    m.optional("inertia_kg_m2", out.motor_inertia_kg_m2, Range::positive());
    m.finish();
    auto l = r.object("load");
    l.optional("inertia_kg_m2", out.load_inertia_kg_m2, Range::positive());
    l.finish();
  }
  {
    auto c = r.object("couplings");
    read_link(c.object("input"), out.input_coupling);
    read_link(c.object("output"), out.output_coupling);
    c.finish();
  }
  read_mesh(r.object("mesh"), out.mesh);
  read_bearing(r.object("bearing"), out.bearing);
  {
    auto op = r.object("operating_point");
    op.optional("input_torque_n_m", out.load.input_torque_n_m, Range::non_negative());
    op.optional("load_coefficient", out.load.load_coefficient, Range::non_negative());
    op.optional("load_exponent", out.load.load_exponent, Range::closed(0.0, 3.0));
    op.finish();
  }
  {
    auto s = r.object("simulation");
    s.optional("output_rate_hz", out.simulation.output_rate_hz, Range::closed(100.0, 1e6));
    s.optional("settle_s", out.simulation.settle_s, Range::non_negative());
    s.optional("time_step_s", out.simulation.time_step_s, Range::closed(0.0, 1e-3));
    s.optional("stability_safety", out.simulation.stability_safety, {0.0, 1.0, true, false});
    s.optional("max_time_step_s", out.simulation.max_time_step_s, {0.0, 1e-3, true, false});
    s.finish();
  }
  {
    auto f = r.object("faults");
    parse_fault_config(f, out.faults);
  }
  r.finish();
  // Physical checks too, in the same pass; a key that already has a problem is not reported twice.
  config::Problems physical;
  validate_gearbox_config(out, physical, r.pointer());
  for (const auto& x : physical.list()) {
    const auto& have = r.problems().list();
    if (std::none_of(have.begin(), have.end(), [&](const auto& y) { return y.pointer == x.pointer; })) {
      r.problems().add(x.pointer, x.message);
    }
  }
}

void validate_gearbox_config(const GearboxConfig& c, config::Problems& p, const std::string& root) {
  const int np = check_gear_set(c, p, root);
  check_positive(c, p, root);
  check_bearing(c, p, root);
  check_faults(c, p, root, np);
  if (c.simulation.time_step_s > 0 && c.simulation.time_step_s * c.simulation.output_rate_hz > 1.0 + 1e-9) {
    p.add(root + "/simulation/time_step_s", "step longer than the output sample period");
  }
}

GearboxConfig load_gearbox_config(const std::string& path) {
  config::Problems problems;
  const auto doc = config::load_document(path, problems);
  GearboxConfig out;
  if (problems.empty()) {
    ObjectReader r(doc, "", problems);
    parse_gearbox_config(r, out);
  }
  problems.throw_if_any(path);
  return out;
}

}  // namespace torsion::model
