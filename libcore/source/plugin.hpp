// SPDX-License-Identifier: Apache-2.0
#pragma once
// C++ side of the source plugin ABI (source_api.h) for plugin authors.
//
// Derive from torsion::source::Source, give it a constructor
//     MySource(torsion::config::ObjectReader& options, const torsion::source::HostContext& host)
// that reads every option through the reader (problems are collected, not thrown) and calls
// options.finish(), then export it with
//     TORSION_SOURCE_PLUGIN(MySource, "mysource", "1.0", "one-line description")
// in exactly one .cpp of the module. The generated C trampolines enforce the lifecycle state machine of
// source_api.h (so your class never sees an out-of-order call), translate exceptions into status codes
// (IoError → E_IO, ConfigError → E_CONFIG with each problem reported, anything else → E_INTERNAL) and
// keep the message for last_error(). No exception ever crosses the C boundary.

#include <array>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "config/json_reader.hpp"
#include "source/source_api.h"

namespace torsion::source {

// Name of a status code, e.g. "E_CONFIG" (for logs on both sides of the ABI).
const char* status_name(std::int32_t status) noexcept;
const char* channel_kind_name(std::uint32_t kind) noexcept;

// Thrown by a plugin for device/file/socket failures (maps to TORSION_SOURCE_E_IO).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ChannelInfo {
  std::string name;
  torsion_channel_kind kind = TORSION_CHANNEL_ENCODER_LATCH;
  torsion_clock clock = TORSION_CLOCK_MONOTONIC;
  double nominal_rate_hz = 0.0;
  double counter_clock_hz = 0.0;
  std::uint32_t lines_per_rev = 0;
};

// What the host gave the plugin at create(): name, data dir, and a thread-safe logger.
class HostContext {
 public:
  explicit HostContext(const torsion_source_host* host) noexcept : host_(host) {}
  [[nodiscard]] std::string source_name() const;
  [[nodiscard]] std::string data_dir() const;  // "" when the host gave none
  // Not for per-sample use. Safe from any plugin thread.
  void log(torsion_log_level level, const std::string& message) const noexcept;

 private:
  const torsion_source_host* host_;
};

enum class ReadStatus { ok, timeout, end_of_stream };

// Fixed set of named counters, registered at construction, bumped lock-free from any thread.
class CounterSet {
 public:
  enum class Kind { loss, error, info };  // loss counters sum into samples_lost, error ones into errors
  // Registration (not thread-safe; construction time only). `name` must be a static string.
  // Returns the counter's index. Throws std::length_error past TORSION_SOURCE_MAX_COUNTERS.
  std::size_t add(const char* name, Kind kind);
  void bump(std::size_t index, std::uint64_t n = 1) noexcept {
    values_[index].fetch_add(n, std::memory_order_relaxed);
  }
  // For counters mirrored from elsewhere (e.g. a decoder's own statistics).
  void set(std::size_t index, std::uint64_t v) noexcept { values_[index].store(v, std::memory_order_relaxed); }
  [[nodiscard]] std::uint64_t value(std::size_t index) const noexcept {
    return values_[index].load(std::memory_order_relaxed);
  }
  // Writes counters[], counter_count, samples_lost and errors (samples_out is the wrapper's).
  void fill(torsion_source_stats& out) const noexcept;

 private:
  std::array<const char*, TORSION_SOURCE_MAX_COUNTERS> names_{};
  std::array<Kind, TORSION_SOURCE_MAX_COUNTERS> kinds_{};
  std::array<std::atomic<std::uint64_t>, TORSION_SOURCE_MAX_COUNTERS> values_{};
  std::size_t count_ = 0;
};

class Source {
 public:
  virtual ~Source() = default;
  Source() = default;
  Source(const Source&) = delete;
  Source& operator=(const Source&) = delete;

  // Fixed for the object's life; at least one entry.
  [[nodiscard]] virtual const std::vector<ChannelInfo>& channels() const noexcept = 0;
  virtual void start() = 0;  // may throw (IoError for devices)
  // Fill out[0..count); wait at most `timeout` for the first sample. See torsion_source_api::read.
  virtual ReadStatus read(std::span<torsion_sample> out, std::size_t& count,
                          std::chrono::milliseconds timeout) = 0;
  virtual void stop() = 0;  // join own threads; must not throw
  // Per-reason counters (CounterSet::fill is the usual implementation).
  virtual void fill_stats(torsion_source_stats& out) const noexcept = 0;
};

namespace detail {

enum class State { configured, running, finished, stopped };

struct Handle {
  Source* source = nullptr;
  State state = State::configured;
  std::uint64_t samples_out = 0;
  std::string last_error;
  std::vector<std::string> channel_names;  // stable c_str() for channel_info
};

using Factory = Source* (*)(config::ObjectReader& options, const HostContext& host);

// Non-template halves of the trampolines (plugin.cpp); `factory` constructs the user's class.
std::int32_t create(Factory factory, const char* options_json, const torsion_source_host* host,
                    torsion_source_handle** out) noexcept;
std::uint32_t channel_count(const torsion_source_handle* h) noexcept;
std::int32_t channel_info(const torsion_source_handle* h, std::uint32_t index, torsion_channel_info* out) noexcept;
std::int32_t start(torsion_source_handle* h) noexcept;
std::int32_t read(torsion_source_handle* h, torsion_sample* out, std::size_t capacity, std::size_t* count,
                  std::uint32_t timeout_ms) noexcept;
std::int32_t stop(torsion_source_handle* h) noexcept;
std::int32_t stats(const torsion_source_handle* h, torsion_source_stats* out) noexcept;
void destroy(torsion_source_handle* h) noexcept;
const char* last_error(const torsion_source_handle* h) noexcept;

template <class T>
Source* make(config::ObjectReader& options, const HostContext& host) {
  return new T(options, host);
}

template <class T>
const torsion_source_api* api_table(std::uint32_t host_abi_version, const char* name, const char* version,
                                    const char* description) noexcept {
  static const torsion_source_api table{
      TORSION_SOURCE_ABI_VERSION, sizeof(torsion_source_api), name, version, description,
      [](const char* json, const torsion_source_host* host, torsion_source_handle** out) -> std::int32_t {
        return detail::create(&make<T>, json, host, out);
      },
      &detail::channel_count, &detail::channel_info, &detail::start, &detail::read, &detail::stop,
      &detail::stats, &detail::destroy, &detail::last_error};
  return host_abi_version == TORSION_SOURCE_ABI_VERSION ? &table : nullptr;
}

}  // namespace detail
}  // namespace torsion::source

// Defines the module's exported entry point for source class `Class`.
#define TORSION_SOURCE_PLUGIN(Class, name, version, description)                                  \
  extern "C" TORSION_SOURCE_EXPORT const torsion_source_api* torsion_source_entry(                \
      std::uint32_t host_abi_version) {                                                          \
    return ::torsion::source::detail::api_table<Class>(host_abi_version, name, version, description); \
  }
