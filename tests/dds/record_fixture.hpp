// SPDX-License-Identifier: Apache-2.0
#pragma once
// A pipeline::AnalysisRecord with recognisable values, as the analysis thread would produce it.

#include <cstring>
#include <memory>
#include <string_view>

#include "daemon/pipeline/result_ring.hpp"

namespace torsion::daemon::dds::test {

inline std::unique_ptr<pipeline::AnalysisRecord> make_record(std::string_view channel, std::uint64_t window) {
  auto r = std::make_unique<pipeline::AnalysisRecord>();
  std::memcpy(r->channel_name.data(), channel.data(), std::min(channel.size(), pipeline::kRecordNameLength));
  r->channel_index = 0;
  r->window_index = window;
  r->window_start_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(window) * 1'000'000'000;
  r->window_end_ns = r->window_start_ns + 800'000'000;
  r->analyzed_ns = r->window_end_ns + 5'000'000;
  r->window_flags = 0x1;  // io::kWindowGap
  r->gap_samples = 17;
  r->revolutions = 4.0;
  r->mean_speed_rad_s = 2.0 * 3.14159265358979323846 * 0.25;  // 0.25 Hz carrier
  r->latency_ms = 3.5;
  r->health = diag::DiagnosisState::healthy;
  diag::WindowResult& w = r->result;
  w.sequence = window;
  w.flags = diag::quality::kSpeedMismatch | diag::quality::kGap;
  w.samples = 65536;
  w.sample_rate_hz = 20000.0;
  w.reference_speed_hz = 0.25;
  w.rms = 0.12;
  w.crest_factor = 5.5;
  w.kurtosis_raw = 3.2;
  w.kurtosis_lp = 6.4;
  w.kurtosis_med = 18.0;
  w.lp_order = 120;
  w.med_iterations = 30;
  w.band_low_hz = 500.0;
  w.band_high_hz = 1500.0;
  w.band_sk = 4.25;
  w.family_count = 3;
  w.families[0] = {};
  w.families[0].kind = diag::FamilyKind::inner_race;
  w.families[0].evaluated = true;
  w.families[0].expected_hz = 2.0;
  w.families[0].found_hz = 2.05;
  w.families[0].expected_order = 8.0;
  w.families[0].snr_db = 15.0;
  w.families[0].harmonics = 6;
  w.families[0].harmonics_found = 5;
  w.families[1] = {};
  w.families[1].kind = diag::FamilyKind::outer_race;
  w.families[1].evaluated = true;
  w.families[1].expected_hz = 1.5;
  w.families[1].sideband_snr_db = 2.5;
  w.families[2] = {};
  w.families[2].kind = diag::FamilyKind::ball;
  w.families[2].evaluated = false;
  w.diagnosis.state = diag::DiagnosisState::inner_race;
  w.diagnosis.confidence = 0.8;
  w.diagnosis.scores_db = {12.0, 1.0, 0.5};
  w.raw_spectrum.bins = 1024;
  w.raw_spectrum.order_step = 0.25;
  for (std::uint32_t i = 0; i < 1024; ++i) w.raw_spectrum.amplitude[i] = static_cast<float>(i) * 1e-3F;
  w.envelope_spectrum.bins = 512;
  w.envelope_spectrum.order_step = 0.125;
  for (std::uint32_t i = 0; i < 512; ++i) w.envelope_spectrum.amplitude[i] = static_cast<float>(512 - i);
  return r;
}

}  // namespace torsion::daemon::dds::test
