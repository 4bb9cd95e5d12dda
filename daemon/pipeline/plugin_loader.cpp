// SPDX-License-Identifier: Apache-2.0
#include "daemon/pipeline/plugin_loader.hpp"

#include <dlfcn.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <filesystem>
#include <system_error>

#include <spdlog/spdlog.h>

#include "source/plugin.hpp"

#ifndef TORSION_PLUGIN_BUILD_DIR
#error "TORSION_PLUGIN_BUILD_DIR must be defined by daemon/pipeline/CMakeLists.txt"
#endif
#ifndef TORSION_PLUGIN_INSTALL_DIR
#error "TORSION_PLUGIN_INSTALL_DIR must be defined by daemon/pipeline/CMakeLists.txt"
#endif
#if !defined(TORSION_SOURCE_DIR) || !defined(TORSION_DATA_INSTALL_DIR)
#error "TORSION_SOURCE_DIR and TORSION_DATA_INSTALL_DIR must be defined by daemon/pipeline/CMakeLists.txt"
#endif
#ifndef TORSION_BINARY_DIR
#error "TORSION_BINARY_DIR must be defined by daemon/pipeline/CMakeLists.txt"
#endif

namespace torsion::daemon::pipeline {
namespace fs = std::filesystem;

namespace {
fs::path own_executable() {
  std::error_code ec;
  return fs::read_symlink("/proc/self/exe", ec);
}

bool running_from_build_tree() {
  std::error_code ec;
  const fs::path exe = own_executable();
  const fs::path build = fs::weakly_canonical(fs::path(TORSION_BINARY_DIR), ec);
  if (!exe.empty() && !build.empty()) {
    const std::string e = exe.string();
    const std::string b = build.string() + "/";
    return e.compare(0, b.size(), b) == 0;
  }
  return false;
}

// `rel` from the running binary's folder when that folder exists (an install under another
// prefix than the configured one), else the configured absolute path.
std::string installed_dir(const char* rel, const char* configured) {
  const fs::path exe = own_executable();
  if (exe.empty()) return configured;
  const fs::path dir = (exe.parent_path() / rel).lexically_normal();
  std::error_code ec;
  return fs::is_directory(dir, ec) ? dir.string() : std::string(configured);
}
}  // namespace

std::string default_plugin_dir() {
  return running_from_build_tree() ? TORSION_PLUGIN_BUILD_DIR
                                   : installed_dir(TORSION_PLUGIN_REL_TO_BIN, TORSION_PLUGIN_INSTALL_DIR);
}

std::string default_data_dir() {
  return running_from_build_tree() ? TORSION_SOURCE_DIR : installed_dir(TORSION_DATA_REL_TO_BIN, TORSION_DATA_INSTALL_DIR);
}

std::string plugin_path(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / ("libtorsion-source-" + name + ".so")).string();
}

std::shared_ptr<PluginModule> PluginModule::load(const std::string& dir, const std::string& name) {
  std::shared_ptr<PluginModule> m(new PluginModule());
  m->name_ = name;
  m->path_ = plugin_path(dir, name);
  const std::string where = "source plugin '" + name + "' (" + m->path_ + ")";
  if (name.empty() || name.find('/') != std::string::npos)
    throw PluginError(where + ": invalid plugin name");
  if (std::error_code ec; !fs::exists(m->path_, ec)) throw PluginError(where + ": no such file; plugin_dir is '" + dir + "'");
  dlerror();
  m->dl_ = dlopen(m->path_.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (m->dl_ == nullptr) {
    const char* err = dlerror();
    throw PluginError(where + ": dlopen failed: " + (err != nullptr ? err : "unknown error"));
  }
  void* sym = dlsym(m->dl_, TORSION_SOURCE_ENTRY_SYMBOL);
  if (sym == nullptr)
    throw PluginError(where + ": not a torsion source plugin (no symbol " TORSION_SOURCE_ENTRY_SYMBOL ")");
  // POSIX guarantees object/function pointer conversion for dlsym results.
  torsion_source_entry_fn entry = nullptr;
  static_assert(sizeof(entry) == sizeof(sym));
  std::memcpy(&entry, &sym, sizeof(entry));
  const torsion_source_api* api = entry(TORSION_SOURCE_ABI_VERSION);
  if (api == nullptr)
    throw PluginError(where + ": ABI version mismatch: the plugin does not implement host ABI version " +
                      std::to_string(TORSION_SOURCE_ABI_VERSION));
  if (api->abi_version != TORSION_SOURCE_ABI_VERSION)
    throw PluginError(where + ": ABI version mismatch: host " + std::to_string(TORSION_SOURCE_ABI_VERSION) +
                      ", plugin " + std::to_string(api->abi_version));
  if (api->struct_size < sizeof(torsion_source_api))
    throw PluginError(where + ": function table too small (" + std::to_string(api->struct_size) + " < " +
                      std::to_string(sizeof(torsion_source_api)) + " bytes)");
  const std::array<std::pair<const char*, bool>, 9> required{{
      {"create", api->create != nullptr}, {"channel_count", api->channel_count != nullptr},
      {"channel_info", api->channel_info != nullptr}, {"start", api->start != nullptr},
      {"read", api->read != nullptr}, {"stop", api->stop != nullptr}, {"stats", api->stats != nullptr},
      {"destroy", api->destroy != nullptr}, {"last_error", api->last_error != nullptr}}};
  for (const auto& [fn, present] : required)
    if (!present) throw PluginError(where + ": function table lacks required '" + fn + "'");
  m->api_ = api;
  spdlog::info("loaded source plugin '{}' {} from {}", api->name != nullptr ? api->name : name,
               api->version != nullptr ? api->version : "?", m->path_);
  return m;
}

PluginModule::~PluginModule() {
  if (dl_ != nullptr && !pinned_) dlclose(dl_);
}

SourceInstance::SourceInstance(std::shared_ptr<PluginModule> module, const std::string& source_name,
                               const nlohmann::json& options, const std::string& options_pointer,
                               const std::string& data_dir)
    : module_(std::move(module)), source_name_(source_name), data_dir_(data_dir), options_pointer_(options_pointer) {
  host_.struct_size = sizeof(host_);
  host_.user = this;
  host_.on_error = &SourceInstance::error_callback;
  host_.log = &SourceInstance::log_callback;
  host_.source_name = source_name_.c_str();
  host_.data_dir = data_dir_.empty() ? nullptr : data_dir_.c_str();
  const std::string json = options.is_null() ? std::string("{}") : options.dump();
  const std::string where = "source '" + source_name_ + "' (plugin " + module_->name() + ")";
  const std::int32_t rc = module_->api().create(json.c_str(), &host_, &handle_);
  if (rc != TORSION_SOURCE_OK || handle_ == nullptr) {
    std::string what = where + ": create failed: " + source::status_name(rc);
    for (const auto& p : problems_) what += "\n  " + (p.pointer.empty() ? p.message : p.pointer + ": " + p.message);
    if (handle_ != nullptr) module_->api().destroy(handle_);
    handle_ = nullptr;
    // Only E_CONFIG is about the options; any other failure is the plugin's (or the device's).
    throw PluginError(what, rc == TORSION_SOURCE_E_CONFIG ? problems_ : std::vector<config::Problem>{});
  }
  const std::uint32_t n = module_->api().channel_count(handle_);
  for (std::uint32_t i = 0; i < n; ++i) {
    torsion_channel_info info{};
    info.struct_size = sizeof(info);
    const std::int32_t ci = module_->api().channel_info(handle_, i, &info);
    if (ci != TORSION_SOURCE_OK) {
      module_->api().destroy(handle_);
      handle_ = nullptr;
      throw PluginError(where + ": channel_info(" + std::to_string(i) + ") failed: " + source::status_name(ci));
    }
    source::ChannelInfo d;
    d.name = info.name != nullptr ? info.name : "ch" + std::to_string(i);
    d.kind = static_cast<torsion_channel_kind>(info.kind);
    d.clock = static_cast<torsion_clock>(info.clock);
    d.nominal_rate_hz = info.nominal_rate_hz;
    d.counter_clock_hz = info.counter_clock_hz;
    d.lines_per_rev = info.lines_per_rev;
    channels_.push_back(std::move(d));
  }
  if (channels_.empty()) {
    module_->api().destroy(handle_);
    handle_ = nullptr;
    throw PluginError(where + ": plugin declares no channels");
  }
}

SourceInstance::~SourceInstance() {
  if (handle_ != nullptr && !abandoned_) module_->api().destroy(handle_);
}

void SourceInstance::abandon() noexcept {
  abandoned_ = true;
  module_->pin();
}

std::int32_t SourceInstance::stats(torsion_source_stats& out) const noexcept {
  out = torsion_source_stats{};
  out.struct_size = sizeof(out);
  return module_->api().stats(handle_, &out);
}

std::string SourceInstance::last_error() const {
  const char* e = module_->api().last_error(handle_);
  return e != nullptr ? e : "";
}

void SourceInstance::error_callback(void* user, const char* pointer, const char* message) noexcept {
  try {
    auto* self = static_cast<SourceInstance*>(user);
    self->problems_.push_back({self->options_pointer_ + (pointer != nullptr ? pointer : ""),
                               message != nullptr ? message : "(no message)"});
  } catch (...) {
  }
}

void SourceInstance::log_callback(void* user, std::int32_t level, const char* message) noexcept {
  try {
    const auto* self = static_cast<const SourceInstance*>(user);
    const spdlog::level::level_enum lv = level <= TORSION_LOG_TRACE ? spdlog::level::trace
                                         : level == TORSION_LOG_DEBUG ? spdlog::level::debug
                                         : level == TORSION_LOG_INFO  ? spdlog::level::info
                                         : level == TORSION_LOG_WARN  ? spdlog::level::warn
                                                                      : spdlog::level::err;
    spdlog::log(lv, "source '{}': {}", self->source_name_, message != nullptr ? message : "");
  } catch (...) {
  }
}

}  // namespace torsion::daemon::pipeline
