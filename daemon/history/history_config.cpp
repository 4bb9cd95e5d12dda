// SPDX-License-Identifier: Apache-2.0
#include "daemon/history/history_config.hpp"

namespace torsion::daemon::history {

void parse_history_config(config::ObjectReader& r, HistoryConfig& out) {
  r.optional("enabled", out.enabled);
  r.optional("full_resolution_days", out.full_resolution_days, config::Range::closed(1, kMaxFullResolutionDays));
  r.optional("aggregate_months", out.aggregate_months, config::Range::closed(0, kMaxAggregateMonths));
  r.finish();
}

}  // namespace torsion::daemon::history
