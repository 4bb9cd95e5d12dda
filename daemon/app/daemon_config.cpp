// SPDX-License-Identifier: Apache-2.0
#include "daemon/app/daemon_config.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <map>
#include <string_view>
#include <utility>

namespace torsion::daemon::app {

using config::ObjectReader;
using config::Problems;
using config::Range;
using nlohmann::json;

namespace {

constexpr std::pair<std::string_view, LogLevel> kLogLevels[] = {
    {"trace", LogLevel::kTrace}, {"debug", LogLevel::kDebug},       {"info", LogLevel::kInfo},
    {"warn", LogLevel::kWarn},   {"error", LogLevel::kError},       {"critical", LogLevel::kCritical},
    {"off", LogLevel::kOff},
};

// Names become thread names, DDS instance keys and log fields: keep them plain.
bool is_name_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_' || c == '-';
}
// Plugin names become part of a file name (libtorsion-source-<plugin>.so): no path characters.
bool is_plugin_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
}

template <class Pred>
void check_identifier(ObjectReader& r, const char* key, const std::string& value, Pred ok_char,
                      const char* charset) {
  if (!r.has(key)) return;  // missing: already reported as a required key
  if (value.empty() || value.size() > kMaxNameLength ||
      !std::all_of(value.begin(), value.end(), ok_char)) {
    r.report(key, std::string("expected 1..") + std::to_string(kMaxNameLength) + " characters of " +
                      charset + ", got \"" + value + "\"");
  }
}

// A sub-section owned by another part: `parse` (the owner's parse function) reads the nested
// object and calls finish() itself, so its problems carry their full pointers.
template <class T>
void read_section(ObjectReader& parent, const char* key, T& out, void (*parse)(ObjectReader&, T&)) {
  ObjectReader r = parent.object(key);
  if (!r.valid()) return;  // not an object: already reported
  parse(r, out);
}

void read_source(const json& value, const std::string& pointer, Problems& problems, SourceConfig& out) {
  ObjectReader r(value, pointer, problems);
  r.required("name", out.name);
  check_identifier(r, "name", out.name, is_name_char, "[A-Za-z0-9_-]");
  r.required("plugin", out.plugin);
  check_identifier(r, "plugin", out.plugin, is_plugin_char, "[a-z0-9_]");
  if (const json* options = r.raw("options")) {
    if (options->is_object()) {
      out.options = *options;
    } else {
      r.report("options", "expected an object, got " + config::describe_value(*options));
    }
  }
  r.finish();
}

void read_channel(const json& value, const std::string& pointer, Problems& problems, ChannelConfig& out) {
  ObjectReader r(value, pointer, problems);
  r.required("name", out.name);
  check_identifier(r, "name", out.name, is_name_char, "[A-Za-z0-9_-]");
  r.required("source", out.source);
  r.optional("source_channel", out.source_channel, Range::closed(0, kMaxSourceChannel));
  r.optional_enum("input", out.input,
                  {{"encoder_ticks", ChannelInput::kEncoderTicks}, {"ias", ChannelInput::kIas}});
  read_section(r, "encoder", out.encoder, encoder::parse_encoder_config);
  read_section(r, "ring", out.ring, io::parse_ring_config);
  read_section(r, "window", out.window, io::parse_window_config);
  read_section(r, "machine", out.machine, diag::parse_machine_config);
  read_section(r, "chain", out.chain, diag::parse_chain_params);
  read_section(r, "diagnosis", out.diagnosis, diag::parse_health_params);
  // As written (parsed above): a persisted baseline records them and is refused when they change.
  if (value.is_object()) {
    if (const auto it = value.find("machine"); it != value.end()) out.machine_doc = *it;
    if (const auto it = value.find("chain"); it != value.end()) out.chain_doc = *it;
  }
  r.finish();
}

// Reads a required, non-empty array of objects with at most `max` elements.
template <class T, class ReadOne>
void read_list(ObjectReader& root, const char* key, std::size_t max, std::vector<T>& out, ReadOne read_one) {
  const json* list = root.array(key, true);
  if (list == nullptr) return;
  if (list->empty()) root.report(key, "expected at least one element");
  if (list->size() > max)
    root.report(key, "expected at most " + std::to_string(max) + " elements, got " + std::to_string(list->size()));
  out.resize(list->size());
  for (std::size_t i = 0; i < list->size(); ++i)
    read_one((*list)[i], root.pointer_of(key) + "/" + std::to_string(i), root.problems(), out[i]);
}

void cross_check(const DaemonConfig& cfg, Problems& problems) {
  std::map<std::string, std::size_t> source_index;
  for (std::size_t i = 0; i < cfg.sources.size(); ++i) {
    const auto& name = cfg.sources[i].name;
    if (name.empty()) continue;
    auto [it, inserted] = source_index.emplace(name, i);
    if (!inserted)
      problems.add("/sources/" + std::to_string(i) + "/name",
                   "duplicate source name \"" + name + "\" (also /sources/" + std::to_string(it->second) + ")");
  }
  std::map<std::string, std::size_t> channel_index;
  for (std::size_t i = 0; i < cfg.channels.size(); ++i) {
    const auto& ch = cfg.channels[i];
    const std::string at = "/channels/" + std::to_string(i);
    if (!ch.name.empty()) {
      auto [it, inserted] = channel_index.emplace(ch.name, i);
      if (!inserted)
        problems.add(at + "/name", "duplicate channel name \"" + ch.name + "\" (also /channels/" +
                                       std::to_string(it->second) + ")");
    }
    if (!ch.source.empty() && source_index.count(ch.source) == 0) {
      std::string known;
      for (const auto& [name, index] : source_index) known += (known.empty() ? "" : ", ") + ("\"" + name + "\"");
      problems.add(at + "/source", "no source named \"" + ch.source + "\" (sources: " +
                                       (known.empty() ? std::string("none") : known) + ")");
    }
  }
}

}  // namespace

bool is_valid_name(const std::string& name) noexcept {
  return !name.empty() && name.size() <= kMaxNameLength && std::all_of(name.begin(), name.end(), is_name_char);
}

bool is_valid_plugin_name(const std::string& name) noexcept {
  return !name.empty() && name.size() <= kMaxNameLength && std::all_of(name.begin(), name.end(), is_plugin_char);
}

const char* to_string(LogLevel level) noexcept {
  for (const auto& [name, value] : kLogLevels)
    if (value == level) return name.data();
  return "info";
}

bool parse_log_level(const std::string& text, LogLevel& out) noexcept {
  for (const auto& [name, value] : kLogLevels) {
    if (name == text) {
      out = value;
      return true;
    }
  }
  return false;
}

const char* to_string(ChannelInput input) noexcept {
  return input == ChannelInput::kIas ? "ias" : "encoder_ticks";
}

const SourceConfig* DaemonConfig::find_source(const std::string& name) const noexcept {
  for (const auto& s : sources)
    if (s.name == name) return &s;
  return nullptr;
}

DaemonConfig parse_daemon_config(const json& document, Problems& problems) {
  DaemonConfig cfg;
  ObjectReader root(document, "", problems);
  root.optional_enum("log_level", cfg.log_level,
                     {{"trace", LogLevel::kTrace},
                      {"debug", LogLevel::kDebug},
                      {"info", LogLevel::kInfo},
                      {"warn", LogLevel::kWarn},
                      {"error", LogLevel::kError},
                      {"critical", LogLevel::kCritical},
                      {"off", LogLevel::kOff}});
  root.optional("plugin_dir", cfg.plugin_dir);
  root.optional("status_period_s", cfg.status_period_s, Range::closed(0.1, 3600.0));
  root.optional("watchdog_stall_s", cfg.watchdog_stall_s, Range::closed(1.0, 3600.0));
  // systemd's StateDirectory= sets STATE_DIRECTORY; without either there is no persistence.
  // It may list several directories, ':'-separated; ours is the first.
  if (const char* env = std::getenv("STATE_DIRECTORY"); env != nullptr)
    cfg.state_dir = std::string(env).substr(0, std::string_view(env).find(':'));
  root.optional("state_dir", cfg.state_dir);
  read_list(root, "sources", kMaxSources, cfg.sources, read_source);
  read_list(root, "channels", kMaxChannels, cfg.channels, read_channel);
  read_section(root, "dds", cfg.dds, dds::parse_dds_config);
  read_section(root, "history", cfg.history, history::parse_history_config);
  root.finish();
  if (root.valid()) cross_check(cfg, problems);
  return cfg;
}

config::Problems check_daemon_config(const std::string& path) {
  Problems problems;
  const json document = config::load_document(path, problems);
  if (problems.empty()) (void)parse_daemon_config(document, problems);
  return problems;
}

DaemonConfig load_daemon_config(const std::string& path) {
  Problems problems;
  const json document = config::load_document(path, problems);
  DaemonConfig cfg;
  if (problems.empty()) cfg = parse_daemon_config(document, problems);
  problems.throw_if_any(path);
  cfg.path = path;
  return cfg;
}

}  // namespace torsion::daemon::app
