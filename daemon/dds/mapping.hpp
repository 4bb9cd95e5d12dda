// SPDX-License-Identifier: Apache-2.0
#pragma once
// Pure mappings from the pipeline's records (daemon/pipeline, diag::WindowResult) onto the IDL
// samples. No DDS calls, no allocation for the per-window topics: sequences point into the
// caller's buffers or into the record itself, so the caller keeps those alive until written.

#include <array>
#include <string>
#include <vector>

#include "daemon/dds/topics.hpp"
#include "daemon/pipeline/result_ring.hpp"
#include "daemon/pipeline/status.hpp"

namespace torsion::daemon::dds {

using FamilyBuffer = std::array<torsion_topics_FamilyIndicator, torsion_topics_kMaxFaultFamilies>;
static_assert(diag::kMaxFamilies <= torsion_topics_kMaxFaultFamilies, "IDL family bound too small");

[[nodiscard]] torsion_topics_DiagnosisState to_idl(diag::DiagnosisState state) noexcept;
[[nodiscard]] torsion_topics_FaultFamily to_idl(diag::FamilyKind kind) noexcept;
[[nodiscard]] torsion_topics_RunState to_idl(pipeline::RunState state) noexcept;
[[nodiscard]] torsion_topics_AlarmLevel to_idl(diag::AlarmLevel level) noexcept;
[[nodiscard]] torsion_topics_AlarmEventKind to_idl(pipeline::AlarmKind kind) noexcept;
// "cleared", "alert", "danger" (diag::to_string names) → enum; anything else is LEVEL_CLEARED.
[[nodiscard]] torsion_topics_AlarmLevel level_from_name(std::string_view name) noexcept;
// "healthy", "inner_race", ... (diag::to_string names) → enum; anything else is DIAGNOSIS_UNKNOWN.
[[nodiscard]] torsion_topics_DiagnosisState diagnosis_from_name(std::string_view name) noexcept;
// diag::quality bits stay at bits 0..15, io::WindowFlag bits move to 16..23.
[[nodiscard]] std::uint32_t quality_flags(const pipeline::AnalysisRecord& record) noexcept;

// out.families points into `families`.
void to_fault_indicators(const pipeline::AnalysisRecord& record, FaultIndicators& out,
                         FamilyBuffer& families) noexcept;

// out.magnitudes points into `record` (read-only use by dds_write). false when the record holds
// no spectrum of that kind (bins == 0, e.g. the window was not analysed).
[[nodiscard]] bool to_order_spectrum(const pipeline::AnalysisRecord& record, torsion_topics_SpectrumKind kind,
                                     OrderSpectrum& out) noexcept;

// false when the record carries no Alarm event (state or level change, teach-in, re-teach).
[[nodiscard]] bool to_alarm(const pipeline::AnalysisRecord& record, Alarm& out) noexcept;

// Storage behind a Status sample, sized once for the IDL maxima.
struct StatusBuffers {
  StatusBuffers();
  std::vector<torsion_topics_SourceStatus> sources;
  std::vector<torsion_topics_ChannelStatus> channels;
  std::vector<std::array<torsion_topics_DropCount, torsion_topics_kMaxDropReasons>> source_drops;
  std::vector<std::array<torsion_topics_DropCount, torsion_topics_kMaxDropReasons>> source_counters;
  std::vector<std::array<torsion_topics_DropCount, torsion_topics_kMaxDropReasons>> channel_drops;
};

struct PublisherCounters {
  std::uint64_t published = 0;
  std::uint64_t errors = 0;
};

// out's sequences point into `buffers`. Entries beyond the IDL maxima are counted in
// out.truncated rather than sent.
void to_status(const pipeline::StatusSnapshot& snapshot, const std::string& node,
               const PublisherCounters& counters, StatusBuffers& buffers, Status& out) noexcept;

}  // namespace torsion::daemon::dds
