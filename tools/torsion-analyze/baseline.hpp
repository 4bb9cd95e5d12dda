// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-analyze --baseline / --save-baseline: judging a signal's fault scores against a healthy
// reference, as the daemon's HealthMonitor does (docs/chain.md, "Against a baseline").
//
// A baseline is the fault scores of a healthy signal of the same machine, analysed by the same
// chain. It comes from a healthy signal file (analysed here with the same options) or from a file
// written by --save-baseline:
//   { "torsion_baseline": { "version": 1, "signal": "...", "samples": N, "scores_db": {...},
//                           "machine": {...}, "chain": {...} } }
// A saved baseline whose machine or chain differs from this run's is refused (BaselineError names
// what differs): scores are only comparable under one machine and one chain.
// With a baseline, a fault needs score >= baseline + max(detect_db, margin_db).

#include <array>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "diag/window_result.hpp"

namespace torsion::analyze {

class BaselineError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Baseline {
  std::string source;                              // the file it came from
  std::array<double, diag::kFaultKinds> scores_db{};
  std::size_t samples = 0;
};

inline constexpr int kBaselineVersion = 1;

// True when `path` holds a saved baseline (a JSON object with "torsion_baseline").
bool is_saved_baseline(const std::string& path);

// Reads a saved baseline; machine and chain are this run's, as machine_json / params_json write
// them. Throws BaselineError (unreadable, malformed, other version, other machine or chain).
Baseline load_baseline(const std::string& path, const nlohmann::ordered_json& machine,
                       const nlohmann::ordered_json& chain);

// Writes `b` with this run's machine and chain atomically (a temporary file renamed over `path`).
// Throws BaselineError when it cannot be written.
void save_baseline(const std::string& path, const Baseline& b, const nlohmann::ordered_json& machine,
                   const nlohmann::ordered_json& chain);

// The offsets decide() subtracts so that a fault needs score >= baseline + max(detect_db, margin_db).
std::array<double, diag::kFaultKinds> baseline_offsets(const Baseline& b, double detect_db, double margin_db);

}  // namespace torsion::analyze
