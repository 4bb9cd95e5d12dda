// SPDX-License-Identifier: Apache-2.0
#pragma once
// Loading source plugins (libtorsion-source-<name>.so) and owning their handles.
//
// PluginModule: one dlopen()ed module, its entry point resolved and its function table checked
// (ABI version, struct size, every required pointer) before anything else is called. Kept alive by
// shared_ptr for as long as any SourceInstance made from it exists, so the code is never unloaded
// under a running handle.
// SourceInstance: one plugin handle (create ... destroy), with every plugin problem turned into a
// PluginError (start-up) or a status code (hot path). Start-up failures carry full context:
// module path, plugin name, status, last_error and the plugin's own per-key problems.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "source/plugin.hpp"
#include "source/source_api.h"

namespace torsion::daemon::pipeline {

// A plugin that cannot be used. `problems` holds its option problems (pointers already prefixed).
class PluginError : public std::runtime_error {
 public:
  PluginError(const std::string& what, std::vector<config::Problem> problems = {})
      : std::runtime_error(what), problems_(std::move(problems)) {}
  [[nodiscard]] const std::vector<config::Problem>& problems() const noexcept { return problems_; }

 private:
  std::vector<config::Problem> problems_;
};

// The plugin directory when the config names none: the build tree's plugin dir if this executable
// lives inside the build tree (TORSION_BINARY_DIR), else the installed one.
[[nodiscard]] std::string default_plugin_dir();
// Where shipped data lives (configs/paper-gearbox.json etc.): the source tree for build-tree
// binaries, else the installed data dir (share/torsion). Plugins get it as host->data_dir.
[[nodiscard]] std::string default_data_dir();
// "<dir>/libtorsion-source-<name>.so"
[[nodiscard]] std::string plugin_path(const std::string& dir, const std::string& name);

class PluginModule {
 public:
  // dlopen(RTLD_NOW | RTLD_LOCAL) + entry point + table checks. Throws PluginError.
  static std::shared_ptr<PluginModule> load(const std::string& dir, const std::string& name);
  ~PluginModule();
  PluginModule(const PluginModule&) = delete;
  PluginModule& operator=(const PluginModule&) = delete;

  [[nodiscard]] const torsion_source_api& api() const noexcept { return *api_; }
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  // Leak the module on destruction (dlclose skipped): used when a plugin thread may still run code
  // of the module (a read() that never returned).
  void pin() noexcept { pinned_ = true; }

 private:
  PluginModule() = default;
  void* dl_ = nullptr;
  const torsion_source_api* api_ = nullptr;
  std::string path_;
  std::string name_;
  bool pinned_ = false;
};

class SourceInstance {
 public:
  // create(): options are serialised to JSON; the plugin's problems come back with
  // `options_pointer` prefixed (e.g. "/sources/0/options/seed"). Throws PluginError.
  SourceInstance(std::shared_ptr<PluginModule> module, const std::string& source_name,
                 const nlohmann::json& options, const std::string& options_pointer,
                 const std::string& data_dir = "");
  ~SourceInstance();  // destroy()
  SourceInstance(const SourceInstance&) = delete;
  SourceInstance& operator=(const SourceInstance&) = delete;

  // The channels the plugin declared (channel_info), in index order; at least one.
  [[nodiscard]] const std::vector<source::ChannelInfo>& channels() const noexcept { return channels_; }
  [[nodiscard]] PluginModule& module() noexcept { return *module_; }
  [[nodiscard]] const std::string& source_name() const noexcept { return source_name_; }

  // Thin pass-throughs (status codes of source_api.h); never throw.
  std::int32_t start() noexcept { return module_->api().start(handle_); }
  std::int32_t read(torsion_sample* out, std::size_t capacity, std::size_t& count, std::uint32_t timeout_ms) noexcept {
    return module_->api().read(handle_, out, capacity, &count, timeout_ms);
  }
  std::int32_t stop() noexcept { return module_->api().stop(handle_); }
  std::int32_t stats(torsion_source_stats& out) const noexcept;
  [[nodiscard]] std::string last_error() const;
  // Skip destroy() and dlclose (the plugin is wedged inside one of its calls).
  void abandon() noexcept;

  // The log sink the plugin's log callback writes to (spdlog, "plugin <source>: ...").
  static void log_callback(void* user, std::int32_t level, const char* message) noexcept;

 private:
  static void error_callback(void* user, const char* pointer, const char* message) noexcept;

  std::shared_ptr<PluginModule> module_;
  std::string source_name_;
  std::string data_dir_;
  torsion_source_host host_{};
  torsion_source_handle* handle_ = nullptr;
  std::vector<source::ChannelInfo> channels_;
  std::vector<config::Problem> problems_;
  std::string options_pointer_;
  bool abandoned_ = false;
};

}  // namespace torsion::daemon::pipeline
