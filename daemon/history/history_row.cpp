// SPDX-License-Identifier: Apache-2.0
// The trend history's columns and how each is filled from an AnalysisRecord (columns.hpp).
#include <iterator>
#include <string_view>

#include "daemon/history/columns.hpp"
#include "daemon/pipeline/result_ring.hpp"

namespace torsion::daemon::history {
namespace {

using pipeline::AnalysisRecord;
using T = ColumnType;
using A = Aggregate;

double state_value(diag::DiagnosisState s) noexcept { return static_cast<double>(static_cast<int>(s)); }

struct ColumnDef {
  Column column;
  double (*value)(const AnalysisRecord&) noexcept;
};

constexpr ColumnDef kDefs[] = {
    {{"window_index", T::integer, A::none, "windows analysed on the channel since the daemon started, 1-based"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.window_index); }},
    {{"window_s", T::real, A::none, "the window's duration, first to last sample, s"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.window_end_ns - r.window_start_ns) * 1e-9; }},
    {{"inner_race_score_db", T::real, A::min_mean_max, "fault score of the inner-race hypothesis, dB (docs/chain.md)"},
     [](const AnalysisRecord& r) noexcept { return r.result.diagnosis.scores_db[0]; }},
    {{"outer_race_score_db", T::real, A::min_mean_max, "fault score of the outer-race hypothesis, dB"},
     [](const AnalysisRecord& r) noexcept { return r.result.diagnosis.scores_db[1]; }},
    {{"ball_score_db", T::real, A::min_mean_max, "fault score of the rolling-element hypothesis, dB"},
     [](const AnalysisRecord& r) noexcept { return r.result.diagnosis.scores_db[2]; }},
    {{"kurtosis_raw", T::real, A::min_mean_max, "kurtosis of the raw window (Gaussian 3)"},
     [](const AnalysisRecord& r) noexcept { return r.result.kurtosis_raw; }},
    {{"kurtosis_lp", T::real, A::min_mean_max, "kurtosis after linear prediction"},
     [](const AnalysisRecord& r) noexcept { return r.result.kurtosis_lp; }},
    {{"kurtosis_med", T::real, A::min_mean_max, "kurtosis after minimum entropy deconvolution"},
     [](const AnalysisRecord& r) noexcept { return r.result.kurtosis_med; }},
    {{"mean_speed_rad_s", T::real, A::min_mean_max, "mean IAS of the window (the encoder's shaft: the carrier), rad/s"},
     [](const AnalysisRecord& r) noexcept { return r.mean_speed_rad_s; }},
    {{"reference_speed_hz", T::real, A::min_mean_max, "speed the fault frequencies scale with, Hz"},
     [](const AnalysisRecord& r) noexcept { return r.result.reference_speed_hz; }},
    {{"rms", T::real, A::min_mean_max, "RMS of the raw window, in the signal's unit"},
     [](const AnalysisRecord& r) noexcept { return r.result.rms; }},
    {{"crest_factor", T::real, A::min_mean_max, "AC crest factor of the raw window"},
     [](const AnalysisRecord& r) noexcept { return r.result.crest_factor; }},
    {{"band_low_hz", T::real, A::none, "lower edge of the demodulation band, Hz"},
     [](const AnalysisRecord& r) noexcept { return r.result.band_low_hz; }},
    {{"band_high_hz", T::real, A::none, "upper edge of the demodulation band, Hz"},
     [](const AnalysisRecord& r) noexcept { return r.result.band_high_hz; }},
    {{"diagnosis", T::state, A::fault_windows, "the window's own diagnosis"},
     [](const AnalysisRecord& r) noexcept { return state_value(r.result.diagnosis.state); }},
    {{"confidence", T::real, A::min_mean_max, "confidence of that diagnosis, [0, 1]"},
     [](const AnalysisRecord& r) noexcept { return r.result.diagnosis.confidence; }},
    {{"health", T::state, A::fault_windows, "hysteresis-filtered health state after the window"},
     [](const AnalysisRecord& r) noexcept { return state_value(r.health); }},
    {{"quality_flags", T::integer, A::nonzero, "diag::quality bits (docs/topics.md)"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.result.flags); }},
    {{"window_flags", T::integer, A::nonzero, "io::WindowFlag bits: gap, disorder, bad sample"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.window_flags); }},
    {{"level", T::integer, A::nonzero, "alarm level of the health after the window: 0 cleared, 1 alert, 2 danger"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(static_cast<int>(r.level)); }},
    {{"speed_band", T::integer, A::none, "the window's speed band (0 without bands), -1: in none, not judged"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.band_index); }},
    {{"out_of_band_windows", T::integer, A::none, "windows in no speed band so far on the channel"},
     [](const AnalysisRecord& r) noexcept { return static_cast<double>(r.out_of_band_windows); }},
    {{"latency_ms", T::real, A::min_mean_max, "window complete to result pushed: the daemon's cost of the window, ms"},
     [](const AnalysisRecord& r) noexcept { return r.latency_ms; }},
};
static_assert(std::size(kDefs) == kColumnCount, "columns.hpp: kColumnCount");
static_assert(std::string_view(kDefs[kWindowIndexColumn].column.name) == "window_index");

constexpr std::array<Column, kColumnCount> make_columns() {
  std::array<Column, kColumnCount> out{};
  for (std::size_t i = 0; i < kColumnCount; ++i) out[i] = kDefs[i].column;
  return out;
}
constexpr std::array<Column, kColumnCount> kColumns = make_columns();

}  // namespace

std::span<const Column> columns() noexcept { return kColumns; }

HistoryRow make_history_row(const AnalysisRecord& record) noexcept {
  HistoryRow row;
  row.channel = record.channel_index;
  row.t_ns = record.window_end_ns;
  for (std::size_t i = 0; i < kColumnCount; ++i) row.values[i] = kDefs[i].value(record);
  if (record.alarm.present) {
    row.event.present = true;
    row.event.previous = static_cast<std::uint8_t>(record.alarm.previous);
    row.event.state = static_cast<std::uint8_t>(record.alarm.state);
    row.event.confidence = record.alarm.confidence;
    row.event.windows_confirming = record.alarm.windows_confirming;
    row.event.kind = static_cast<std::uint8_t>(record.alarm.kind);
    row.event.level = static_cast<std::uint8_t>(record.alarm.level);
    row.event.has_score = record.alarm.fault >= 0;
    row.event.score_db = record.alarm.score_db;
    row.event.threshold_db = record.alarm.threshold_db;
    row.event.baseline_db = record.alarm.baseline_db;
  }
  return row;
}

std::vector<std::string> aggregate_column_names() {
  std::vector<std::string> out;
  for (const Column& c : kColumns) {
    const std::string n = c.name;
    switch (c.aggregate) {
      case Aggregate::none: break;
      case Aggregate::min_mean_max: out.insert(out.end(), {n + "_min", n, n + "_max"}); break;
      case Aggregate::fault_windows: out.push_back(n + "_fault_windows"); break;
      case Aggregate::nonzero: out.push_back(n + "_nonzero_windows"); break;
    }
  }
  return out;
}

}  // namespace torsion::daemon::history
