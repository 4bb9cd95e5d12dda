// SPDX-License-Identifier: Apache-2.0
#include "signal/signal_meta.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <nlohmann/json.hpp>

namespace torsion::signal {

void parse_signal_meta(config::ObjectReader& r, SignalMeta& out) {
  r.optional("signal", out.signal);
  r.optional("quantity", out.quantity);
  r.optional("unit", out.unit);
  r.optional("note", out.note);
  r.required("sample_rate_hz", out.sample_rate_hz, config::Range::positive());
  diag::read_machine_fields(r, out.machine);
  if (const nlohmann::json* f = r.raw("fault_frequencies_hz")) {
    config::ObjectReader fr(*f, r.pointer_of("fault_frequencies_hz"), r.problems());
    if (fr.valid()) {
      for (auto it = f->begin(); it != f->end(); ++it) {
        double hz = 0;
        fr.required(it.key(), hz, config::Range::non_negative());
        out.fault_frequencies_hz[it.key()] = hz;
      }
    }
  }
  r.finish();
}

SignalMeta load_signal_meta(const std::string& path) {
  config::Problems problems;
  const nlohmann::json doc = config::load_document(path, problems);
  SignalMeta meta;
  if (problems.empty()) {
    config::ObjectReader r(doc, "", problems);
    parse_signal_meta(r, meta);
  }
  problems.throw_if_any(path);
  return meta;
}

std::string default_sidecar_path(const std::string& signal_path) {
  std::filesystem::path p(signal_path);
  p.replace_extension(".json");
  return p.string();
}

std::string to_json_text(const SignalMeta& m) {
  nlohmann::ordered_json j;
  if (!m.signal.empty()) j["signal"] = m.signal;
  if (!m.quantity.empty()) j["quantity"] = m.quantity;
  if (!m.unit.empty()) j["unit"] = m.unit;
  j["sample_rate_hz"] = m.sample_rate_hz;
  j["shaft_speed_hz"] = m.machine.shaft_speed_hz;
  j["rotating_race"] = diag::to_string(m.machine.rotating_race);
  nlohmann::ordered_json b;
  b["rolling_elements"] = m.machine.bearing.rolling_elements;
  b["element_diameter_m"] = m.machine.bearing.element_diameter_m;
  b["pitch_diameter_m"] = m.machine.bearing.pitch_diameter_m;
  b["contact_angle_deg"] = m.machine.bearing.contact_angle_rad * 180.0 / std::numbers::pi;
  if (!m.machine.designation.empty()) b["designation"] = m.machine.designation;
  j["bearing"] = b;
  if (m.machine.has_gearbox) {
    const auto& g = m.machine.gearbox;
    nlohmann::ordered_json gj;
    gj["sun_teeth"] = g.teeth.sun;
    gj["planet_teeth"] = g.teeth.planet;
    gj["ring_teeth"] = g.teeth.ring;
    gj["planets"] = g.planets;
    if (g.carrier_speed_hz > 0) gj["carrier_speed_hz"] = g.carrier_speed_hz;
    j["gearbox"] = gj;
  }
  if (!m.fault_frequencies_hz.empty()) {
    nlohmann::ordered_json fj;
    for (const auto& [name, hz] : m.fault_frequencies_hz) fj[name] = hz;
    j["fault_frequencies_hz"] = fj;
  }
  if (!m.note.empty()) j["note"] = m.note;
  return j.dump(1);
}

}  // namespace torsion::signal
