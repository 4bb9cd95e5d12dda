// SPDX-License-Identifier: Apache-2.0
#pragma once
// Rows for the history tests, made the daemon's way: an AnalysisRecord through make_history_row.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "daemon/history/columns.hpp"
#include "daemon/history/history_reader.hpp"
#include "daemon/pipeline/result_ring.hpp"

namespace torsion::test {

inline constexpr std::int64_t kSecondNs = 1'000'000'000;

// A window of `channel` ending at t_ns, its inner-race score `score_db` and kurtosis from it.
inline daemon::history::HistoryRow history_row(std::uint32_t channel, std::int64_t t_ns, std::uint64_t window_index,
                                               double score_db) {
  auto r = std::make_unique<daemon::pipeline::AnalysisRecord>();
  r->channel_index = channel;
  r->window_index = window_index;
  r->window_start_ns = t_ns - 3 * kSecondNs;
  r->window_end_ns = t_ns;
  r->mean_speed_rad_s = 27.5;
  r->latency_ms = 40.0;
  r->result.diagnosis.scores_db = {score_db, 1.0, 0.5};
  r->result.kurtosis_raw = 3.0 + score_db / 10.0;
  r->result.kurtosis_lp = 3.5;
  r->result.kurtosis_med = 6.0;
  r->result.reference_speed_hz = 4.377;
  r->result.diagnosis.state = score_db > 10 ? diag::DiagnosisState::inner_race : diag::DiagnosisState::healthy;
  r->result.diagnosis.confidence = 0.9;
  r->health = r->result.diagnosis.state;
  return daemon::history::make_history_row(*r);
}

inline std::size_t column_index(std::string_view name) {
  const auto cols = daemon::history::columns();
  for (std::size_t i = 0; i < cols.size(); ++i)
    if (cols[i].name == name) return i;
  throw std::invalid_argument("no history column " + std::string(name));
}

inline std::size_t field_index(std::string_view name) {
  const auto& f = daemon::history::trend_fields();
  for (std::size_t i = 0; i < f.size(); ++i)
    if (f[i] == name) return i;
  throw std::invalid_argument("no trend field " + std::string(name));
}

}  // namespace torsion::test
