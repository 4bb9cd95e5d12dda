// SPDX-License-Identifier: Apache-2.0
#pragma once
// --check-config's second stage: every source's plugin is loaded and an instance is created from
// its options — exactly what the daemon does at start-up, without starting acquisition — so the
// plugin's own option problems come out with their pointers (/sources/N/options/...), and a
// plugin that cannot be loaded is reported at /sources/N/plugin. The instance is destroyed again
// at once. A plugin may open its device to validate it (source_api.h, CONFIGURED state): on a
// machine without the device, `--check-config --skip-plugins` checks the document alone.

#include "config/json_reader.hpp"
#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

// Appends every plugin problem of `cfg`'s sources to `problems`. Sources whose `plugin` is not a
// valid name (already reported by the document check) are skipped.
void check_plugins(const DaemonConfig& cfg, config::Problems& problems);

}  // namespace torsion::daemon::app
