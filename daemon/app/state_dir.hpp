// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's state directory (DaemonConfig::state_dir): the channels' taught baselines
// (daemon/pipeline/baseline_store.hpp), torsiond.pid, and re-teach requests.
//
// Re-teach (`torsiond --reteach CHANNEL --config FILE`, docs/operations.md): writes the request
// marker reteach-CHANNEL, removes baseline-CHANNEL.json (with speed bands: every band's
// baseline-CHANNEL.BAND.json), and sends SIGHUP to the pid in
// torsiond.pid (only if that process is a torsiond). The reload rebuilds the channels: CHANNEL
// finds no baseline and the marker (logged, shown in Status, published as an Alarm event of kind
// EVENT_RETEACH on its first window), so it teaches in afresh; the other
// channels reload their saved baselines. Without a running daemon the next start teaches in.

#include <ostream>
#include <string>

#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

// StateDirectory=torsion's path, used by --reteach when neither the config nor the environment names one.
inline constexpr const char* kDefaultStateDir = "/var/lib/torsion";

[[nodiscard]] std::string pid_file_path(const std::string& state_dir);

// Creates the directory (0700) if missing and writes torsiond.pid atomically; logs, never throws.
void write_pid_file(const std::string& state_dir);
void remove_pid_file(const std::string& state_dir) noexcept;

// --reteach: see above. Returns an exit status (exit_codes.hpp); messages to out/err.
int run_reteach(const std::string& channel, const std::string& config_path, std::ostream& out, std::ostream& err);

}  // namespace torsion::daemon::app
