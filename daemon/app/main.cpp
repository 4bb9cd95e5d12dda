// SPDX-License-Identifier: Apache-2.0
// torsiond: see lifecycle.hpp for the lifecycle, threads.hpp for the threads and
// docs/operations.md for running it as a service.
#include <exception>
#include <iostream>

#include <spdlog/spdlog.h>

#include "daemon/app/cli.hpp"
#include "daemon/app/exit_codes.hpp"
#include "daemon/app/lifecycle.hpp"
#include "daemon/app/logging.hpp"
#include "daemon/app/signals.hpp"
#include "daemon/app/state_dir.hpp"

int main(int argc, char** argv) {
  namespace app = torsion::daemon::app;
  app::CliOptions cli;
  if (const auto status = app::parse_cli(argc, argv, cli, std::cout, std::cerr)) return *status;
  if (cli.check_config) {
    // Plugins may log while their options are checked: to stderr, warnings and worse only.
    app::setup_logging(app::LogTarget::kStderr, cli.log_level.value_or(app::LogLevel::kWarn));
    return app::run_check_config(*cli.check_config, cli.skip_plugins, std::cout, std::cerr);
  }
  if (cli.reteach) return app::run_reteach(*cli.reteach, cli.config_path, std::cout, std::cerr);
  try {
    app::SignalChannel signals;  // first: every thread started later inherits the blocked mask
    app::setup_logging(app::stderr_is_journal() ? app::LogTarget::kJournal : app::LogTarget::kStderr,
                       cli.log_level.value_or(app::LogLevel::kInfo));
    return app::run_daemon({cli.config_path, cli.log_level}, signals);
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return app::kExitRuntimeFailure;
  }
}
