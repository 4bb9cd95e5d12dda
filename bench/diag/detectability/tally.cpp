// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's tallies (tally.hpp).

#include "tally.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "statistics.hpp"

namespace torsion::detectability {
namespace {

// The offline rule: a fault window detects when the chain names the seeded kind; a healthy window
// is a false alarm when it is diagnosed as any fault. Spalls sharing a model run share its counts.
void tally_offline(Cell& cell, const Study& s, const std::vector<Task>& tasks, const Outcomes& results,
                   std::size_t c) {
  const diag::DiagnosisState want = expected_state(s.kind);
  std::vector<double> hscores;
  std::vector<std::vector<double>> rscores(s.runs.size());
  std::vector<Cell::PerSpall> per_run(s.runs.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Outcome& o = results[i][c];
    const char* st = diag::to_string(o.state);
    if (tasks[i].healthy) {
      ++cell.healthy;
      ++cell.healthy_states[st];
      if (o.state == diag::DiagnosisState::unknown)
        ++cell.healthy_unknown;
      else if (o.state != diag::DiagnosisState::healthy)
        ++cell.alarms;
      hscores.push_back(o.max_score_db);
    } else {
      auto& p = per_run[tasks[i].run];
      ++p.windows;
      ++p.states[st];
      if (o.state == want) ++p.detections;
      if (o.state == diag::DiagnosisState::unknown) ++p.unknown;
      rscores[tasks[i].run].push_back(o.target_score_db);
    }
  }
  cell.healthy_max_score_median = median(hscores);
  cell.healthy_max_score_max = hscores.empty() ? 0 : *std::max_element(hscores.begin(), hscores.end());
  for (std::size_t r = 0; r < s.runs.size(); ++r) {
    per_run[r].score_median = median(rscores[r]);
    per_run[r].score_min = rscores[r].empty() ? 0 : *std::min_element(rscores[r].begin(), rscores[r].end());
  }
  cell.spalls.resize(s.spalls.size());
  for (std::size_t k = 0; k < s.spalls.size(); ++k) cell.spalls[k] = per_run[s.spalls[k].run];
}

// The calibrated rule (Cell). Needs the offline tally's healthy_max_score_max. Windows the chain
// could not diagnose (unknown) are left out.
void tally_calibrated(Cell& cell, const Study& s, const std::vector<Task>& tasks, const Outcomes& results,
                      std::size_t c) {
  const diag::DiagnosisState want = expected_state(s.kind);
  const double detect_db = s.chain.classifier.detect_db;
  cell.threshold_db = std::max(detect_db, cell.healthy_max_score_max + 0.01);
  const std::size_t ks = score_index(s.kind);
  std::vector<Cell::PerSpall> cal_run(s.runs.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    const Outcome& o = results[i][c];
    if (o.state == diag::DiagnosisState::unknown) continue;
    // Re-deciding at detect_db must give the chain's own state (checks the rule used here).
    const bool fault_at_detect = o.max_score_db >= detect_db;
    const bool chain_fault = o.state != diag::DiagnosisState::healthy;
    const bool target_best = o.scores_db[ks] >= o.max_score_db;
    if (fault_at_detect != chain_fault || (chain_fault && (o.state == want) != target_best))
      ++cell.rule_mismatch;
    if (tasks[i].healthy) {
      if (o.max_score_db >= cell.threshold_db) ++cell.cal_alarms;
    } else {
      auto& p = cal_run[tasks[i].run];
      ++p.windows;
      if (target_best && o.scores_db[ks] >= cell.threshold_db) ++p.detections;
    }
  }
  cell.cal_spalls.resize(s.spalls.size());
  for (std::size_t k = 0; k < s.spalls.size(); ++k) cell.cal_spalls[k] = cal_run[s.spalls[k].run];
}

}  // namespace

std::vector<Cell> tally_cells(const Study& s, const std::vector<Task>& tasks, const Outcomes& results) {
  std::vector<Cell> cells(s.columns());
  for (std::size_t c = 0; c < cells.size(); ++c) {
    tally_offline(cells[c], s, tasks, results, c);
    tally_calibrated(cells[c], s, tasks, results, c);
  }
  return cells;
}

void warn_rule_mismatches(const std::vector<Cell>& cells) {
  std::size_t mismatches = 0;
  for (const auto& c : cells) mismatches += c.rule_mismatch;
  if (mismatches > 0)
    std::fprintf(stderr,
                 "torsion-detectability: warning: %zu windows where 'best score >= detect_db' disagrees with "
                 "the chain's diagnosis: the calibrated rule does not model the classifier exactly\n",
                 mismatches);
}

bool Criteria::detected(const Cell::PerSpall& p) const {
  return p.windows > 0 &&
         static_cast<double>(p.detections) >= pd_target * static_cast<double>(p.windows) - 1e-9;
}

bool Criteria::meets_fa_target(const Cell& c) const {
  return c.healthy > 0 && static_cast<double>(c.alarms) < fa_target * static_cast<double>(c.healthy);
}

long Criteria::smallest(const std::vector<SpallCase>& spalls, const std::vector<Cell::PerSpall>& ps) const {
  long best = -1;
  for (std::size_t k = 0; k < spalls.size(); ++k) {
    if (!detected(ps[k])) continue;
    if (best < 0) {
      best = static_cast<long>(k);
      continue;
    }
    const auto& a = spalls[k];
    const auto& b = spalls[static_cast<std::size_t>(best)];
    const double aa = a.drop_m * a.length_m, ba = b.drop_m * b.length_m;
    if (aa < ba * (1 - 1e-9) || (std::abs(aa - ba) <= ba * 1e-9 && a.depth_m < b.depth_m))
      best = static_cast<long>(k);
  }
  return best;
}

}  // namespace torsion::detectability
