// SPDX-License-Identifier: Apache-2.0
#pragma once
// The trend history (torsiond's history.sqlite, docs/history.md) as messages of the channel
// "torsion/history/v1": sent to a client when it subscribes, one message per window (or aged
// hour) of the last hours, oldest first, so the page's trends start full and Foxglove Studio
// can plot the past beside the live topics. The file is opened read-only per request: it never
// blocks torsiond, and a history that appears later (a daemon started after torsion-web) is found.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace torsion::tools::web {

inline constexpr const char* kHistoryTopic = "torsion/history/v1";

struct HistoryMessage {
  std::int64_t t_ns = 0;
  std::string json;
};

// Rows of [now - hours, now), at most max_rows (the newest). Throws HistoryError when the file
// is missing or not a torsion history.
[[nodiscard]] std::vector<HistoryMessage> read_history(const std::string& path, double hours, std::size_t max_rows);

}  // namespace torsion::tools::web
