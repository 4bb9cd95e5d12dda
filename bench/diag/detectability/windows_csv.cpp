// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's --windows-csv: every analysed window, for studies the tables do not make.

#include <fstream>
#include <stdexcept>

#include "report.hpp"

namespace torsion::detectability {

void write_windows_csv(const std::string& path, const Study& s, const std::vector<Task>& tasks,
                       const Outcomes& results) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error("cannot write " + path);
  f << "kind,length_mm,depth_mm,window,seed,lines,counter_hz,edge_jitter_s,noise_rad_s,state,"
       "score_inner_db,score_outer_db,score_ball_db,band_low_hz,band_high_hz,kurtosis_lp,kurtosis_med,flags,"
       "bad_edges\n";
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t c = 0; c < s.columns(); ++c) {
      const Task& t = tasks[i];
      const Outcome& o = results[i][c];
      const auto& e = s.encoder_of(c);
      f << (t.healthy ? "healthy" : "fault") << "," << (t.healthy ? 0.0 : s.runs[t.run].first * 1e3) << ","
        << (t.healthy ? 0.0 : s.runs[t.run].second * 1e3) << "," << t.window << "," << t.seed << ","
        << e.lines << "," << e.counter_hz << "," << e.jitter_s << "," << s.noise_of(c) << ","
        << diag::to_string(o.state) << "," << o.scores_db[0] << "," << o.scores_db[1] << "," << o.scores_db[2]
        << "," << o.band_low_hz << "," << o.band_high_hz << "," << o.kurtosis_lp << "," << o.kurtosis_med
        << "," << o.flags << "," << o.bad_edges << "\n";
    }
}

}  // namespace torsion::detectability
