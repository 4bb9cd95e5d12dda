// SPDX-License-Identifier: Apache-2.0
#include "diag/window_result.hpp"

namespace torsion::diag {

const char* quality::flag_name(std::uint32_t bit) noexcept {
  switch (bit) {
    case kGap: return "gap";
    case kEncoderErrors: return "encoder_errors";
    case kClipped: return "clipped";
    case kNonFinite: return "non_finite";
    case kConstant: return "constant";
    case kTooShort: return "too_short";
    case kTooLong: return "too_long";
    case kBadRate: return "bad_rate";
    case kNoSpeed: return "no_speed";
    case kSpeedMismatch: return "speed_mismatch";
    case kNarrowBand: return "narrow_band";
    case kLpFailed: return "lp_failed";
    case kMedFailed: return "med_failed";
    case kMedNotConverged: return "med_not_converged";
    case kOutliers: return "outliers";
    case kDropout: return "dropout";
    case kDenormal: return "denormal";
    case kTruncated: return "truncated";
    case kEnvelopeFailed: return "envelope_failed";
    default: return "";
  }
}

const char* to_string(FamilyKind k) noexcept {
  switch (k) {
    case FamilyKind::inner_race: return "inner_race";
    case FamilyKind::outer_race: return "outer_race";
    case FamilyKind::ball: return "ball";
    case FamilyKind::cage: return "cage";
    case FamilyKind::race_rotation: return "race_rotation";
  }
  return "?";
}

const char* to_string(DiagnosisState s) noexcept {
  switch (s) {
    case DiagnosisState::healthy: return "healthy";
    case DiagnosisState::inner_race: return "inner_race";
    case DiagnosisState::outer_race: return "outer_race";
    case DiagnosisState::ball: return "ball";
    case DiagnosisState::unknown: return "unknown";
  }
  return "?";
}

}  // namespace torsion::diag
