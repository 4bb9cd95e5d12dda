// SPDX-License-Identifier: Apache-2.0
#pragma once
// A channel's taught baseline (diag::Baseline) on disk, so that a restart or a reload does not
// teach the machine in again. One file per channel and speed band (diag/operating_state.hpp):
// <state_dir>/baseline-<channel>.json without bands, <state_dir>/baseline-<channel>.<band>.json
// with them:
//
//   { "format": "torsion-baseline", "version": 2, "channel": "ch0",
//     "taught_under": { "machine": {...}, "chain": {...}, "baseline_windows": 20,
//                       "band": { "name": "low", "min_hz": 3.4, "max_hz": 4.0 } },  // bands only
//     "config_hash": "fnv1a64:…",   // of taught_under's canonical dump, for a quick look
//     "baseline": { "windows": 20,
//                   "faults": { "inner_race": { "mean_db": 1.2, "m2": 3.4, "std_db": 0.42 }, … } },
//     "saved_at": "2026-12-18T14:50:00Z" }
//
// "machine" and "chain" are the channel's sections as the config document wrote them (null when
// absent): a baseline is only valid for the machine and the chain that produced its scores, and a
// band's only for the band's edges. Version 1 (before bands) had no "band": it is read as the
// baseline of a channel without bands; a channel with bands does not use it (pre_band_note()).
// Writes are atomic: a temp file in the same directory, fsync, rename, fsync of the directory, so
// a crash leaves the old file or the new one, never a part of one.

#include <string>

#include <nlohmann/json.hpp>

#include "daemon/pipeline/pipeline_config.hpp"
#include "diag/health_monitor.hpp"

namespace torsion::daemon::pipeline {

inline constexpr int kBaselineVersion = 2;
inline constexpr int kPreBandBaselineVersion = 1;  // still read: a channel without bands

// `band`: an index into spec.diagnosis.speed_bands; ignored (the one file) when there are none.
[[nodiscard]] std::string baseline_path(const std::string& state_dir, const std::string& channel);
[[nodiscard]] std::string baseline_path(const std::string& state_dir, const std::string& channel,
                                        const std::string& band);  // "": the file without bands
[[nodiscard]] std::string baseline_path(const std::string& state_dir, const ChannelSpec& spec, std::size_t band);

[[nodiscard]] nlohmann::json baseline_to_json(const ChannelSpec& spec, const diag::Baseline& b, std::size_t band = 0);

struct LoadedBaseline {
  enum class Outcome { absent, loaded, refused };
  Outcome outcome = Outcome::absent;
  diag::Baseline baseline;
  std::string message;  // refused: the file and what is wrong or differs; loaded: "" or a version note
};

// Reads and checks the band's file against `spec`. Never throws: a missing file is `absent`,
// anything unreadable, damaged or taught under other config (or another band) is `refused`.
[[nodiscard]] LoadedBaseline load_baseline(const std::string& state_dir, const ChannelSpec& spec,
                                           std::size_t band = 0) noexcept;

// A channel with speed bands beside a baseline-<channel>.json of its own: that file was taught
// over every speed (before bands, or with them removed) and is not used; the note says so. "" when
// there are no bands or no such file.
[[nodiscard]] std::string pre_band_note(const std::string& state_dir, const ChannelSpec& spec);

// Writes the file atomically; throws std::runtime_error (with the path and errno text) on failure,
// leaving no temp file behind and any previous file untouched.
void save_baseline(const std::string& state_dir, const ChannelSpec& spec, const diag::Baseline& b,
                   std::size_t band = 0);

// The atomic write itself (also used for the pid file).
void write_file_atomic(const std::string& path, const std::string& text);

}  // namespace torsion::daemon::pipeline
