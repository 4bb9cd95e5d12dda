// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's --json record (report.hpp). Objects are nlohmann::json (keys sorted).

#include <fstream>
#include <stdexcept>
#include <thread>

#include <nlohmann/json.hpp>

#include "report.hpp"
#include "statistics.hpp"

namespace torsion::detectability {
namespace {

nlohmann::json study_json(const Options& opt, const Study& s, const RunCost& cost) {
  return {{"fault", model::to_string(s.kind)},
          {"planet", 1},
          {"slip", "jitter"},
          {"fault_windows_per_spall", s.fault_windows},
          {"healthy_windows", s.healthy_windows},
          {"seed", s.seed},
          {"healthy_seed", opt.healthy_seed},
          {"pd_target", opt.pd_target},
          {"fa_target", opt.fa_target},
          {"window_lines", opt.window},
          {"window_seconds", opt.window_seconds},
          {"noise_ref_lines", s.noise_ref_lines},
          {"model_rate_hz", s.fs},
          {"carrier_hz", s.carrier_hz},
          {"command", opt.command},
          {"wall_s", cost.wall_s},
          {"cpu_s", cost.cpu_s},
          {"threads", opt.threads},
          {"cpu", cpu_model()},
          {"hardware_threads", std::thread::hardware_concurrency()}};
}

nlohmann::json encoder_json(const Study& s, const EncoderCase& e) {
  const EncoderFigures f = encoder_figures(s, e);
  return {{"lines_per_rev", e.lines},
          {"counter_clock_hz", e.counter_hz},
          {"edge_jitter_s", e.jitter_s},
          {"window_lines", e.window},
          {"window_s", f.window_s},
          {"ticks_per_line", f.ticks_per_line},
          {"eq41_min_counter_clock_hz", f.eq41_min_counter_clock_hz},
          {"quantisation_step_rad_s", f.quantisation_step_rad_s},
          {"jitter_noise_rms_rad_s_est", f.jitter_noise_rms_rad_s}};
}

nlohmann::json spall_json(const SpallCase& sp) {
  return {{"length_mm", sp.length_m * 1e3},
          {"depth_mm", sp.depth_m * 1e3},
          {"effective_drop_um", sp.drop_m * 1e6}};
}

nlohmann::json healthy_json(const Cell& cell, const Criteria& criteria) {
  return {{"windows", cell.healthy},
          {"alarms", cell.alarms},
          {"unknown", cell.healthy_unknown},
          {"rate", fraction(cell.alarms, cell.healthy)},
          {"upper95", upper95(cell.alarms, cell.healthy)},
          {"states", cell.healthy_states},
          {"max_fault_score_db_median", cell.healthy_max_score_median},
          {"max_fault_score_db_max", cell.healthy_max_score_max},
          {"meets_fa_target", criteria.meets_fa_target(cell)}};
}

// Spall k of a column under both rules. Both P_d are over all the spall's windows, the ones the
// calibrated rule leaves out (diagnosed unknown) included.
nlohmann::json spall_result_json(const Study& s, const Cell& cell, std::size_t k, const Criteria& criteria) {
  const auto& p = cell.spalls[k];
  const auto& cal = cell.cal_spalls[k];
  nlohmann::json j = spall_json(s.spalls[k]);
  j.update({{"windows", p.windows},
            {"detections", p.detections},
            {"p_detect", fraction(p.detections, p.windows)},
            {"lower95", lower95(p.detections, p.windows)},
            {"unknown", p.unknown},
            {"states", p.states},
            {"score_db_median", p.score_median},
            {"score_db_min", p.score_min},
            {"detected", criteria.detected(p)},
            {"calibrated_detections", cal.detections},
            {"calibrated_p_detect", fraction(cal.detections, p.windows)},
            {"calibrated_detected", criteria.detected(cal)}});
  return j;
}

nlohmann::json cell_json(const Study& s, const Cell& cell, std::size_t c, const Criteria& criteria) {
  const auto& e = s.encoder_of(c);
  nlohmann::json jc{{"lines_per_rev", e.lines},
                    {"counter_clock_hz", e.counter_hz},
                    {"edge_jitter_s", e.jitter_s},
                    {"noise_rad_s", s.noise_of(c)}};
  jc["healthy"] = healthy_json(cell, criteria);
  for (std::size_t k = 0; k < s.spalls.size(); ++k)
    jc["spalls"].push_back(spall_result_json(s, cell, k, criteria));
  jc["calibrated"] = {{"threshold_db", cell.threshold_db},
                      {"detect_db", s.chain.classifier.detect_db},
                      {"healthy_alarms_in_sample", cell.cal_alarms},
                      {"rule_mismatches", cell.rule_mismatch}};
  for (Rule rule : kRules) {
    const long k = criteria.smallest(s.spalls, cell.spalls_under(rule));
    const char* key = rule == Rule::offline ? "smallest_detected" : "calibrated_smallest_detected";
    jc[key] = k >= 0 ? spall_json(s.spalls[static_cast<std::size_t>(k)]) : nlohmann::json(nullptr);
  }
  return jc;
}

}  // namespace

void write_json(const Options& opt, const Study& s, const std::vector<Cell>& cells, const RunCost& cost) {
  const Criteria criteria{opt.pd_target, opt.fa_target};
  nlohmann::json j;
  j["study"] = study_json(opt, s, cost);
  for (const auto& e : s.encoders) j["encoders"].push_back(encoder_json(s, e));
  for (const auto& sp : s.spalls) {
    nlohmann::json js = spall_json(sp);
    js["model_run"] = sp.run;
    j["spalls"].push_back(js);
  }
  for (std::size_t c = 0; c < cells.size(); ++c) j["results"].push_back(cell_json(s, cells[c], c, criteria));
  std::ofstream f(opt.json_path);
  if (!f) throw std::runtime_error("cannot write " + opt.json_path);
  f << j.dump(2) << "\n";
}

}  // namespace torsion::detectability
