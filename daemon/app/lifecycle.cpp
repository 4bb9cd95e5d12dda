// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/lifecycle.hpp"

#include <poll.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <exception>
#include <memory>

#include <spdlog/spdlog.h>

#include "daemon/app/exit_codes.hpp"
#include "daemon/app/logging.hpp"
#include "daemon/app/notify.hpp"
#include "daemon/app/parts.hpp"
#include "daemon/app/progress_watchdog.hpp"
#include "daemon/app/instance_guard.hpp"
#include "daemon/app/signals.hpp"
#include "daemon/app/state_dir.hpp"
#include "daemon/app/threads.hpp"
#include "daemon/dds/dds_config.hpp"

namespace torsion::daemon::app {

namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::duration_cast;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

// The periodic counter line goes to the debug level every status period and to info once per
// this many seconds, so a healthy service writes one line a minute, not one a second.
constexpr std::chrono::seconds kStatusInfoPeriod{60};

nanoseconds seconds_to_ns(double s) {
  return duration_cast<nanoseconds>(std::chrono::duration<double>(s));
}

void log_problems(spdlog::level::level_enum level, const config::ConfigError& e) {
  for (const auto& p : e.problems())
    spdlog::log(level, "{}: {}: {}", e.source(), p.pointer.empty() ? "(document)" : p.pointer, p.message);
}

void log_thread_table() {
  for (const auto& row : kThreadTable)
    spdlog::debug("thread {:<10} x {:<13} {:<16} {}", row.name, row.count, row.owner, row.role);
}

InstanceGuard claim_identity(const DaemonConfig& cfg) {
  return InstanceGuard(cfg.dds.domain_id, cfg.dds.partition, dds::node_name(cfg.dds));
}

bool identity_changes(const DaemonConfig& a, const DaemonConfig& b) {
  return a.dds.domain_id != b.dds.domain_id || a.dds.partition != b.dds.partition ||
         dds::node_name(a.dds) != dds::node_name(b.dds);
}

// Builds and starts the parts; nullptr (and the exit status in `status`) on failure.
std::unique_ptr<Parts> start_parts(const DaemonConfig& cfg, int& status) {
  try {
    auto parts = std::make_unique<Parts>(cfg);
    parts->start();
    status = kExitOk;
    return parts;
  } catch (const config::ConfigError& e) {
    spdlog::error("cannot start: {} problem(s) in {}", e.problems().size(), e.source());
    log_problems(spdlog::level::err, e);
    status = kExitConfigError;
  } catch (const std::exception& e) {
    spdlog::error("cannot start: {}", e.what());
    status = kExitRuntimeFailure;
  }
  return nullptr;
}

class Daemon {
 public:
  Daemon(const RunOptions& options, SignalChannel& signals) : options_(options), signals_(signals) {}

  int run() {
    try {
      cfg_ = load_daemon_config(options_.config_path);
    } catch (const config::ConfigError& e) {
      spdlog::error("invalid configuration: {} problem(s) in {}", e.problems().size(), e.source());
      log_problems(spdlog::level::err, e);
      return kExitConfigError;
    }
    apply_log_level();
    try {
      guard_ = claim_identity(cfg_);  // before the pid file: a second daemon must not overwrite it
    } catch (const std::runtime_error& e) {
      spdlog::error("cannot start: {}", e.what());
      return kExitRuntimeFailure;
    }
    spdlog::info("torsiond starting: config {}, {} source(s), {} channel(s); parts: pipeline and DDS publisher",
                 cfg_.path, cfg_.sources.size(), cfg_.channels.size());
    log_thread_table();
    int status = kExitOk;
    write_pid_file(cfg_.state_dir);  // first: it creates the directory the channels' baselines go to
    parts_ = start_parts(cfg_, status);
    if (!parts_) {
      remove_pid_file(cfg_.state_dir);
      return status;
    }

    reset_watchdog(Clock::now());
    if (const auto timeout = notifier_.watchdog_timeout())
      spdlog::info("systemd watchdog: {} ms, pinged every {} ms while the pipeline progresses (stall limit {} s)",
                   duration_cast<milliseconds>(*timeout).count(), duration_cast<milliseconds>(*timeout / 2).count(),
                   cfg_.watchdog_stall_s);
    notifier_.ready(running_status());
    spdlog::info("torsiond ready");

    const int exit_status = loop();
    remove_pid_file(cfg_.state_dir);
    notifier_.stopping("stopping");
    spdlog::info("stopping");
    const auto t0 = Clock::now();
    parts_.reset();
    spdlog::info("stopped in {} ms", duration_cast<milliseconds>(Clock::now() - t0).count());
    return exit_status;
  }

 private:
  int loop() {
    const auto now0 = Clock::now();
    auto next_status = now0 + seconds_to_ns(cfg_.status_period_s);
    auto next_info = now0 + kStatusInfoPeriod;
    auto next_ping = now0;
    const auto timeout = notifier_.watchdog_timeout();
    const nanoseconds ping_period = timeout ? duration_cast<nanoseconds>(*timeout) / 2 : nanoseconds::max();
    for (;;) {
      const auto now = Clock::now();
      auto wake = std::min(next_status, timeout ? next_ping : next_status);
      const auto wait_ms = std::clamp<long long>(duration_cast<milliseconds>(wake - now).count() + 1, 0, 1000);
      pollfd pfd{signals_.fd(), POLLIN, 0};
      const int r = ::poll(&pfd, 1, static_cast<int>(wait_ms));
      if (r < 0 && errno != EINTR) {
        spdlog::critical("poll on the signal fd failed: {}", std::strerror(errno));
        return kExitRuntimeFailure;
      }
      while (const auto sig = signals_.next()) {
        if (*sig == SIGTERM || *sig == SIGINT) {
          spdlog::info("{} received", *sig == SIGTERM ? "SIGTERM" : "SIGINT");
          return kExitOk;
        }
        if (*sig == SIGHUP) {
          if (!reload()) return kExitRuntimeFailure;
        }
      }
      const auto t = Clock::now();
      const bool healthy = check_progress(t);
      if (timeout && t >= next_ping) {
        if (healthy) notifier_.watchdog();
        next_ping = t + ping_period;
      }
      if (t >= next_status) {
        for (const auto& warning : parts_->drop_warnings()) spdlog::warn("{}", warning);
        const std::string line = parts_->status_line();
        if (t >= next_info) {
          spdlog::info("status: {}", line);
          next_info = t + kStatusInfoPeriod;
        } else {
          spdlog::debug("status: {}", line);
        }
        next_status = t + seconds_to_ns(cfg_.status_period_s);
      }
    }
  }

  // True while the pipeline progresses and no plugin call hangs (progress_watchdog.hpp). Logs the
  // transitions.
  bool check_progress(Clock::time_point now) {
    using Verdict = ProgressWatchdog::Verdict;
    const auto hung_for = parts_->longest_plugin_call();
    const Verdict verdict = watchdog_->judge(parts_->progress(), hung_for, now);
    const bool healthy = verdict == Verdict::progressing;
    if (!healthy && !stalled_) {
      if (verdict == Verdict::plugin_call_hung) {
        spdlog::error("source plugin call has not returned for {:.1f} s (watchdog_stall_s {}): an acquisition "
                      "thread hangs; no more watchdog pings",
                      std::chrono::duration<double>(hung_for).count(), cfg_.watchdog_stall_s);
        notifier_.status("stalled: a source plugin call does not return");
      } else {
        spdlog::error("pipeline stalled: no progress for {:.1f} s (watchdog_stall_s {}); no more watchdog pings",
                      std::chrono::duration<double>(watchdog_->since_advance(now)).count(), cfg_.watchdog_stall_s);
        notifier_.status("stalled: no pipeline progress");
      }
    } else if (healthy && stalled_) {
      spdlog::warn("pipeline progresses again; watchdog pings resume");
      notifier_.status(running_status());
    }
    stalled_ = !healthy;
    return healthy;
  }

  // SIGHUP. Returns false when the daemon cannot continue (no config could be started).
  bool reload() {
    spdlog::info("SIGHUP: reloading {}", options_.config_path);
    notifier_.reloading("reloading " + options_.config_path);
    DaemonConfig next;
    try {
      next = load_daemon_config(options_.config_path);
    } catch (const config::ConfigError& e) {
      spdlog::error("reload refused, keeping the running configuration: {} problem(s) in {}",
                    e.problems().size(), e.source());
      log_problems(spdlog::level::err, e);
      notifier_.ready(running_status() + " (last reload refused: invalid config)");
      return true;
    }
    InstanceGuard next_guard;
    if (identity_changes(cfg_, next)) {
      try {
        next_guard = claim_identity(next);
      } catch (const std::runtime_error& e) {
        spdlog::error("reload refused, keeping the running configuration: {}", e.what());
        notifier_.ready(running_status() + " (last reload refused: DDS identity taken)");
        return true;
      }
    }
    parts_.reset();  // stops: the new parts may need the same devices
    int status = kExitOk;
    parts_ = start_parts(next, status);
    if (parts_) {
      if (next.state_dir != cfg_.state_dir) {
        remove_pid_file(cfg_.state_dir);
        write_pid_file(next.state_dir);
      }
      cfg_ = std::move(next);
      if (next_guard.held()) guard_ = std::move(next_guard);
      apply_log_level();
      spdlog::info("reloaded: {} source(s), {} channel(s)", cfg_.sources.size(), cfg_.channels.size());
    } else {
      spdlog::error("the new configuration could not be started; restarting the previous one");
      parts_ = start_parts(cfg_, status);
      if (!parts_) {
        spdlog::critical("the previous configuration could not be restarted either; exiting");
        return false;
      }
    }
    reset_watchdog(Clock::now());
    notifier_.ready(running_status());
    return true;
  }

  void apply_log_level() { set_log_level(options_.log_level_override.value_or(cfg_.log_level)); }

  void reset_watchdog(Clock::time_point now) {
    watchdog_.emplace(seconds_to_ns(cfg_.watchdog_stall_s), parts_ ? parts_->progress() : 0, now);
    stalled_ = false;
  }

  std::string running_status() const {
    return "running: " + std::to_string(cfg_.sources.size()) + " source(s), " +
           std::to_string(cfg_.channels.size()) + " channel(s)";
  }

  const RunOptions& options_;
  SignalChannel& signals_;
  ServiceNotifier notifier_;
  DaemonConfig cfg_;
  InstanceGuard guard_;  // this host's claim on the DDS identity, held for the daemon's life
  std::unique_ptr<Parts> parts_;
  std::optional<ProgressWatchdog> watchdog_;
  bool stalled_ = false;
};

}  // namespace

int run_daemon(const RunOptions& options, SignalChannel& signals) {
  Daemon daemon(options, signals);
  return daemon.run();
}

}  // namespace torsion::daemon::app
