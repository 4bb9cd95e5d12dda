// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsiond's command line (CLI11).
//
//   torsiond [--config FILE] [--log-level LEVEL]   run the daemon
//   torsiond --check-config FILE [--skip-plugins] validate FILE, print every problem, exit 0 or 2
//   torsiond --reteach CHANNEL [--config FILE]    forget CHANNEL's baseline, make the daemon teach in
//   torsiond --help | --version

#include <optional>
#include <ostream>
#include <string>

#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

struct CliOptions {
  std::string config_path;                 // --config (default: kDefaultConfigPath)
  std::optional<LogLevel> log_level;       // --log-level: overrides the config's log_level
  std::optional<std::string> check_config; // --check-config FILE
  bool skip_plugins = false;               // --skip-plugins: --check-config checks the document only
  std::optional<std::string> reteach;      // --reteach CHANNEL: re-teach one channel (state_dir.hpp)
};

// The compiled-in default for --config: <sysconfdir>/torsion/torsiond.json (/etc/... for /usr).
[[nodiscard]] const char* default_config_path() noexcept;
// "torsiond 0.1.0", then the parts and the typed config sections (every build has all of them).
[[nodiscard]] std::string version_text();

// Parses the command line. Returns an exit status when the program must stop now (--help and
// --version: 0 after printing to `out`; usage errors: 2 after printing to `err`), else nullopt.
std::optional<int> parse_cli(int argc, const char* const* argv, CliOptions& options, std::ostream& out,
                             std::ostream& err);

// --check-config: checks the document (every key, type, range, cross-reference), then — unless
// `skip_plugins` — loads each source's plugin and lets it validate its options (plugin_check.hpp).
// Prints "FILE: /pointer: message" per problem to `err` and returns 2, or "FILE: valid" to `out`
// and returns 0.
int run_check_config(const std::string& path, bool skip_plugins, std::ostream& out, std::ostream& err);

}  // namespace torsion::daemon::app
