// SPDX-License-Identifier: Apache-2.0
#pragma once
// The daemon config's `history` section (docs/configuration.md, docs/history.md): the trend
// history in <state_dir>/history.sqlite and its data aging.

#include "config/json_reader.hpp"

namespace torsion::daemon::history {

inline constexpr int kMaxFullResolutionDays = 366;
inline constexpr int kMaxAggregateMonths = 120;

struct HistoryConfig {
  bool enabled = true;            // needs a state_dir; without one nothing is kept
  int full_resolution_days = 7;   // every window is kept this long, [1, 366] days
  int aggregate_months = 12;      // then hourly min/mean/max this long, [0, 120] months (0: none)
};

// Reads the section's keys into `out`; problems carry their JSON pointers (/history/...).
void parse_history_config(config::ObjectReader& r, HistoryConfig& out);

}  // namespace torsion::daemon::history
