// SPDX-License-Identifier: Apache-2.0
#include "sim_faults.hpp"

#include <set>
#include <stdexcept>

#include "config/json_reader.hpp"
#include "model/fault_schedule.hpp"

namespace torsion::sim {

namespace {

void apply_schedule_file(const std::string& path, model::GearboxConfig& cfg) {
  const model::FaultSchedule schedule = model::load_fault_schedule(path);
  config::Problems p;
  model::check_fault_schedule(cfg, schedule, p);
  p.throw_if_any(path);
  cfg.faults = schedule.faults;
}

// --fault-onset-s / --growth-mm-per-h on the faults --fault made.
void apply_time_course(const FaultArgs& a, model::FaultConfig& f) {
  const bool any_spall = !f.spalls.empty();
  const bool slip = f.slip.model != model::SlipModel::none;
  if ((a.onset_s >= 0 || a.growth_mm_per_h >= 0) && !any_spall && !slip) {
    throw std::invalid_argument(
        "--fault-onset-s/--growth-mm-per-h need a fault (--fault inner, outer, ball or slip)");
  }
  if (a.growth_mm_per_h >= 0 && !any_spall) {
    throw std::invalid_argument(
        "--growth-mm-per-h needs a spall fault (inner, outer or ball): slip does not grow");
  }
  for (auto& s : f.spalls) {
    if (a.onset_s >= 0) s.onset_s = a.onset_s;
    if (a.growth_mm_per_h >= 0) s.growth_m_per_s = a.growth_mm_per_h * 1e-3 / 3600.0;
  }
  if (slip && a.onset_s >= 0) f.slip.onset_s = a.onset_s;
}

}  // namespace

void apply_fault_args(const FaultArgs& a, model::GearboxConfig& cfg) {
  if (!a.schedule_path.empty()) {
    apply_schedule_file(a.schedule_path, cfg);
    return;
  }
  if (a.planet > cfg.planets) {
    throw std::invalid_argument("--planet " + std::to_string(a.planet) + ": the gearbox has " +
                                std::to_string(cfg.planets) + " planets");
  }
  const std::set<std::string> kinds(a.kinds.begin(), a.kinds.end());
  if (kinds.count("none") && kinds.size() > 1)
    throw std::invalid_argument("--fault none cannot be combined with other faults");
  const bool spall_kind = kinds.count("inner") || kinds.count("outer") || kinds.count("ball");
  if ((a.depth_mm > 0 || a.length_mm > 0) && !(spall_kind || a.depth_sweep)) {
    throw std::invalid_argument("--depth-mm/--length-mm need a spall fault (inner, outer or ball)");
  }
  if ((a.onset_s >= 0 || a.growth_mm_per_h >= 0) && a.kinds.empty()) {
    throw std::invalid_argument(
        "--fault-onset-s/--growth-mm-per-h act on the faults of --fault (or give a schedule: --faults FILE)");
  }
  auto spall = [&](model::FaultKind k) {
    auto s = model::default_spall(k, a.planet);
    if (a.depth_mm > 0) s.depth_m = a.depth_mm * 1e-3;
    if (a.length_mm > 0) s.length_m = a.length_mm * 1e-3;
    return s;
  };
  auto& f = cfg.faults;
  if (!a.kinds.empty()) f.spalls.clear();
  if (kinds.count("inner")) f.spalls.push_back(spall(model::FaultKind::inner_race));
  if (kinds.count("outer")) f.spalls.push_back(spall(model::FaultKind::outer_race));
  if (kinds.count("ball")) f.spalls.push_back(spall(model::FaultKind::ball));
  if (kinds.count("slip")) {
    if (f.slip.model == model::SlipModel::none) f.slip.model = model::SlipModel::jitter;
  } else if (!a.kinds.empty()) {
    f.slip.model = model::SlipModel::none;
  }
  if (!a.kinds.empty()) apply_time_course(a, f);
}

nlohmann::json fault_schedule_comment(const model::FaultConfig& faults) {
  nlohmann::json lines = nlohmann::json::array();
  for (const auto& e : model::fault_schedule_json(faults)) lines.push_back(e.dump());
  return lines;
}

}  // namespace torsion::sim
