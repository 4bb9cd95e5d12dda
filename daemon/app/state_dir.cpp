// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/state_dir.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <vector>

#include <spdlog/spdlog.h>

#include "daemon/app/exit_codes.hpp"
#include "daemon/pipeline/baseline_store.hpp"

namespace torsion::daemon::app {
namespace {

// The pid in the pid file if that process exists and is a torsiond (a stale file after a crash
// may name an unrelated process that must not get SIGHUP), else 0.
pid_t running_daemon(const std::string& state_dir) {
  std::ifstream in(pid_file_path(state_dir));
  long pid = 0;
  if (!(in >> pid) || pid <= 0) return 0;
  std::ifstream comm("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  if (!(comm >> name) || name != "torsiond") return 0;
  return static_cast<pid_t>(pid);
}

}  // namespace

std::string pid_file_path(const std::string& state_dir) { return state_dir + "/torsiond.pid"; }

void write_pid_file(const std::string& state_dir) {
  if (state_dir.empty()) return;
  if (::mkdir(state_dir.c_str(), 0700) != 0 && errno != EEXIST)
    spdlog::error("state_dir {}: cannot create: {}; baselines will not persist", state_dir, std::strerror(errno));
  try {
    pipeline::write_file_atomic(pid_file_path(state_dir), std::to_string(::getpid()) + "\n");
  } catch (const std::exception& e) {
    spdlog::error("pid file not written ({}); torsiond --reteach cannot signal this daemon", e.what());
  }
}

void remove_pid_file(const std::string& state_dir) noexcept {
  if (!state_dir.empty()) ::unlink(pid_file_path(state_dir).c_str());
}

int run_reteach(const std::string& channel, const std::string& config_path, std::ostream& out, std::ostream& err) {
  DaemonConfig cfg;
  try {
    cfg = load_daemon_config(config_path);
  } catch (const config::ConfigError& e) {
    err << e.what() << "\n";
    return kExitConfigError;
  }
  const ChannelConfig* known = nullptr;
  for (const auto& c : cfg.channels)
    if (c.name == channel) known = &c;
  if (known == nullptr) {
    err << config_path << ": no channel named \"" << channel << "\"\n";
    return kExitConfigError;
  }
  const std::string dir = cfg.state_dir.empty() ? kDefaultStateDir : cfg.state_dir;
  try {
    pipeline::write_file_atomic(dir + "/reteach-" + channel, "torsiond --reteach\n");
  } catch (const std::exception& e) {
    err << "cannot request a re-teach: " << e.what() << "\n";
    return kExitRuntimeFailure;
  }
  // Every speed band's baseline (the one file without bands).
  std::vector<std::string> files;
  for (const auto& band : known->diagnosis.speed_bands) files.push_back(pipeline::baseline_path(dir, channel, band.name));
  if (files.empty()) files.push_back(pipeline::baseline_path(dir, channel));
  for (const auto& baseline : files) {
    if (::unlink(baseline.c_str()) != 0 && errno != ENOENT) {
      err << "cannot remove " << baseline << ": " << std::strerror(errno) << "\n";
      return kExitRuntimeFailure;
    }
  }
  const pid_t pid = running_daemon(dir);
  if (pid == 0) {
    out << "channel " << channel << ": baseline removed; no running torsiond (" << pid_file_path(dir)
        << "), it teaches in at the next start\n";
    return kExitOk;
  }
  if (::kill(pid, SIGHUP) != 0) {
    err << "cannot signal torsiond (pid " << pid << "): " << std::strerror(errno) << "\n";
    return kExitRuntimeFailure;
  }
  out << "channel " << channel << ": baseline removed; torsiond (pid " << pid << ") reloads and teaches it in\n";
  return kExitOk;
}

}  // namespace torsion::daemon::app
