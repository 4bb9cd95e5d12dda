// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/plugin_check.hpp"

#include <exception>
#include <string>

#include "daemon/pipeline/plugin_loader.hpp"

namespace torsion::daemon::app {

void check_plugins(const DaemonConfig& cfg, config::Problems& problems) {
  namespace pl = torsion::daemon::pipeline;
  const std::string dir = cfg.plugin_dir.empty() ? pl::default_plugin_dir() : cfg.plugin_dir;
  const std::string data_dir = pl::default_data_dir();
  for (std::size_t i = 0; i < cfg.sources.size(); ++i) {
    const SourceConfig& s = cfg.sources[i];
    if (!is_valid_plugin_name(s.plugin)) continue;
    const std::string at = "/sources/" + std::to_string(i);
    try {
      auto module = pl::PluginModule::load(dir, s.plugin);
      pl::SourceInstance instance(module, s.name, s.options, at + "/options", data_dir);
    } catch (const pl::PluginError& e) {
      if (e.problems().empty()) {
        problems.add(at + "/plugin", e.what());
      } else {
        for (const auto& p : e.problems()) problems.add(p.pointer, p.message);
      }
    } catch (const std::exception& e) {
      problems.add(at + "/plugin", std::string("plugin \"") + s.plugin + "\" failed: " + e.what());
    }
  }
}

}  // namespace torsion::daemon::app
