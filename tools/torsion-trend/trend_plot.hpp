// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-trend --plot DIR: per channel, SVG trends of the three fault scores, the kurtosis
// stages and the speed over time, with each event marked by a vertical line (red: a health change
// to a fault, green: back to healthy, grey: a daemon start). Scores and kurtosis of an aged hour
// are drawn at the hour's maximum; beyond 3000 rows per channel, rows close in time are merged
// into one point, again their maximum (the speed: the mean), so a peak is never averaged away.
// Data files and the gnuplot script go into DIR beside the figures (tools/common/gnuplot.hpp).

#include <array>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "daemon/history/history_reader.hpp"

namespace torsion::tools::trend {

class TrendPlot {
 public:
  TrendPlot();
  void add(std::span<const daemon::history::FieldValue> values);
  // Writes DIR/<channel>.dat, DIR/trend.gp and renders DIR/<channel>-{scores,kurtosis,speed}.svg.
  // Returns what was written, or why no figure was drawn (ok = false). Throws on write errors.
  struct Result {
    bool ok = false;
    std::string message;
  };
  Result write(const std::string& dir, const std::vector<daemon::history::TrendEvent>& events) const;

 private:
  static constexpr std::size_t kSeries = 7;  // 3 scores, 3 kurtosis stages, speed
  struct Channel {
    std::vector<double> t_s;
    std::vector<std::array<double, kSeries>> values;
  };
  std::array<std::size_t, kSeries> field_index_{};
  std::array<std::size_t, kSeries - 1> max_index_{};  // <field>_max of the scores and kurtosis
  std::size_t channel_index_ = 0;
  std::size_t time_index_ = 0;
  std::map<std::string, Channel> channels_;
};

}  // namespace torsion::tools::trend
