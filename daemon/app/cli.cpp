// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/cli.hpp"

#include <CLI/CLI.hpp>

#include "daemon/app/exit_codes.hpp"
#include "daemon/app/plugin_check.hpp"
#include "daemon/dds/profile_check.hpp"

#ifndef TORSIOND_VERSION
#define TORSIOND_VERSION "unknown"
#endif
#ifndef TORSIOND_DEFAULT_CONFIG
#define TORSIOND_DEFAULT_CONFIG "/etc/torsion/torsiond.json"
#endif

namespace torsion::daemon::app {

const char* default_config_path() noexcept { return TORSIOND_DEFAULT_CONFIG; }

std::string version_text() {
  return std::string("torsiond ") + TORSIOND_VERSION +
         "\nparts: pipeline yes, dds publisher yes"
         "\ntyped config sections: encoder ring window machine chain diagnosis dds";
}

std::optional<int> parse_cli(int argc, const char* const* argv, CliOptions& options, std::ostream& out,
                             std::ostream& err) {
  CLI::App app{"torsiond: planet-bearing fault monitoring from the carrier's torsional vibration.\n"
               "Runs the sources, windows and diagnostic chain of the config and publishes the\n"
               "results as DDS topics. Signals: SIGTERM/SIGINT stop, SIGHUP reloads the config.",
               "torsiond"};
  app.set_version_flag("--version", version_text(), "Print the version and the parts built in, then exit");
  options.config_path = default_config_path();
  app.add_option("-c,--config", options.config_path, "Configuration file (JSON, docs/configuration.md)")
      ->capture_default_str();
  std::string level;
  app.add_option("-l,--log-level", level, "Log level; overrides the config's log_level")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}));
  std::string check;
  auto* check_opt = app.add_option("--check-config", check,
                                   "Validate FILE (the document, then each source's plugin options: the plugin "
                                   "is loaded but not started), print every problem as 'FILE: /pointer: "
                                   "message' and exit 0 (valid) or 2 (invalid)");
  check_opt->type_name("FILE");
  app.add_flag("--skip-plugins", options.skip_plugins,
               "With --check-config: check the document only, load no plugin (their options are not checked)")
      ->needs(check_opt);
  std::string reteach;
  auto* reteach_opt = app.add_option("--reteach", reteach,
                                     "Re-teach CHANNEL: remove its saved baseline from the state directory and "
                                     "make the running daemon (torsiond.pid there) reload, so the channel teaches "
                                     "in afresh (docs/operations.md)");
  reteach_opt->type_name("CHANNEL")->excludes(check_opt);
  app.footer("Exit status: 0 ok, 1 runtime failure, 2 usage or configuration error (docs/operations.md).");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e, out, err);
    return code == 0 ? kExitOk : kExitConfigError;
  }
  if (!level.empty()) {
    LogLevel parsed{};
    if (parse_log_level(level, parsed)) options.log_level = parsed;
  }
  if (check_opt->count() > 0) options.check_config = check;
  if (reteach_opt->count() > 0) options.reteach = reteach;
  return std::nullopt;
}

int run_check_config(const std::string& path, bool skip_plugins, std::ostream& out, std::ostream& err) {
  config::Problems problems;
  const nlohmann::json document = config::load_document(path, problems);
  if (problems.empty()) {
    const DaemonConfig cfg = parse_daemon_config(document, problems);
    if (!skip_plugins) check_plugins(cfg, problems);
    // Cyclone's own verdict on a rig profile (unknown elements, bad values), as start-up would see it.
    if (problems.empty() && cfg.dds.network != "loopback") {
      try {
        for (const auto& p : dds::probe_domain_config(cfg.dds.domain_id, dds::domain_config_string(cfg.dds)))
          problems.add("/dds/network", "profile '" + cfg.dds.network + "': " + p);
      } catch (const std::exception& e) {
        problems.add("/dds/network", e.what());
      }
    }
  }
  if (problems.empty()) {
    out << path << ": valid\n";
    return kExitOk;
  }
  err << problems.format(path);
  err.flush();
  return kExitConfigError;
}

}  // namespace torsion::daemon::app
