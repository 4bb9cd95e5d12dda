// SPDX-License-Identifier: Apache-2.0
// torsion-detectability: the study's fixed inputs (fault kind, gearbox, chain parameters) and the
// model facts the grid and the tallies rely on.

#include <algorithm>
#include <cmath>
#include <string>

#include "config/json_reader.hpp"
#include "study.hpp"

namespace torsion::detectability {
namespace {

model::FaultKind parse_kind(const std::string& s) {
  if (s == "inner") return model::FaultKind::inner_race;
  if (s == "outer") return model::FaultKind::outer_race;
  if (s == "ball") return model::FaultKind::ball;
  throw BadArguments("--fault: inner, outer or ball, not '" + s + "'");
}

// --chain-config: a document holding a "chain" object, or the chain object itself.
diag::ChainParams load_chain_params(const std::string& path) {
  diag::ChainParams params;
  diag::load_chain_params(path, params);
  return params;
}

}  // namespace

Study configure_study(Options& opt) {
  Study s;
  s.kind = parse_kind(opt.fault);
  if (!opt.gearbox_path.empty()) s.gearbox = model::load_gearbox_config(opt.gearbox_path);
  if (!opt.chain_config.empty()) s.chain = load_chain_params(opt.chain_config);
  // After the documents: a command line with several faults reports the same one it always did.
  validate_options(opt);
  s.noise = opt.noise;
  s.fault_windows = opt.fault_windows;
  s.healthy_windows = opt.healthy_windows;
  s.seed = opt.seed;
  s.noise_ref_lines = opt.noise_ref_lines;
  return s;
}

// The model limits a spall's relief to what a ball of radius R_b can drop into a chord of length L
// (libcore/model/planetary_model.cpp, PlanetaryModel::resolve; docs/model.md "Faults"). Spalls that
// differ only beyond that limit are the same model input: they are run once.
double effective_drop_m(const model::GearboxConfig& c, model::FaultKind kind, double depth_m,
                        double length_m) {
  const auto& g = c.bearing.geometry;
  const double rb = g.element_diameter_m / 2;
  const double ri = (g.pitch_diameter_m - g.element_diameter_m) / 2;
  const double ro = (g.pitch_diameter_m + g.element_diameter_m) / 2;
  const double x = length_m / 2;
  auto chord = [](double r, double h) { return r - std::sqrt(std::max(r * r - h * h, 0.0)); };
  switch (kind) {
    case model::FaultKind::inner_race:
      return std::min(depth_m, chord(rb, x) + chord(ri, x));
    case model::FaultKind::outer_race:
      return std::min(depth_m, chord(rb, x) - chord(ro, x));
    case model::FaultKind::ball:
      return std::min(depth_m, chord(rb, x));  // the flat on the ball (eq. 28)
  }
  return depth_m;
}

diag::DiagnosisState expected_state(model::FaultKind k) {
  switch (k) {
    case model::FaultKind::inner_race:
      return diag::DiagnosisState::inner_race;
    case model::FaultKind::outer_race:
      return diag::DiagnosisState::outer_race;
    case model::FaultKind::ball:
      return diag::DiagnosisState::ball;
  }
  return diag::DiagnosisState::unknown;
}

std::size_t score_index(model::FaultKind k) {
  switch (k) {
    case model::FaultKind::inner_race:
      return 0;
    case model::FaultKind::outer_race:
      return 1;
    case model::FaultKind::ball:
      return 2;
  }
  return 0;
}

}  // namespace torsion::detectability
