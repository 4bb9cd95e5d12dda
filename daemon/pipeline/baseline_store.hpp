// SPDX-License-Identifier: Apache-2.0
#pragma once
// A channel's taught baseline (diag::Baseline) on disk, so that a restart or a reload does not
// teach the machine in again. One file per channel, <state_dir>/baseline-<channel>.json:
//
//   { "format": "torsion-baseline", "version": 1, "channel": "ch0",
//     "taught_under": { "machine": {...}, "chain": {...}, "baseline_windows": 20 },
//     "config_hash": "fnv1a64:…",   // of taught_under's canonical dump, for a quick look
//     "baseline": { "windows": 20,
//                   "faults": { "inner_race": { "mean_db": 1.2, "m2": 3.4, "std_db": 0.42 }, … } },
//     "saved_at": "2026-12-18T14:50:00Z" }
//
// "machine" and "chain" are the channel's sections as the config document wrote them (null when
// absent): a baseline is only valid for the machine and the chain that produced its scores.
// Writes are atomic: a temp file in the same directory, fsync, rename, fsync of the directory, so
// a crash leaves the old file or the new one, never a part of one.

#include <string>

#include <nlohmann/json.hpp>

#include "daemon/pipeline/pipeline_config.hpp"
#include "diag/health_monitor.hpp"

namespace torsion::daemon::pipeline {

inline constexpr int kBaselineVersion = 1;

[[nodiscard]] std::string baseline_path(const std::string& state_dir, const std::string& channel);

[[nodiscard]] nlohmann::json baseline_to_json(const ChannelSpec& spec, const diag::Baseline& b);

struct LoadedBaseline {
  enum class Outcome { absent, loaded, refused };
  Outcome outcome = Outcome::absent;
  diag::Baseline baseline;
  std::string message;  // refused: the file and what is wrong or differs
};

// Reads and checks <state_dir>/baseline-<channel>.json against `spec`. Never throws: a missing
// file is `absent`, anything unreadable, damaged or taught under other config is `refused`.
[[nodiscard]] LoadedBaseline load_baseline(const std::string& state_dir, const ChannelSpec& spec) noexcept;

// Writes the file atomically; throws std::runtime_error (with the path and errno text) on failure,
// leaving no temp file behind and any previous file untouched.
void save_baseline(const std::string& state_dir, const ChannelSpec& spec, const diag::Baseline& b);

// The atomic write itself (also used for the pid file).
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace torsion::daemon::pipeline
