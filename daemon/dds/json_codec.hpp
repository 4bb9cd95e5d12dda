// SPDX-License-Identifier: Apache-2.0
#pragma once
// JSON renderings of torsion's topic samples (torsion-sub, tests, dashboards' debugging).
// Field names follow the IDL; enums become lower-case strings (e.g. "inner_race").

#include <string_view>

#include <nlohmann/json.hpp>

#include "daemon/dds/topics.hpp"

namespace torsion::daemon::dds {

[[nodiscard]] std::string_view diagnosis_name(torsion_topics_DiagnosisState state) noexcept;
[[nodiscard]] std::string_view family_name(torsion_topics_FaultFamily family) noexcept;
[[nodiscard]] std::string_view spectrum_kind_name(torsion_topics_SpectrumKind kind) noexcept;
[[nodiscard]] std::string_view run_state_name(torsion_topics_RunState state) noexcept;
[[nodiscard]] std::string_view severity_name(torsion_topics_AlarmSeverity severity) noexcept;
[[nodiscard]] std::string_view level_name(torsion_topics_AlarmLevel level) noexcept;
[[nodiscard]] std::string_view event_name(torsion_topics_AlarmEventKind kind) noexcept;
// Names of the set QUALITY_* bits, e.g. ["gap", "missing_edges"].
[[nodiscard]] nlohmann::json quality_flag_names(std::uint32_t flags);

[[nodiscard]] nlohmann::json to_json(const FaultIndicators& sample);
[[nodiscard]] nlohmann::json to_json(const OrderSpectrum& sample);
[[nodiscard]] nlohmann::json to_json(const Status& sample);
[[nodiscard]] nlohmann::json to_json(const Alarm& sample);

}  // namespace torsion::daemon::dds
