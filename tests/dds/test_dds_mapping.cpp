// SPDX-License-Identifier: Apache-2.0
// The pure record → sample mappings (no DDS traffic).
#include <gtest/gtest.h>

#include "daemon/dds/json_codec.hpp"
#include "daemon/dds/mapping.hpp"
#include "record_fixture.hpp"

namespace {

namespace dds = torsion::daemon::dds;
namespace diag = torsion::diag;
namespace pipeline = torsion::daemon::pipeline;
using dds::test::make_record;

TEST(DdsMapping, IndicatorsCarryEveryField) {
  const auto r = make_record("carrier", 9);
  dds::FaultIndicators s;
  dds::FamilyBuffer families;
  dds::to_fault_indicators(*r, s, families);
  EXPECT_STREQ(s.channel, "carrier");
  EXPECT_EQ(s.window_index, 9U);
  EXPECT_EQ(s.window_start_ns, r->window_start_ns);
  EXPECT_EQ(s.window_end_ns, r->window_end_ns);
  EXPECT_EQ(s.analyzed_ns, r->analyzed_ns);
  EXPECT_DOUBLE_EQ(s.latency_ms, 3.5);
  EXPECT_EQ(s.samples, 65536U);
  EXPECT_DOUBLE_EQ(s.sample_rate_hz, 20000.0);
  EXPECT_DOUBLE_EQ(s.revolutions, 4.0);
  EXPECT_NEAR(s.carrier_speed_hz, 0.25, 1e-12);  // rad/s → Hz
  EXPECT_DOUBLE_EQ(s.reference_speed_hz, 0.25);
  EXPECT_DOUBLE_EQ(s.rms, 0.12);
  EXPECT_DOUBLE_EQ(s.crest_factor, 5.5);
  EXPECT_DOUBLE_EQ(s.kurtosis_raw, 3.2);
  EXPECT_DOUBLE_EQ(s.kurtosis_lp, 6.4);
  EXPECT_DOUBLE_EQ(s.kurtosis_med, 18.0);
  EXPECT_EQ(s.lp_order, 120);
  EXPECT_EQ(s.med_iterations, 30);
  EXPECT_DOUBLE_EQ(s.band.low_hz, 500.0);
  EXPECT_DOUBLE_EQ(s.band.high_order, 1500.0 / 0.25);
  EXPECT_DOUBLE_EQ(s.band.spectral_kurtosis, 4.25);
  ASSERT_EQ(s.families._length, 3U);
  EXPECT_EQ(s.families._buffer, families.data());
  EXPECT_FALSE(s.families._release);
  EXPECT_EQ(families[0].family, torsion_topics_FAMILY_INNER_RACE);
  EXPECT_DOUBLE_EQ(families[0].found_order, 2.05 / 0.25);
  EXPECT_DOUBLE_EQ(families[0].expected_order, 8.0);
  EXPECT_EQ(families[0].harmonics_found, 5);
  EXPECT_EQ(families[1].family, torsion_topics_FAMILY_OUTER_RACE);
  EXPECT_DOUBLE_EQ(families[1].sideband_snr_db, 2.5);
  EXPECT_EQ(families[2].family, torsion_topics_FAMILY_BALL);
  EXPECT_FALSE(families[2].evaluated);
  EXPECT_EQ(s.diagnosis, torsion_topics_DIAGNOSIS_INNER_RACE);
  EXPECT_DOUBLE_EQ(s.confidence, 0.8);
  EXPECT_DOUBLE_EQ(s.scores_db[0], 12.0);
  EXPECT_DOUBLE_EQ(s.scores_db[2], 0.5);
  EXPECT_EQ(s.health, torsion_topics_DIAGNOSIS_HEALTHY);
  EXPECT_EQ(s.gap_samples, 17U);
}

TEST(DdsMapping, QualityFlagsKeepChainBitsAndShiftWindowBits) {
  const auto r = make_record("c", 1);
  const std::uint32_t flags = dds::quality_flags(*r);
  EXPECT_EQ(flags, torsion_topics_QUALITY_SPEED_MISMATCH | torsion_topics_QUALITY_GAP |
                       torsion_topics_QUALITY_WINDOW_GAP);
  // The IDL constants are the diag::quality bits, one for one.
  EXPECT_EQ(torsion_topics_QUALITY_NON_FINITE, diag::quality::kNonFinite);
  EXPECT_EQ(torsion_topics_QUALITY_MED_NOT_CONVERGED, diag::quality::kMedNotConverged);
  EXPECT_EQ(torsion_topics_QUALITY_OUTLIERS, diag::quality::kOutliers);
  EXPECT_EQ(torsion_topics_QUALITY_DROPOUT, diag::quality::kDropout);
  EXPECT_EQ(torsion_topics_QUALITY_DENORMAL, diag::quality::kDenormal);
  EXPECT_EQ(torsion_topics_QUALITY_TRUNCATED, diag::quality::kTruncated);
  EXPECT_EQ(torsion_topics_QUALITY_ENVELOPE_FAILED, diag::quality::kEnvelopeFailed);
  EXPECT_EQ(dds::quality_flag_names(diag::quality::kEnvelopeFailed), nlohmann::json({"envelope_failed"}));
  EXPECT_EQ(torsion_topics_QUALITY_FATAL, diag::quality::kFatalFlags);
  EXPECT_EQ(dds::quality_flag_names(flags), nlohmann::json({"gap", "speed_mismatch", "window_gap"}));
  EXPECT_EQ(dds::quality_flag_names(1u << 30), nlohmann::json({"bit_30"}));
}

TEST(DdsMapping, FamilyCountIsClampedToTheRecordCapacity) {
  auto r = make_record("c", 1);
  r->result.family_count = 200;  // corrupt count must not read past the array
  dds::FaultIndicators s;
  dds::FamilyBuffer families;
  dds::to_fault_indicators(*r, s, families);
  EXPECT_EQ(s.families._length, diag::kMaxFamilies);
}

TEST(DdsMapping, LongChannelNamesAreTruncatedAndTerminated) {
  auto r = make_record("a_channel_name_that_is_exactly_too_long_for_the_record", 1);
  dds::FaultIndicators s;
  dds::FamilyBuffer families;
  dds::to_fault_indicators(*r, s, families);
  EXPECT_EQ(std::string(s.channel).size(), pipeline::kRecordNameLength);
}

TEST(DdsMapping, SpectraPointIntoTheRecord) {
  const auto r = make_record("c", 4);
  dds::OrderSpectrum raw;
  ASSERT_TRUE(dds::to_order_spectrum(*r, torsion_topics_SPECTRUM_RAW_IAS, raw));
  EXPECT_EQ(raw.magnitudes._length, 1024U);
  EXPECT_EQ(raw.magnitudes._buffer, r->result.raw_spectrum.amplitude.data());
  EXPECT_DOUBLE_EQ(raw.order_resolution, 0.25);
  EXPECT_EQ(raw.window_index, 4U);
  EXPECT_EQ(raw.kind, torsion_topics_SPECTRUM_RAW_IAS);
  dds::OrderSpectrum env;
  ASSERT_TRUE(dds::to_order_spectrum(*r, torsion_topics_SPECTRUM_ENVELOPE, env));
  EXPECT_EQ(env.magnitudes._length, 512U);
  EXPECT_FLOAT_EQ(env.magnitudes._buffer[0], 512.0F);
  EXPECT_DOUBLE_EQ(env.order_resolution, 0.125);
  r->result.envelope_spectrum.bins = 0;
  EXPECT_FALSE(dds::to_order_spectrum(*r, torsion_topics_SPECTRUM_ENVELOPE, env));
  r->result.raw_spectrum.bins = 999'999;  // clamped to the array
  ASSERT_TRUE(dds::to_order_spectrum(*r, torsion_topics_SPECTRUM_RAW_IAS, raw));
  EXPECT_EQ(raw.magnitudes._length, diag::kMaxSpectrumBins);
}

TEST(DdsMapping, AlarmOnlyWhenTheRecordCarriesOne) {
  auto r = make_record("carrier", 12);
  dds::Alarm a;
  EXPECT_FALSE(dds::to_alarm(*r, a));
  pipeline::AlarmEvent& e = r->alarm;
  e.present = true;
  e.previous = diag::DiagnosisState::healthy;
  e.state = diag::DiagnosisState::inner_race;
  e.level = diag::AlarmLevel::danger;
  e.confidence = 0.9;
  e.windows_confirming = 3;
  e.alarm_index = 1;
  e.fault = 0;
  e.score_db = 25.06;
  e.threshold_db = 17.24;
  e.baseline_db = 5.1;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_STREQ(a.channel, "carrier");
  EXPECT_EQ(a.alarm_index, 1U);
  EXPECT_EQ(a.window_index, 12U);
  EXPECT_EQ(a.timestamp_ns, r->window_end_ns);
  EXPECT_EQ(a.previous, torsion_topics_DIAGNOSIS_HEALTHY);
  EXPECT_EQ(a.state, torsion_topics_DIAGNOSIS_INNER_RACE);
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_ALARM);
  EXPECT_EQ(a.windows_confirming, 3U);
  EXPECT_EQ(a.event, torsion_topics_EVENT_STATE_CHANGE);
  EXPECT_EQ(a.previous_level, torsion_topics_LEVEL_CLEARED);
  EXPECT_EQ(a.level, torsion_topics_LEVEL_DANGER);
  EXPECT_EQ(a.fault, torsion_topics_DIAGNOSIS_INNER_RACE);
  EXPECT_DOUBLE_EQ(a.score_db, 25.06);
  EXPECT_DOUBLE_EQ(a.threshold_db, 17.24);
  EXPECT_DOUBLE_EQ(a.baseline_db, 5.1);
  EXPECT_STREQ(a.speed_band, "");
  EXPECT_STREQ(a.message,
               "carrier: healthy -> inner_race (danger) after 3 windows: score 25.1 dB, threshold 17.2, baseline 5.1");
  auto j = dds::to_json(a);
  EXPECT_EQ(j["event"], "state_change");
  EXPECT_EQ(j["level"], "danger");
  EXPECT_EQ(j["previous_level"], "cleared");
  EXPECT_EQ(j["fault"], "inner_race");
  EXPECT_DOUBLE_EQ(j["threshold_db"].get<double>(), 17.24);
  EXPECT_DOUBLE_EQ(j["baseline_db"].get<double>(), 5.1);
  // Within the fault, in a speed band: the level changes, the state does not.
  std::memcpy(r->band.data(), "low", 3);
  e.kind = pipeline::AlarmKind::level_change;
  e.previous = diag::DiagnosisState::inner_race;
  e.previous_level = diag::AlarmLevel::danger;
  e.level = diag::AlarmLevel::alert;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.event, torsion_topics_EVENT_LEVEL_CHANGE);
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_ALARM);
  EXPECT_STREQ(a.speed_band, "low");
  EXPECT_EQ(std::string(a.message).rfind("carrier band low: inner_race -> inner_race (alert)", 0), 0U) << a.message;
  e.kind = pipeline::AlarmKind::state_change;
  e.state = diag::DiagnosisState::healthy;
  e.level = diag::AlarmLevel::cleared;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_CLEARED);
  EXPECT_EQ(a.level, torsion_topics_LEVEL_CLEARED);
  e.state = diag::DiagnosisState::unknown;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_INFO);
}

TEST(DdsMapping, ReteachAndTeachInAreInformationEvents) {
  auto r = make_record("carrier", 1);
  dds::Alarm a;
  r->alarm.present = true;
  r->alarm.kind = pipeline::AlarmKind::reteach;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.event, torsion_topics_EVENT_RETEACH);
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_INFO);
  EXPECT_EQ(a.fault, torsion_topics_DIAGNOSIS_UNKNOWN);
  EXPECT_STREQ(a.message, "carrier: re-teach requested (torsiond --reteach): teaching in afresh");
  EXPECT_EQ(dds::to_json(a)["event"], "reteach");
  // A second band's teach-in while the channel is healthy changes no state: information.
  std::memcpy(r->band.data(), "high", 4);
  r->alarm.kind = pipeline::AlarmKind::taught;
  r->alarm.previous = r->alarm.state = diag::DiagnosisState::healthy;
  r->alarm.windows_confirming = 20;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.event, torsion_topics_EVENT_TEACH_IN);
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_INFO);
  EXPECT_STREQ(a.message, "carrier band high: teach-in complete (20 windows), healthy -> healthy");
  // The first one is the change unknown -> healthy.
  r->alarm.previous = diag::DiagnosisState::unknown;
  ASSERT_TRUE(dds::to_alarm(*r, a));
  EXPECT_EQ(a.severity, torsion_topics_SEVERITY_CLEARED);
}

TEST(DdsMapping, IndicatorsCarryTheLevelAndTheOperatingState) {
  auto r = make_record("carrier", 3);
  r->level = diag::AlarmLevel::alert;
  r->band_index = -1;
  r->out_of_band_windows = 4;
  dds::FaultIndicators fi;
  dds::FamilyBuffer families;
  dds::to_fault_indicators(*r, fi, families);
  EXPECT_EQ(fi.level, torsion_topics_LEVEL_ALERT);
  EXPECT_FALSE(fi.in_band);
  EXPECT_STREQ(fi.speed_band, "");
  EXPECT_EQ(fi.out_of_band_windows, 4U);
  auto j = dds::to_json(fi);
  EXPECT_EQ(j["level"], "alert");
  EXPECT_EQ(j["operating_state"]["in_band"], false);
  EXPECT_EQ(j["operating_state"]["out_of_band_windows"], 4);
  r->band_index = 1;
  std::memcpy(r->band.data(), "high", 4);
  dds::to_fault_indicators(*r, fi, families);
  EXPECT_TRUE(fi.in_band);
  EXPECT_EQ(dds::to_json(fi)["operating_state"]["speed_band"], "high");
}

TEST(DdsMapping, EveryEnumValueMaps) {
  EXPECT_EQ(dds::to_idl(diag::DiagnosisState::outer_race), torsion_topics_DIAGNOSIS_OUTER_RACE);
  EXPECT_EQ(dds::to_idl(diag::DiagnosisState::ball), torsion_topics_DIAGNOSIS_BALL);
  EXPECT_EQ(dds::to_idl(diag::DiagnosisState::unknown), torsion_topics_DIAGNOSIS_UNKNOWN);
  EXPECT_EQ(dds::to_idl(diag::FamilyKind::cage), torsion_topics_FAMILY_CAGE);
  EXPECT_EQ(dds::to_idl(diag::FamilyKind::race_rotation), torsion_topics_FAMILY_RACE_ROTATION);
  EXPECT_EQ(dds::to_idl(pipeline::RunState::finished), torsion_topics_RUN_FINISHED);
  EXPECT_EQ(dds::to_idl(pipeline::RunState::stalled), torsion_topics_RUN_STALLED);
  for (const char* name : {"healthy", "inner_race", "outer_race", "ball", "unknown"}) {
    EXPECT_EQ(dds::diagnosis_name(dds::diagnosis_from_name(name)), name);
  }
  EXPECT_EQ(dds::diagnosis_from_name("nonsense"), torsion_topics_DIAGNOSIS_UNKNOWN);
}

pipeline::StatusSnapshot make_snapshot(std::size_t sources, std::size_t channels, std::size_t drops) {
  pipeline::StatusSnapshot s;
  s.timestamp_ns = 123;
  s.uptime_s = 4.5;
  s.progress = 77;
  for (std::size_t i = 0; i < sources; ++i) {
    pipeline::SourceStatus x;
    x.name = "src" + std::to_string(i);
    x.plugin = "simulator";
    x.state = pipeline::RunState::running;
    x.last_error = "";
    x.input_rate_hz = 1000.0;
    x.samples = 10 + i;
    for (std::size_t d = 0; d < drops; ++d) x.drops.push_back({"reason_" + std::to_string(d), d + 1});
    x.counters.push_back({"model_samples", 1000 + i});
    s.sources.push_back(x);
  }
  for (std::size_t i = 0; i < channels; ++i) {
    pipeline::ChannelStatus c;
    c.name = "ch" + std::to_string(i);
    c.source = "src0";
    c.state = pipeline::RunState::stalled;
    c.diagnosis = "outer_race";
    c.ring_fill = 0.25;
    c.windows = 5;
    c.latency_max_ms = 9.0;
    c.drops.push_back({"ring_overrun_oldest", 42});
    c.baseline = "teaching";
    c.baseline_note = "baseline /var/lib/torsion/baseline-ch" + std::to_string(i) + ".json refused: chain differs";
    c.level = i == 1 ? "danger" : "cleared";
    c.band = i == 1 ? "high" : "";
    c.in_band = i == 1;
    c.out_of_band_windows = 7 * i;
    s.channels.push_back(c);
  }
  return s;
}

TEST(DdsMapping, StatusCarriesSourcesChannelsAndDrops) {
  const auto snap = make_snapshot(2, 3, 2);
  dds::StatusBuffers buffers;
  dds::Status st;
  dds::to_status(snap, "node-x", {10, 2}, buffers, st);
  EXPECT_STREQ(st.node, "node-x");
  EXPECT_EQ(st.timestamp_ns, 123);
  EXPECT_DOUBLE_EQ(st.uptime_s, 4.5);
  EXPECT_EQ(st.progress, 77U);
  EXPECT_EQ(st.published, 10U);
  EXPECT_EQ(st.publish_errors, 2U);
  EXPECT_EQ(st.truncated, 0U);
  ASSERT_EQ(st.sources._length, 2U);
  EXPECT_STREQ(st.sources._buffer[1].name, "src1");
  EXPECT_EQ(st.sources._buffer[1].samples, 11U);
  EXPECT_EQ(st.sources._buffer[1].state, torsion_topics_RUN_RUNNING);
  ASSERT_EQ(st.sources._buffer[0].drops._length, 2U);
  EXPECT_STREQ(st.sources._buffer[0].drops._buffer[1].reason, "reason_1");
  ASSERT_EQ(st.channels._length, 3U);
  EXPECT_EQ(st.channels._buffer[2].diagnosis, torsion_topics_DIAGNOSIS_OUTER_RACE);
  EXPECT_EQ(st.channels._buffer[2].state, torsion_topics_RUN_STALLED);
  EXPECT_EQ(st.channels._buffer[2].drops._buffer[0].count, 42U);
  const auto j = dds::to_json(st);
  EXPECT_EQ(j["channels"][0]["drops"]["ring_overrun_oldest"], 42);
  EXPECT_EQ(j["sources"][0]["drops"]["reason_0"], 1);
  // Information counters travel beside the drops, never among them.
  ASSERT_EQ(st.sources._buffer[1].counters._length, 1U);
  EXPECT_STREQ(st.sources._buffer[1].counters._buffer[0].reason, "model_samples");
  EXPECT_EQ(j["sources"][1]["counters"]["model_samples"], 1001);
  EXPECT_FALSE(j["sources"][1]["drops"].contains("model_samples"));
  // The persisted baseline's state, and why the channel teaches in.
  EXPECT_STREQ(st.channels._buffer[1].baseline, "teaching");
  EXPECT_EQ(j["channels"][1]["baseline"]["state"], "teaching");
  EXPECT_EQ(j["channels"][1]["baseline"]["note"], "baseline /var/lib/torsion/baseline-ch1.json refused: chain differs");
  // The alarm level and the operating state.
  EXPECT_EQ(st.channels._buffer[1].level, torsion_topics_LEVEL_DANGER);
  EXPECT_STREQ(st.channels._buffer[1].speed_band, "high");
  EXPECT_EQ(st.channels._buffer[2].out_of_band_windows, 14U);
  EXPECT_EQ(j["channels"][1]["level"], "danger");
  EXPECT_EQ(j["channels"][1]["operating_state"]["in_band"], true);
  EXPECT_EQ(j["channels"][0]["operating_state"]["in_band"], false);
  EXPECT_EQ(j["channels"][2]["operating_state"]["out_of_band_windows"], 14);
}

TEST(DdsMapping, StatusBeyondTheIdlMaximaIsCountedAsTruncated) {
  const auto snap = make_snapshot(torsion_topics_kMaxStatusSources + 2, torsion_topics_kMaxStatusChannels + 1,
                                  torsion_topics_kMaxDropReasons + 3);
  dds::StatusBuffers buffers;
  dds::Status st;
  dds::to_status(snap, "n", {}, buffers, st);
  EXPECT_EQ(st.sources._length, torsion_topics_kMaxStatusSources);
  EXPECT_EQ(st.channels._length, torsion_topics_kMaxStatusChannels);
  EXPECT_EQ(st.sources._buffer[0].drops._length, torsion_topics_kMaxDropReasons);
  // 2 sources + 1 channel + 3 drop reasons in each of the 16 sources sent.
  EXPECT_EQ(st.truncated, 2U + 1U + 3U * torsion_topics_kMaxStatusSources);
}

}  // namespace
