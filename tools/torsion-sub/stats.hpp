// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-sub --stats: instead of printing samples, measure them and print one JSON summary.
// For torsion/indicators this is the end-to-end latency of the daemon: from the window's last
// sample (window_end_ns) and from the end of its analysis (analyzed_ns) to reception here, and
// the published rate per channel (to compare with the configured hop).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace torsion::tools::sub {

class Stats {
 public:
  // `sample` as printed (with received_ns); uses window_end_ns/analyzed_ns when present.
  void add(const nlohmann::json& sample);
  [[nodiscard]] nlohmann::json summary() const;

 private:
  struct PerKey {
    std::int64_t first_received_ns = 0;
    std::int64_t last_received_ns = 0;
    std::uint64_t samples = 0;
  };
  std::vector<double> from_window_end_ms_;
  std::vector<double> from_analyzed_ms_;
  std::map<std::string, PerKey> keys_;
  std::uint64_t samples_ = 0;
};

}  // namespace torsion::tools::sub
