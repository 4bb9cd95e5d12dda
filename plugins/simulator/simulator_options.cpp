// SPDX-License-Identifier: Apache-2.0
#include "simulator/simulator_options.hpp"

#include <filesystem>

namespace torsion::plugins::simulator {

void parse_simulator_options(config::ObjectReader& r, SimulatorOptions& out) {
  using config::Range;
  r.optional("gearbox", out.gearbox);
  r.optional_enum("fault", out.fault,
                  {{"config", FaultChoice::config}, {"none", FaultChoice::none}, {"inner", FaultChoice::inner},
                   {"outer", FaultChoice::outer}, {"ball", FaultChoice::ball}, {"slip", FaultChoice::slip}});
  r.optional("planet", out.planet, Range::closed(1, 16));
  std::int64_t seed = static_cast<std::int64_t>(out.seed);
  r.optional("seed", seed, Range::non_negative());
  out.seed = static_cast<std::uint64_t>(seed);
  r.optional_enum("mode", out.mode, {{"realtime", Mode::realtime}, {"free_running", Mode::free_running}});
  r.optional("speed_factor", out.speed_factor, Range::closed(0.01, 1000.0));
  r.optional("loop_s", out.loop_s, Range::closed(0.0, 600.0));
  r.optional("emit_ias", out.emit_ias);
  config::ObjectReader enc = r.object("encoder");
  encoder::parse_encoder_config(enc, out.encoder);
  r.optional("initial_counter", out.initial_counter);
  r.optional("buffer_samples", out.buffer_samples, Range::closed(1024, 1 << 26));
  r.finish();
}

model::GearboxConfig resolve_gearbox(const SimulatorOptions& o, const std::string& data_dir) {
  model::GearboxConfig g;  // defaults are the paper's gearbox
  if (!o.gearbox.empty()) {
    g = model::load_gearbox_config(o.gearbox);
  } else {
    const auto shipped = std::filesystem::path(data_dir) / "configs" / "paper-gearbox.json";
    std::error_code ec;
    if (!data_dir.empty() && std::filesystem::exists(shipped, ec)) g = model::load_gearbox_config(shipped.string());
  }
  switch (o.fault) {
    case FaultChoice::config: break;
    case FaultChoice::none: g.faults = {}; break;
    case FaultChoice::inner: g.faults = {}; g.faults.spalls.push_back(model::default_spall(model::FaultKind::inner_race, o.planet)); break;
    case FaultChoice::outer: g.faults = {}; g.faults.spalls.push_back(model::default_spall(model::FaultKind::outer_race, o.planet)); break;
    case FaultChoice::ball: g.faults = {}; g.faults.spalls.push_back(model::default_spall(model::FaultKind::ball, o.planet)); break;
    case FaultChoice::slip:
      g.faults = {};
      g.faults.slip.model = model::SlipModel::jitter;
      g.faults.slip.planets = {o.planet};
      break;
  }
  return g;
}

}  // namespace torsion::plugins::simulator
