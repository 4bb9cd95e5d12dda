// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon's configuration document (configs/torsiond.json), typed.
//
// load_daemon_config() reads the whole document in one pass and throws config::ConfigError listing
// every problem it found (unknown keys, wrong types, out-of-range values, missing required keys,
// and the cross-checks below), each with its JSON pointer. Sub-sections owned by other parts are
// parsed by those parts' parse functions, so their problems come out in the same list:
//   /channels/N/encoder    encoder::parse_encoder_config
//   /channels/N/ring       io::parse_ring_config
//   /channels/N/window     io::parse_window_config
//   /channels/N/machine    diag::parse_machine_config
//   /channels/N/chain      diag::parse_chain_params
//   /channels/N/diagnosis  diag::parse_health_params
//   /dds                   dds::parse_dds_config
//   /history               history::parse_history_config
// Plugin `options` stay raw JSON: the plugin validates them when it is loaded.
//
// Cross-checks: source names unique; channel names unique; a channel's `source` names a source.
// Every key is documented in docs/configuration.md.

#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/json_reader.hpp"
#include "daemon/app/channel_processing.hpp"
#include "daemon/dds/dds_config.hpp"
#include "daemon/history/history_config.hpp"

namespace torsion::daemon::app {

enum class LogLevel { kTrace, kDebug, kInfo, kWarn, kError, kCritical, kOff };

// "trace" ... "off"; the names accepted by `log_level` and `--log-level`.
[[nodiscard]] const char* to_string(LogLevel level) noexcept;
[[nodiscard]] bool parse_log_level(const std::string& text, LogLevel& out) noexcept;

// What a channel's source delivers on `source_channel`.
enum class ChannelInput {
  kEncoderTicks,  // counter-card edge tick counts: IAS is computed from them (eq. 40)
  kIas,           // instantaneous angular speed samples [rad/s], already computed
};

[[nodiscard]] const char* to_string(ChannelInput input) noexcept;

// Limits that keep names usable as thread names, DDS keys and file-name parts.
inline constexpr std::size_t kMaxNameLength = 32;
inline constexpr std::size_t kMaxSources = 64;
inline constexpr std::size_t kMaxChannels = 64;
inline constexpr int kMaxSourceChannel = 255;

// The name rules above, for code that must skip entries the document check already refused.
[[nodiscard]] bool is_valid_name(const std::string& name) noexcept;         // [A-Za-z0-9_-]{1,32}
[[nodiscard]] bool is_valid_plugin_name(const std::string& name) noexcept;  // [a-z0-9_]{1,32}

struct SourceConfig {
  std::string name;    // unique; [A-Za-z0-9_-], 1..32 characters
  std::string plugin;  // loads libtorsion-source-<plugin>.so; [a-z0-9_], 1..32 characters
  nlohmann::json options = nlohmann::json::object();  // validated by the plugin
};

struct ChannelConfig : ChannelProcessing {
  std::string name;    // unique; [A-Za-z0-9_-], 1..32 characters
  std::string source;  // the SourceConfig::name it reads
  int source_channel = 0;
  ChannelInput input = ChannelInput::kEncoderTicks;
};

struct DaemonConfig {
  LogLevel log_level = LogLevel::kInfo;
  std::string plugin_dir;         // "" = the build tree's plugins when run from it, else the installed ones
  double status_period_s = 1.0;   // Status publication and counter logging period
  double watchdog_stall_s = 10.0; // no pipeline progress for this long: stop petting the watchdog
  std::string state_dir;          // taught baselines + pid file; default $STATE_DIRECTORY, "" = none
  std::vector<SourceConfig> sources;
  std::vector<ChannelConfig> channels;
  dds::DdsConfig dds;
  history::HistoryConfig history;  // the trend history in state_dir (docs/history.md)

  std::string path;  // the file it was loaded from ("" when parsed from a string)

  [[nodiscard]] const SourceConfig* find_source(const std::string& name) const noexcept;
};

// Parses a whole document, appending every problem to `problems` (never throws on bad content).
DaemonConfig parse_daemon_config(const nlohmann::json& document, config::Problems& problems);

// Reads, parses and validates `path`; throws config::ConfigError (source = path) with every problem.
DaemonConfig load_daemon_config(const std::string& path);

// Validates only; returns the problems (empty when the file is valid). Used by --check-config.
config::Problems check_daemon_config(const std::string& path);

}  // namespace torsion::daemon::app
