// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-detectability's tallies: per (encoder, noise) column, what the healthy and the fault
// windows were diagnosed as, under the two decision rules the study compares.

#include <array>
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "study.hpp"

namespace torsion::detectability {

// offline: the chain's own diagnosis. calibrated: a threshold set on the healthy windows (Cell).
enum class Rule { offline, calibrated };
inline constexpr std::array<Rule, 2> kRules{Rule::offline, Rule::calibrated};

struct Cell {  // one (encoder, noise) column
  std::size_t healthy = 0, alarms = 0, healthy_unknown = 0;
  std::map<std::string, std::size_t> healthy_states;
  double healthy_max_score_median = 0, healthy_max_score_max = 0;
  struct PerSpall {
    std::size_t windows = 0, detections = 0, unknown = 0;
    std::map<std::string, std::size_t> states;
    double score_median = 0, score_min = 0;
  };
  std::vector<PerSpall> spalls;  // per Study::spalls entry: the offline rule
  // The calibrated rule: a fault when the best score is the seeded kind's and reaches threshold_db,
  // the highest fault score of the healthy windows plus a hair, never below detect_db (the way a
  // baselined monitor's threshold is never below it). 0 healthy alarms by construction; a new healthy
  // window exceeds the highest of n with probability 1/(n+1).
  double threshold_db = 0;
  std::size_t cal_alarms = 0;
  std::vector<PerSpall> cal_spalls;
  std::size_t rule_mismatch = 0;  // windows where re-deciding at detect_db disagrees with the chain

  const std::vector<PerSpall>& spalls_under(Rule r) const { return r == Rule::offline ? spalls : cal_spalls; }
  std::size_t alarms_under(Rule r) const { return r == Rule::offline ? alarms : cal_alarms; }
};

// One cell per column (Study::column()).
std::vector<Cell> tally_cells(const Study& s, const std::vector<Task>& tasks, const Outcomes& results);

// Warns on stderr when the calibrated rule, re-applied at detect_db, disagrees with the chain.
void warn_rule_mismatches(const std::vector<Cell>& cells);

// --pd and --fa, and what they select.
struct Criteria {
  double pd_target = 0.95, fa_target = 0.01;

  bool detected(const Cell::PerSpall& p) const;
  bool meets_fa_target(const Cell& c) const;
  // The smallest detected spall of a column (an index into spalls, -1 for none): the smallest relief
  // area (effective drop x length), ties to the shallower spall.
  long smallest(const std::vector<SpallCase>& spalls, const std::vector<Cell::PerSpall>& ps) const;
};

}  // namespace torsion::detectability
