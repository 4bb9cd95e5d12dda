// SPDX-License-Identifier: Apache-2.0
#include "simulator/simulator_options.hpp"

#include <net/if.h>

#include <algorithm>
#include <filesystem>

namespace torsion::plugins::simulator {
namespace {

// The "can" object; `emit_ias` decides whether channel 1 exists.
void parse_can_output(config::ObjectReader& r, bool emit_ias, CanOutputOptions& out) {
  using config::Range;
  out.enabled = true;
  r.optional("interface", out.interface);
  r.optional("log", out.log);
  r.optional("deliver", out.deliver);
  r.optional("batch_timeout_ms", out.batch_timeout_ms, Range::closed(0.1, 1000.0));
  r.optional("busy_timeout_ms", out.busy_timeout_ms, Range::closed(0.0, 1000.0));
  r.optional("queue_frames", out.queue_frames, Range::closed(16, 1 << 20));
  if (out.interface.empty() && out.log.empty())
    r.report_here("needs \"interface\" (a SocketCAN interface) or \"log\" (a candump -L file), or both");
  if (out.interface.size() >= IFNAMSIZ)
    r.report("interface", "interface names have at most " + std::to_string(IFNAMSIZ - 1) + " characters");
  const std::string list = r.pointer_of("channels");
  io::parse_can_mapping(r, out.mapping);  // reads "channels", calls r.finish()
  for (std::size_t i = 0; i < out.mapping.channels.size(); ++i) {
    const io::CanChannelMap& m = out.mapping.channels[i];
    const std::string at = list + "/" + std::to_string(i);
    if (m.channel > 1) {
      r.problems().add(at + "/channel", "the simulator has channel 0 (encoder edges) and channel 1 (IAS, with emit_ias)");
    } else if (m.channel == 0 && m.payload != io::CanPayload::ticks) {
      r.problems().add(at + "/payload", "channel 0 carries encoder edges: payload must be \"ticks\"");
    } else if (m.channel == 1 && m.payload == io::CanPayload::ticks) {
      r.problems().add(at + "/payload", "channel 1 carries IAS: payload must be \"ias_f32\" or \"ias_i16\"");
    } else if (m.channel == 1 && !emit_ias) {
      r.problems().add(at + "/channel", "channel 1 (IAS) exists only with \"emit_ias\": true");
    }
  }
}

// "faults": the schedule, exclusive with the one-fault options "fault" and "planet".
void parse_schedule(config::ObjectReader& r, SimulatorOptions& out) {
  if (!r.has("faults")) return;
  for (const char* key : {"fault", "planet"}) {
    if (r.has(key))
      r.report(key, "give either \"fault\"/\"planet\" (one fault from t = 0) or \"faults\" (a schedule), not both");
  }
  out.has_schedule = true;
  const nlohmann::json* v = r.raw("faults");
  model::parse_fault_schedule(*v, r.pointer_of("faults"), r.problems(), out.schedule);
}

// "torque_schedule": steps of the input torque at increasing simulated times.
void parse_torque_schedule(config::ObjectReader& r, std::vector<TorqueStep>& out) {
  const nlohmann::json* list = r.array("torque_schedule");
  if (list == nullptr) return;
  out.assign(list->size(), TorqueStep{});
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string at = r.pointer_of("torque_schedule") + "/" + std::to_string(i);
    config::ObjectReader step((*list)[i], at, r.problems());
    step.required("at_s", out[i].at_s, config::Range::closed(0.0, 1e9));
    step.required("input_torque_n_m", out[i].input_torque_n_m, config::Range::closed(1e-3, 1e5));
    step.finish();
    if (i > 0 && !(out[i].at_s > out[i - 1].at_s)) r.problems().add(at + "/at_s", "expected later than the step before");
  }
}

}  // namespace

bool CanOutputOptions::any_fd() const noexcept {
  for (const auto& m : mapping.channels)
    if (m.fd) return true;
  return false;
}

const io::CanChannelMap* CanOutputOptions::find(std::uint16_t channel) const noexcept {
  for (const auto& m : mapping.channels)
    if (m.channel == channel) return &m;
  return nullptr;
}

void parse_simulator_options(config::ObjectReader& r, SimulatorOptions& out) {
  using config::Range;
  r.optional("gearbox", out.gearbox);
  r.optional_enum("fault", out.fault,
                  {{"config", FaultChoice::config}, {"none", FaultChoice::none}, {"inner", FaultChoice::inner},
                   {"outer", FaultChoice::outer}, {"ball", FaultChoice::ball}, {"slip", FaultChoice::slip}});
  r.optional("planet", out.planet, Range::closed(1, 16));
  parse_schedule(r, out);
  parse_torque_schedule(r, out.torque_schedule);
  std::int64_t seed = static_cast<std::int64_t>(out.seed);
  r.optional("seed", seed, Range::non_negative());
  out.seed = static_cast<std::uint64_t>(seed);
  r.optional_enum("mode", out.mode, {{"realtime", Mode::realtime}, {"free_running", Mode::free_running}});
  r.optional("speed_factor", out.speed_factor, Range::closed(0.01, 1000.0));
  r.optional("loop_s", out.loop_s, Range::closed(0.0, 600.0));
  r.optional("emit_ias", out.emit_ias);
  config::ObjectReader enc = r.object("encoder");
  encoder::parse_encoder_config(enc, out.encoder);
  if (!(enc.valid() && enc.has("edge_jitter_seed"))) out.encoder.edge_jitter_seed = out.seed;  // other seed, other noise
  r.optional("initial_counter", out.initial_counter);
  r.optional("buffer_samples", out.buffer_samples, Range::closed(1024, 1 << 26));
  if (r.has("can")) {
    config::ObjectReader can = r.object("can");
    parse_can_output(can, out.emit_ias, out.can);
  }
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
  // The start-up solve settles on the torque in force at t = 0.
  if (!o.torque_schedule.empty() && o.torque_schedule.front().at_s <= 0)
    g.load.input_torque_n_m = o.torque_schedule.front().input_torque_n_m;
  if (o.has_schedule) {
    g.faults = o.schedule.faults;
    return g;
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

bool check_faults(const SimulatorOptions& o, const model::GearboxConfig& g, config::ObjectReader& r) {
  const std::size_t before = r.problems().size();
  if (o.has_schedule) {
    model::check_fault_schedule(g, o.schedule, r.problems());
    const auto& f = o.schedule.faults;
    const bool timed = f.slip.onset_s > 0 || std::any_of(f.spalls.begin(), f.spalls.end(), [](const auto& s) {
                         return s.onset_s > 0 || s.growth_m_per_s > 0;
                       });
    if (timed && o.loop_s > 0) {
      r.report("loop_s", "replays its first loop_s seconds over and over: a fault with an onset or a growth would "
                         "come back healthy every loop; use 0 with a schedule that develops");
    }
  } else if (o.fault != FaultChoice::config && o.planet > g.planets) {
    r.report("planet", "the gearbox has " + std::to_string(g.planets) + " planets");
  }
  const bool torque_steps =
      std::any_of(o.torque_schedule.begin(), o.torque_schedule.end(), [](const TorqueStep& s) { return s.at_s > 0; });
  if (torque_steps && o.loop_s > 0)
    r.report("loop_s", "replays its first loop_s seconds over and over: a torque step would not take effect; use 0");
  return r.problems().size() == before;
}

}  // namespace torsion::plugins::simulator
