// SPDX-License-Identifier: Apache-2.0
#pragma once
// JSON of the Fast DDS types that fastddsgen generates from the shipped IDL, in torsion-sub's
// layout (docs/topics.md, "torsion-sub"), so that the interop test can compare the two
// subscribers' samples field by field. Written against the IDL, not against torsion's code:
// a second, independent reading of the same types.

#include <nlohmann/json.hpp>

#include "torsion/fault_indicators.h"
#include "torsion/status.h"

namespace torsion::interop {

[[nodiscard]] nlohmann::json to_json(const torsion::topics::FaultIndicators& sample);
[[nodiscard]] nlohmann::json to_json(const torsion::topics::Status& sample);

}  // namespace torsion::interop
