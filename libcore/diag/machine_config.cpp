// SPDX-License-Identifier: Apache-2.0
#include "diag/machine_config.hpp"

#include <cmath>
#include <numbers>

namespace torsion::diag {

using config::ObjectReader;
using config::Range;

const char* to_string(RotatingRace r) noexcept { return r == RotatingRace::inner ? "inner" : "outer"; }

double MachineConfig::nominal_reference_hz() const noexcept {
  if (has_gearbox) {
    if (gearbox.carrier_speed_hz > 0) return gearbox.carrier_speed_hz;
    return shaft_speed_hz * gearbox.teeth.planet / gearbox.teeth.ring;  // eq. 33 inverted
  }
  return shaft_speed_hz;
}

double MachineConfig::race_speed_hz(double reference_hz) const noexcept {
  if (has_gearbox) return reference_hz * gearbox.teeth.ring / gearbox.teeth.planet;  // eq. 33: f_o^c
  return reference_hz;
}

namespace {

void read_bearing(ObjectReader& b, MachineConfig& out) {
  int n = 0;
  b.required("rolling_elements", n, Range::closed(3, 200));
  b.required("element_diameter_m", out.bearing.element_diameter_m, Range::positive());
  b.required("pitch_diameter_m", out.bearing.pitch_diameter_m, Range::positive());
  double alpha_deg = 0.0;
  b.optional("contact_angle_deg", alpha_deg, Range{0.0, 90.0, false, true});
  b.optional("designation", out.designation);
  out.bearing.rolling_elements = n;
  out.bearing.contact_angle_rad = alpha_deg * std::numbers::pi / 180.0;
  if (b.has("element_diameter_m") && b.has("pitch_diameter_m") && out.bearing.element_diameter_m > 0 &&
      out.bearing.element_diameter_m >= out.bearing.pitch_diameter_m) {
    b.report("element_diameter_m", "must be smaller than pitch_diameter_m (" +
                                       std::to_string(out.bearing.pitch_diameter_m) + " m)");
  }
  b.finish();
}

void read_gearbox(ObjectReader& g, MachineConfig& out) {
  GearboxInfo& gb = out.gearbox;
  g.required("sun_teeth", gb.teeth.sun, Range::closed(3, 10000));
  g.required("planet_teeth", gb.teeth.planet, Range::closed(3, 10000));
  g.required("ring_teeth", gb.teeth.ring, Range::closed(3, 10000));
  g.optional("planets", gb.planets, Range::closed(1, 64));
  g.optional("carrier_speed_hz", gb.carrier_speed_hz, Range::positive());
  if (g.has("sun_teeth") && g.has("planet_teeth") && g.has("ring_teeth") &&
      gb.teeth.ring != gb.teeth.sun + 2 * gb.teeth.planet) {
    g.report("ring_teeth", "a single-stage planetary set needs ring = sun + 2 planet (" +
                               std::to_string(gb.teeth.sun + 2 * gb.teeth.planet) + ")");
  }
  g.finish();
}

}  // namespace

void read_machine_fields(ObjectReader& r, MachineConfig& out) {
  r.required_enum("rotating_race", out.rotating_race,
                  {{"inner", RotatingRace::inner}, {"outer", RotatingRace::outer}});
  out.has_gearbox = r.has("gearbox");
  if (out.has_gearbox) {
    ObjectReader g = r.object("gearbox");
    read_gearbox(g, out);
  }
  const bool carrier_given = out.has_gearbox && out.gearbox.carrier_speed_hz > 0;
  if (carrier_given) {
    r.optional("shaft_speed_hz", out.shaft_speed_hz, Range::positive());
  } else {
    r.required("shaft_speed_hz", out.shaft_speed_hz, Range::positive());
  }
  // An absent bearing block is one problem, not one per key inside it.
  const bool has_bearing = r.has("bearing");
  ObjectReader b = r.object("bearing", true);
  if (has_bearing) read_bearing(b, out);

  if (out.has_gearbox) {
    if (r.has("rotating_race") && out.rotating_race != RotatingRace::outer) {
      r.report("rotating_race", "a planet bearing (gearbox block) turns its outer race relative to the carrier: "
                                "expected \"outer\"");
    }
    const double fo_from_carrier = out.race_speed_hz(out.gearbox.carrier_speed_hz);
    if (carrier_given && out.shaft_speed_hz > 0 &&
        std::abs(out.shaft_speed_hz - fo_from_carrier) > 0.01 * fo_from_carrier) {
      r.report("shaft_speed_hz", "disagrees with gearbox.carrier_speed_hz: (Z_r/Z_p) f_c = " +
                                     std::to_string(fo_from_carrier) + " Hz (eq. 33)");
    }
    if (out.shaft_speed_hz <= 0 && carrier_given) out.shaft_speed_hz = fo_from_carrier;
  }
}

void parse_machine_config(ObjectReader& r, MachineConfig& out) {
  read_machine_fields(r, out);
  r.finish();
}

}  // namespace torsion::diag
