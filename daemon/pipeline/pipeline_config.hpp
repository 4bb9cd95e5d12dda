// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the pipeline needs from the daemon config, typed, with the run-time knobs that the config
// document does not (yet) expose. Built from app::DaemonConfig by from_daemon_config()
// (daemon_config_adapter.cpp), or directly by tests and benchmarks.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "daemon/app/channel_processing.hpp"
#include "daemon/history/history_config.hpp"

namespace torsion::daemon::app {
struct DaemonConfig;
}

namespace torsion::daemon::pipeline {

enum class ChannelInput { encoder_ticks, ias };

struct SourceSpec {
  std::string name;
  std::string plugin;
  nlohmann::json options = nlohmann::json::object();
  std::string options_pointer;  // where the options sit in the config document, for messages
};

// encoder, ring, window, machine, chain, diagnosis: the channel config section's (ChannelProcessing).
struct ChannelSpec : app::ChannelProcessing {
  std::string name;
  std::size_t source = 0;          // index into PipelineConfig::sources
  std::uint32_t source_channel = 0;
  ChannelInput input = ChannelInput::encoder_ticks;
  std::string pointer;             // "/channels/N", for messages
  std::string state_dir;           // where its taught baseline persists (baseline_store.hpp); "" = nowhere
  // Fraction of a hop [0, 1) by which this channel's windows are held back (WindowScheduler::
  // set_stagger): channel c of N gets c / N, so N channels fed at one rate complete their
  // windows one after another instead of all at once (docs/operations.md, "Capacity").
  double window_phase = 0.0;
};

struct Timing {
  std::uint32_t read_timeout_ms = 50;          // longest a plugin read() may wait
  std::chrono::milliseconds stall_after{2000}; // no data this long: source and channels "stalled"
  std::chrono::milliseconds stats_period{250}; // how often plugin stats() are polled
  std::chrono::milliseconds restart_backoff_min{500};  // after E_IO: first retry delay (doubles)
  std::chrono::milliseconds restart_backoff_max{30000};
  std::chrono::milliseconds stop_grace{3000};  // stop(): wait this long for a thread, then abandon it
  std::chrono::microseconds idle_sleep{1000};  // analysis thread, all rings empty
  std::size_t read_batch = 2048;               // samples per plugin read()
  std::size_t pop_batch = 4096;                // samples per ring pop
  std::size_t result_ring_capacity = 16;       // AnalysisRecords per channel (power of two)
};

struct PipelineConfig {
  std::string plugin_dir;  // "" = default_plugin_dir()
  std::string data_dir;    // passed to plugins (default paths such as the gearbox config)
  std::string state_dir;   // DaemonConfig::state_dir (also copied into each ChannelSpec)
  std::vector<SourceSpec> sources;
  std::vector<ChannelSpec> channels;
  history::HistoryConfig history;  // kept in state_dir when enabled and state_dir is set
  Timing timing;
};

// Typed view of the daemon document, whose sections load_daemon_config already parsed and checked.
PipelineConfig from_daemon_config(const app::DaemonConfig& cfg);

}  // namespace torsion::daemon::pipeline
