// SPDX-License-Identifier: Apache-2.0
// app::DaemonConfig → PipelineConfig. The document's sections are already typed and validated by
// load_daemon_config (with their owners' parsers), so they are copied as they are.
#include "daemon/app/daemon_config.hpp"
#include "daemon/pipeline/pipeline.hpp"
#include "daemon/pipeline/plugin_loader.hpp"

namespace torsion::daemon::pipeline {

PipelineConfig from_daemon_config(const app::DaemonConfig& cfg) {
  PipelineConfig out;
  out.plugin_dir = cfg.plugin_dir;
  out.data_dir = default_data_dir();
  out.state_dir = cfg.state_dir;
  out.history = cfg.history;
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
    static_cast<app::ChannelProcessing&>(ch) = c;
    ch.pointer = "/channels/" + std::to_string(i);
    ch.name = c.name;
    ch.state_dir = cfg.state_dir;
    ch.source = cfg.sources.size();
    for (std::size_t s = 0; s < cfg.sources.size(); ++s)
      if (cfg.sources[s].name == c.source) ch.source = s;
    ch.source_channel = static_cast<std::uint32_t>(c.source_channel);
    ch.input = c.input == app::ChannelInput::kIas ? ChannelInput::ias : ChannelInput::encoder_ticks;
    ch.window_phase = static_cast<double>(i) / static_cast<double>(cfg.channels.size());
    out.channels.push_back(std::move(ch));
  }
  return out;
}

Pipeline::Pipeline(const app::DaemonConfig& cfg) : Pipeline(from_daemon_config(cfg)) {}

}  // namespace torsion::daemon::pipeline
