// SPDX-License-Identifier: Apache-2.0
#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "diag/classifier.hpp"

namespace torsion::analyze {

using nlohmann::ordered_json;

namespace {

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

ordered_json flags_json(std::uint32_t flags) {
  ordered_json a = ordered_json::array();
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1)
    if (flags & bit) a.push_back(diag::quality::flag_name(bit));
  return a;
}

}  // namespace

ordered_json machine_json(const diag::MachineConfig& m) {
  ordered_json j;
  j["rotating_race"] = diag::to_string(m.rotating_race);
  j["shaft_speed_hz"] = m.shaft_speed_hz;
  j["bearing"] = {{"rolling_elements", m.bearing.rolling_elements},
                  {"element_diameter_m", m.bearing.element_diameter_m},
                  {"pitch_diameter_m", m.bearing.pitch_diameter_m},
                  {"contact_angle_deg", m.bearing.contact_angle_rad * 180.0 / std::numbers::pi}};
  if (!m.designation.empty()) j["bearing"]["designation"] = m.designation;
  if (m.has_gearbox) {
    j["gearbox"] = {{"sun_teeth", m.gearbox.teeth.sun}, {"planet_teeth", m.gearbox.teeth.planet},
                    {"ring_teeth", m.gearbox.teeth.ring}, {"planets", m.gearbox.planets},
                    {"carrier_speed_hz", m.nominal_reference_hz()}};
  }
  return j;
}

ordered_json params_json(const diag::ChainParams& p) {
  auto fit = [](diag::FitMode f) { return f == diag::FitMode::per_window ? "per_window" : "baseline"; };
  const char* sel = "none";
  switch (p.band.selection) {
    case diag::BandSelection::kurtogram: sel = "kurtogram"; break;
    case diag::BandSelection::infogram: sel = "infogram"; break;
    case diag::BandSelection::infogram_average: sel = "infogram_average"; break;
    case diag::BandSelection::fixed: sel = "fixed"; break;
    case diag::BandSelection::none: break;
  }
  ordered_json j;
  j["conditioning"] = {{"enabled", p.conditioning.enabled}, {"outlier_factor", p.conditioning.outlier_factor},
                       {"max_outlier_run", p.conditioning.max_outlier_run},
                       {"min_dropout_run", p.conditioning.min_dropout_run},
                       {"max_dropout_run", p.conditioning.max_dropout_run}};
  j["whitening"] = p.whitening == diag::Whitening::cepstrum ? "cepstrum" : "lp";
  j["lp"] = {{"enabled", p.lp.enabled}, {"order", p.lp.order}, {"auto_order", p.lp.auto_order},
             {"min_order", p.lp.min_order}, {"max_order", p.lp.max_order}, {"order_step", p.lp.order_step},
             {"method", p.lp.method == diag::LpMethod::burg ? "burg" : "yule_walker"}, {"fit", fit(p.lp.fit)}};
  j["med"] = {{"enabled", p.med.enabled}, {"filter_length", p.med.filter_length},
              {"max_iterations", p.med.max_iterations}, {"tolerance", p.med.tolerance}, {"fit", fit(p.med.fit)},
              {"max_event_share", p.med.max_event_share}};
  j["band"] = {{"selection", sel}, {"max_level", p.band.max_level},
               {"min_bandwidth_factor", p.band.min_bandwidth_factor}, {"low_hz", p.band.low_hz},
               {"high_hz", p.band.high_hz}, {"min_low_hz", p.band.min_low_hz}};
  j["families"] = {{"harmonics", p.families.harmonics}, {"sidebands", p.families.sidebands},
                   {"slip_tolerance", p.families.slip_tolerance},
                   {"floor_halfwidth_fraction", p.families.floor_halfwidth_fraction},
                   {"snr_clip_db", p.families.snr_clip_db}};
  const auto& c = p.classifier;
  j["classifier"] = {{"detect_db", c.detect_db},           {"sideband_weight", c.sideband_weight},
                     {"modulation_weight", c.modulation_weight}, {"contrast_weight", c.contrast_weight},
                     {"line_noise_db", c.line_noise_db},   {"harmonic_decay", c.harmonic_decay},
                     {"coincidence_bins", c.coincidence_bins}, {"confidence_scale_db", c.confidence_scale_db}};
  return j;
}

ordered_json result_json(const diag::WindowResult& r, const diag::Chain& chain) {
  ordered_json j;
  j["samples_analyzed"] = r.samples;
  j["sample_rate_hz"] = r.sample_rate_hz;
  j["reference_speed_hz"] = r.reference_speed_hz;
  j["flags"] = flags_json(r.flags);
  j["indicators"] = {{"rms", finite_or_zero(r.rms)}, {"crest_factor", finite_or_zero(r.crest_factor)}};
  j["kurtosis"] = {{"raw", finite_or_zero(r.kurtosis_raw)}, {"lp", finite_or_zero(r.kurtosis_lp)},
                   {"med", finite_or_zero(r.kurtosis_med)}};
  j["lp_order"] = r.lp_order;
  j["med_iterations"] = r.med_iterations;
  j["band"] = {{"low_hz", r.band_low_hz}, {"high_hz", r.band_high_hz}, {"spectral_kurtosis", finite_or_zero(r.band_sk)}};
  ordered_json fams = ordered_json::array();
  for (std::size_t i = 0; i < r.family_count; ++i) {
    const auto& f = r.families[i];
    ordered_json fj;
    fj["family"] = diag::to_string(f.kind);
    fj["evaluated"] = f.evaluated;
    fj["expected_hz"] = f.expected_hz;
    fj["found_hz"] = f.found_hz;
    fj["expected_order"] = f.expected_order;
    fj["snr_db"] = f.snr_db;
    fj["sideband_snr_db"] = f.sideband_snr_db;
    fj["harmonics"] = f.harmonics;
    fj["harmonics_found"] = f.harmonics_found;
    ordered_json h = ordered_json::array();
    for (std::size_t k = 0; k < f.harmonics; ++k) h.push_back(std::round(f.harmonic_snr_db[k] * 10.0) / 10.0);
    fj["harmonic_snr_db"] = h;
    const auto& spec = chain.family_set().specs[i];
    if (spec.mod1_hz > 0) fj["sideband_hz"] = {spec.mod1_hz};
    if (spec.mod2_hz > 0) fj["sideband_hz"].push_back(spec.mod2_hz);
    fams.push_back(fj);
  }
  j["families"] = fams;
  auto per_kind = [](const std::array<double, diag::kFaultKinds>& v) {
    return nlohmann::ordered_json{{"inner_race", v[0]}, {"outer_race", v[1]}, {"ball", v[2]}};
  };
  j["diagnosis"] = {{"state", diag::to_string(r.diagnosis.state)},
                    {"confidence", r.diagnosis.confidence},
                    {"scores_db", per_kind(r.diagnosis.scores_db)},
                    {"pattern_db", per_kind(r.diagnosis.pattern_db)},
                    {"rival_db", per_kind(r.diagnosis.rival_db)}};
  j["times_s"] = {{"checks", r.times.checks_s}, {"lp", r.times.lp_s},           {"med", r.times.med_s},
                  {"band", r.times.band_s},     {"envelope", r.times.envelope_s}, {"families", r.times.families_s},
                  {"spectra", r.times.spectra_s}, {"total", r.times.total_s}};
  return j;
}

}  // namespace torsion::analyze
