// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsiond's lifecycle (docs/operations.md):
//
//   load + validate config ──► construct + start parts ──► READY=1 ──► main loop ──► STOPPING=1 ──► stop parts
//        │ invalid: exit 2         │ failure: exit 1 (config problems from a plugin: exit 2)
//
// Main loop (this thread, see threads.hpp): waits on the signalfd with a timeout and
//  - pets the watchdog (WATCHDOG=1, every WatchdogSec/2) only while the pipeline's progress
//    counter advanced within watchdog_stall_s; logs once when it stalls and when it recovers;
//  - logs the parts' counters every status_period_s (debug; info once a minute);
//  - SIGTERM/SIGINT: STOPPING=1, stop the parts (the publisher drains the result ring), exit 0;
//  - SIGHUP: RELOADING=1, read the config file again. Invalid: log every problem, keep running
//    with the old config. Valid: stop the parts, start new ones from the new config (if that fails,
//    restart the old config; if that fails too, exit 1), apply its log level; then READY=1.

#include <optional>
#include <string>

#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

class SignalChannel;

struct RunOptions {
  std::string config_path;
  std::optional<LogLevel> log_level_override;  // --log-level: wins over the config, also on reload
};

// Runs the daemon until SIGTERM/SIGINT; returns the exit status (exit_codes.hpp). `signals` must
// have been created before any thread was started.
int run_daemon(const RunOptions& options, SignalChannel& signals);

}  // namespace torsion::daemon::app
