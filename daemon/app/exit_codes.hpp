// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsiond's exit status (docs/operations.md). The unit sets RestartPreventExitStatus=2: a bad
// config or command line is not fixed by restarting, so systemd does not loop on it.

namespace torsion::daemon::app {

inline constexpr int kExitOk = 0;             // stopped on SIGTERM/SIGINT; --help, --version; valid --check-config
inline constexpr int kExitRuntimeFailure = 1; // a part failed to start or to restart after a reload
inline constexpr int kExitConfigError = 2;    // bad command line, or the config file is unreadable or invalid

}  // namespace torsion::daemon::app
