// SPDX-License-Identifier: Apache-2.0
#pragma once
// Logging for torsiond: one spdlog logger, installed as spdlog's default so every part of the
// daemon (`spdlog::info(...)`) goes to the same place.
//
// - In a terminal or under any other supervisor: stderr, "2026-12-13 15:20:01.123 [info] text".
// - Under systemd (JOURNAL_STREAM names our stderr): straight to the journal with
//   sd_journal_send(), PRIORITY set from the level and SYSLOG_IDENTIFIER=torsiond. No timestamp
//   or level in the text: the journal records both, so nothing is printed twice.
// Never log from a per-sample path: count there, and let the status period report the counts.

#include <memory>
#include <string>
#include <string_view>

#include <spdlog/logger.h>

#include "daemon/app/daemon_config.hpp"

namespace torsion::daemon::app {

enum class LogTarget { kStderr, kJournal };

// True when JOURNAL_STREAM is set and names the device:inode of our stderr (systemd's rule, so a
// child process that inherited the variable but not the stream still logs to stderr).
[[nodiscard]] bool stderr_is_journal() noexcept;

// Creates the logger for `target`, makes it spdlog's default and returns it.
std::shared_ptr<spdlog::logger> setup_logging(LogTarget target, LogLevel level);

// Changes the level of the default logger (config reload, CLI).
void set_log_level(LogLevel level);

// Control characters (< 0x20, DEL) as \n, \t, \r or \xNN, so that a config string cannot start
// a forged log line or send escape sequences to a terminal. Other bytes (UTF-8) pass unchanged.
[[nodiscard]] std::string escape_control(std::string_view text);
// A sink that escapes every message's control characters, then hands it to `inner`.
[[nodiscard]] spdlog::sink_ptr escaping_sink(spdlog::sink_ptr inner);

}  // namespace torsion::daemon::app
