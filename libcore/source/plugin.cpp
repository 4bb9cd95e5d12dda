// SPDX-License-Identifier: Apache-2.0
#include "source/plugin.hpp"

#include <algorithm>
#include <cstddef>
#include <exception>
#include <memory>
#include <new>

namespace torsion::source {

const char* status_name(std::int32_t status) noexcept {
  switch (status) {
    case TORSION_SOURCE_OK: return "OK";
    case TORSION_SOURCE_TIMEOUT: return "TIMEOUT";
    case TORSION_SOURCE_END_OF_STREAM: return "END_OF_STREAM";
    case TORSION_SOURCE_E_ARGUMENT: return "E_ARGUMENT";
    case TORSION_SOURCE_E_STATE: return "E_STATE";
    case TORSION_SOURCE_E_CONFIG: return "E_CONFIG";
    case TORSION_SOURCE_E_IO: return "E_IO";
    case TORSION_SOURCE_E_INTERNAL: return "E_INTERNAL";
    case TORSION_SOURCE_E_UNSUPPORTED: return "E_UNSUPPORTED";
    default: return "UNKNOWN_STATUS";
  }
}

const char* channel_kind_name(std::uint32_t kind) noexcept {
  switch (kind) {
    case TORSION_CHANNEL_ENCODER_LATCH: return "encoder_latch";
    case TORSION_CHANNEL_ENCODER_TICKS: return "encoder_ticks";
    case TORSION_CHANNEL_IAS: return "ias";
    default: return "unknown";
  }
}

std::string HostContext::source_name() const {
  return host_ != nullptr && host_->source_name != nullptr ? host_->source_name : "";
}

std::string HostContext::data_dir() const {
  return host_ != nullptr && host_->data_dir != nullptr ? host_->data_dir : "";
}

void HostContext::log(torsion_log_level level, const std::string& message) const noexcept {
  if (host_ != nullptr && host_->log != nullptr) host_->log(host_->user, level, message.c_str());
}

std::size_t CounterSet::add(const char* name, Kind kind) {
  if (count_ >= names_.size()) throw std::length_error("CounterSet: more than TORSION_SOURCE_MAX_COUNTERS counters");
  names_[count_] = name;
  kinds_[count_] = kind;
  return count_++;
}

void CounterSet::fill(torsion_source_stats& out) const noexcept {
  out.counter_count = static_cast<std::uint32_t>(count_);
  out.samples_lost = 0;
  out.errors = 0;
  const bool host_reads_kinds = out.struct_size >= sizeof(torsion_source_stats);
  for (std::size_t i = 0; i < count_; ++i) {
    const std::uint64_t v = value(i);
    out.counters[i] = {names_[i], v};
    if (kinds_[i] == Kind::loss) out.samples_lost += v;
    if (kinds_[i] == Kind::error) out.errors += v;
    if (host_reads_kinds) {
      out.counter_kinds[i] = static_cast<std::uint8_t>(kinds_[i] == Kind::loss    ? TORSION_COUNTER_LOSS
                                                       : kinds_[i] == Kind::error ? TORSION_COUNTER_ERROR
                                                                                  : TORSION_COUNTER_INFO);
    }
  }
}

namespace detail {
namespace {

Handle* as_handle(torsion_source_handle* h) noexcept { return reinterpret_cast<Handle*>(h); }
const Handle* as_handle(const torsion_source_handle* h) noexcept { return reinterpret_cast<const Handle*>(h); }

// Runs `f` with every exception translated to a status code and kept for last_error().
template <class F>
std::int32_t guarded(Handle& handle, F&& f) noexcept {
  try {
    return f();
  } catch (const IoError& e) {
    handle.last_error = e.what();
    return TORSION_SOURCE_E_IO;
  } catch (const std::exception& e) {
    try { handle.last_error = e.what(); } catch (...) {}
    return TORSION_SOURCE_E_INTERNAL;
  } catch (...) {
    handle.last_error = "unknown exception";
    return TORSION_SOURCE_E_INTERNAL;
  }
}

std::int32_t state_error(Handle& handle, const char* call) noexcept {
  try {
    static constexpr const char* kNames[] = {"configured", "running", "finished", "stopped"};
    handle.last_error = std::string(call) + "() not allowed in state " + kNames[static_cast<int>(handle.state)];
  } catch (...) {}
  return TORSION_SOURCE_E_STATE;
}

void report(const torsion_source_host* host, const std::string& pointer, const std::string& message) noexcept {
  if (host != nullptr && host->on_error != nullptr) host->on_error(host->user, pointer.c_str(), message.c_str());
}

}  // namespace

std::int32_t create(Factory factory, const char* options_json, const torsion_source_host* host,
                    torsion_source_handle** out) noexcept {
  if (out == nullptr || host == nullptr) return TORSION_SOURCE_E_ARGUMENT;
  *out = nullptr;
  try {
    config::Problems problems;
    const nlohmann::json doc = config::parse_document(options_json != nullptr ? options_json : "{}", problems);
    if (!problems.empty()) {
      for (const auto& p : problems.list()) report(host, p.pointer, p.message);
      return TORSION_SOURCE_E_CONFIG;
    }
    auto handle = std::make_unique<Handle>();
    config::ObjectReader reader(doc, "", problems);
    const HostContext context(host);
    std::unique_ptr<Source> source;
    try {
      source.reset(factory(reader, context));
    } catch (const config::ConfigError& e) {
      for (const auto& p : e.problems()) report(host, p.pointer, e.source() + ": " + p.message);
      return TORSION_SOURCE_E_CONFIG;
    } catch (const IoError& e) {
      report(host, "", e.what());
      return TORSION_SOURCE_E_IO;
    }
    if (!problems.empty()) {
      for (const auto& p : problems.list()) report(host, p.pointer, p.message);
      return TORSION_SOURCE_E_CONFIG;
    }
    if (source->channels().empty()) {
      report(host, "", "plugin declares no channels");
      return TORSION_SOURCE_E_INTERNAL;
    }
    for (const auto& c : source->channels()) handle->channel_names.push_back(c.name);
    handle->source = source.release();
    *out = reinterpret_cast<torsion_source_handle*>(handle.release());
    return TORSION_SOURCE_OK;
  } catch (const std::exception& e) {
    report(host, "", std::string("plugin create failed: ") + e.what());
    return TORSION_SOURCE_E_INTERNAL;
  } catch (...) {
    report(host, "", "plugin create failed: unknown exception");
    return TORSION_SOURCE_E_INTERNAL;
  }
}

std::uint32_t channel_count(const torsion_source_handle* h) noexcept {
  return h == nullptr ? 0U : static_cast<std::uint32_t>(as_handle(h)->channel_names.size());
}

std::int32_t channel_info(const torsion_source_handle* h, std::uint32_t index, torsion_channel_info* out) noexcept {
  if (h == nullptr || out == nullptr) return TORSION_SOURCE_E_ARGUMENT;
  const Handle& handle = *as_handle(h);
  if (index >= handle.channel_names.size()) return TORSION_SOURCE_E_ARGUMENT;
  const ChannelInfo& c = handle.source->channels()[index];
  out->kind = static_cast<std::uint32_t>(c.kind);
  out->clock = static_cast<std::uint32_t>(c.clock);
  out->name = handle.channel_names[index].c_str();
  out->nominal_rate_hz = c.nominal_rate_hz;
  out->counter_clock_hz = c.counter_clock_hz;
  out->lines_per_rev = c.lines_per_rev;
  return TORSION_SOURCE_OK;
}

std::int32_t start(torsion_source_handle* h) noexcept {
  if (h == nullptr) return TORSION_SOURCE_E_ARGUMENT;
  Handle& handle = *as_handle(h);
  if (handle.state != State::configured && handle.state != State::stopped) return state_error(handle, "start");
  return guarded(handle, [&] {
    handle.source->start();
    handle.state = State::running;
    return static_cast<std::int32_t>(TORSION_SOURCE_OK);
  });
}

std::int32_t read(torsion_source_handle* h, torsion_sample* out, std::size_t capacity, std::size_t* count,
                  std::uint32_t timeout_ms) noexcept {
  if (h == nullptr || out == nullptr || count == nullptr || capacity == 0) return TORSION_SOURCE_E_ARGUMENT;
  *count = 0;
  Handle& handle = *as_handle(h);
  if (handle.state == State::finished) return TORSION_SOURCE_END_OF_STREAM;
  if (handle.state != State::running) return state_error(handle, "read");
  return guarded(handle, [&] {
    std::size_t n = 0;
    const ReadStatus s = handle.source->read(std::span<torsion_sample>(out, capacity), n,
                                             std::chrono::milliseconds(timeout_ms));
    n = std::min(n, capacity);
    *count = n;
    handle.samples_out += n;
    if (s == ReadStatus::end_of_stream) {
      handle.state = State::finished;
      return static_cast<std::int32_t>(TORSION_SOURCE_END_OF_STREAM);
    }
    return static_cast<std::int32_t>(n > 0 ? TORSION_SOURCE_OK : TORSION_SOURCE_TIMEOUT);
  });
}

std::int32_t stop(torsion_source_handle* h) noexcept {
  if (h == nullptr) return TORSION_SOURCE_E_ARGUMENT;
  Handle& handle = *as_handle(h);
  if (handle.state != State::running && handle.state != State::finished) return state_error(handle, "stop");
  const std::int32_t rc = guarded(handle, [&] {
    handle.source->stop();
    return static_cast<std::int32_t>(TORSION_SOURCE_OK);
  });
  handle.state = State::stopped;  // even a throwing stop() leaves acquisition halted as far as the host knows
  return rc;
}

std::int32_t stats(const torsion_source_handle* h, torsion_source_stats* out) noexcept {
  // A host from before counter_kinds passes the shorter struct: fill_stats leaves the kinds out.
  if (h == nullptr || out == nullptr || out->struct_size < offsetof(torsion_source_stats, counter_kinds))
    return TORSION_SOURCE_E_ARGUMENT;
  const Handle& handle = *as_handle(h);
  out->counter_count = 0;
  handle.source->fill_stats(*out);
  out->samples_out = handle.samples_out;
  return TORSION_SOURCE_OK;
}

void destroy(torsion_source_handle* h) noexcept {
  if (h == nullptr) return;
  Handle* handle = as_handle(h);
  if (handle->state == State::running || handle->state == State::finished) (void)stop(h);
  try {
    delete handle->source;
  } catch (...) {}
  delete handle;
}

const char* last_error(const torsion_source_handle* h) noexcept {
  return h == nullptr ? "null handle" : as_handle(h)->last_error.c_str();
}

}  // namespace detail
}  // namespace torsion::source
