// SPDX-License-Identifier: Apache-2.0
// app::DaemonConfig → PipelineConfig. Compiled with torsiond_config's TORSIOND_HAVE_* definitions
// (linked PUBLIC), so the section types seen here are the ones daemon/app built. A section F kept
// as raw JSON (its owner's parser was not in that build) is parsed here with the owner's parser.
#include <type_traits>

#include "daemon/app/daemon_config.hpp"
#include "daemon/pipeline/pipeline.hpp"
#include "daemon/pipeline/plugin_loader.hpp"

namespace torsion::daemon::pipeline {
namespace {

template <class T, class Parse>
void section(const T& typed, T& out, const std::string& /*pointer*/, config::Problems& /*problems*/, Parse /*parse*/) {
  out = typed;
}

template <class T, class Parse>
void section(const nlohmann::json& raw, T& out, const std::string& pointer, config::Problems& problems, Parse parse) {
  config::ObjectReader r(raw, pointer, problems);
  parse(r, out);
}

}  // namespace

PipelineConfig from_daemon_config(const app::DaemonConfig& cfg) {
  PipelineConfig out;
  config::Problems problems;
  out.plugin_dir = cfg.plugin_dir;
  out.data_dir = default_data_dir();
  for (std::size_t i = 0; i < cfg.sources.size(); ++i) {
    SourceSpec s;
    s.name = cfg.sources[i].name;
    s.plugin = cfg.sources[i].plugin;
    s.options = cfg.sources[i].options;
    s.options_pointer = "/sources/" + std::to_string(i) + "/options";
    out.sources.push_back(std::move(s));
  }
  for (std::size_t i = 0; i < cfg.channels.size(); ++i) {
    const app::ChannelConfig& c = cfg.channels[i];
    ChannelSpec ch;
    ch.pointer = "/channels/" + std::to_string(i);
    ch.name = c.name;
    ch.source = cfg.sources.size();
    for (std::size_t s = 0; s < cfg.sources.size(); ++s)
      if (cfg.sources[s].name == c.source) ch.source = s;
    ch.source_channel = static_cast<std::uint32_t>(c.source_channel);
    ch.input = c.input == app::ChannelInput::kIas ? ChannelInput::ias : ChannelInput::encoder_ticks;
    section(c.encoder, ch.encoder, ch.pointer + "/encoder", problems, &encoder::parse_encoder_config);
    section(c.ring, ch.ring, ch.pointer + "/ring", problems, &io::parse_ring_config);
    section(c.window, ch.window, ch.pointer + "/window", problems, &io::parse_window_config);
    section(c.machine, ch.machine, ch.pointer + "/machine", problems, &diag::parse_machine_config);
    section(c.chain, ch.chain, ch.pointer + "/chain", problems, &diag::parse_chain_params);
    section(c.diagnosis, ch.diagnosis, ch.pointer + "/diagnosis", problems, &diag::parse_health_params);
    out.channels.push_back(std::move(ch));
  }
  problems.throw_if_any(cfg.path.empty() ? "daemon config" : cfg.path);
  return out;
}

Pipeline::Pipeline(const app::DaemonConfig& cfg) : Pipeline(from_daemon_config(cfg)) {}

}  // namespace torsion::daemon::pipeline
