// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the diagnostic chain says about one window: a fixed-size, trivially copyable record (no
// pointers, no heap), so the pipeline can copy it into a ring slot and the publisher can map it
// onto the FaultIndicators / OrderSpectrum topics. Capacities are compile-time maxima.

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace torsion::diag {

inline constexpr std::size_t kMaxFamilies = 6;
inline constexpr std::size_t kMaxHarmonics = 12;
inline constexpr std::size_t kMaxSpectrumBins = 2048;
inline constexpr int kMaxLpOrder = 400;
inline constexpr int kMaxMedLength = 256;

// Data-quality flags, a bit set. Upstream flags (set by the caller in WindowContext) are kept and
// the chain adds its own. kFatalFlags: the window was not analysed (diagnosis unknown).
namespace quality {
inline constexpr std::uint32_t kGap = 1u << 0;             // upstream: samples missing in the window
inline constexpr std::uint32_t kEncoderErrors = 1u << 1;   // upstream: missing/extra encoder edges
inline constexpr std::uint32_t kClipped = 1u << 2;         // samples stuck at the extremes
inline constexpr std::uint32_t kNonFinite = 1u << 3;       // NaN or infinity in the window
inline constexpr std::uint32_t kConstant = 1u << 4;        // zero variance
inline constexpr std::uint32_t kTooShort = 1u << 5;        // fewer samples than the chain needs
inline constexpr std::uint32_t kTooLong = 1u << 6;         // more samples than the chain was built for
inline constexpr std::uint32_t kBadRate = 1u << 7;         // sample rate missing, or families above Nyquist or below the resolution
inline constexpr std::uint32_t kNoSpeed = 1u << 8;         // no usable reference speed
inline constexpr std::uint32_t kSpeedMismatch = 1u << 9;   // measured speed far from nominal (> 20 %)
inline constexpr std::uint32_t kNarrowBand = 1u << 10;     // demodulation band too narrow for the first harmonics
inline constexpr std::uint32_t kLpFailed = 1u << 11;       // AR fit failed: raw window used
inline constexpr std::uint32_t kMedFailed = 1u << 12;      // MED failed: LP residual used
inline constexpr std::uint32_t kMedNotConverged = 1u << 13;   // MED stopped at its iteration cap
inline constexpr std::uint32_t kOutliers = 1u << 14;          // isolated spikes found and repaired before analysis
inline constexpr std::uint32_t kDropout = 1u << 15;           // a short run of stuck samples found and repaired
inline constexpr std::uint32_t kDenormal = 1u << 24;          // subnormal samples (flushed to zero): check the scaling
inline constexpr std::uint32_t kTruncated = 1u << 25;         // upstream: the file ended before its header said
inline constexpr std::uint32_t kEnvelopeFailed = 1u << 26;    // no envelope spectrum (e.g. constant MED output): diagnosis unknown
inline constexpr std::uint32_t kUpstreamMask = kGap | kEncoderErrors | kTruncated;
inline constexpr std::uint32_t kFatalFlags = kNonFinite | kConstant | kTooShort | kTooLong | kBadRate | kNoSpeed;
// Flags that leave a diagnosis standing but halve its confidence: what was analysed is not all
// the machine said (samples missing, stuck, clipped or cut).
inline constexpr std::uint32_t kDoubtFlags = kClipped | kGap | kEncoderErrors | kDropout | kTruncated;
// Name of one flag bit ("gap", "clipped", ...), or "" for an unknown bit.
const char* flag_name(std::uint32_t bit) noexcept;
}  // namespace quality

enum class FamilyKind : std::uint8_t { inner_race, outer_race, ball, cage, race_rotation };
const char* to_string(FamilyKind k) noexcept;

// unknown: the window could not be analysed (see flags); confidence is 0 then.
enum class DiagnosisState : std::uint8_t { healthy, inner_race, outer_race, ball, unknown };
const char* to_string(DiagnosisState s) noexcept;
inline constexpr std::size_t kFaultKinds = 3;  // inner_race, outer_race, ball (score order)

struct FamilyResult {
  FamilyKind kind = FamilyKind::inner_race;
  bool evaluated = false;         // false: above Nyquist / band, or window not analysed
  double expected_hz = 0;         // fundamental from kinematics at the window's reference speed
  double found_hz = 0;            // fundamental of the best-matching harmonic comb within the slip tolerance
  double expected_order = 0;      // expected_hz / reference speed
  double snr_db = 0;              // weighted mean of the harmonics' clipped SNRs against the local floor
  double sideband_snr_db = 0;     // mean clipped SNR of the family's sidebands (0 if it has none)
  std::uint8_t harmonics = 0;     // harmonics read
  std::uint8_t harmonics_found = 0;  // harmonics whose SNR >= kLineDetectDb
  std::array<float, kMaxHarmonics> harmonic_snr_db{};  // per harmonic (unclipped)
  std::array<float, kMaxHarmonics> harmonic_hz{};      // where each harmonic's peak was found
};
inline constexpr double kLineDetectDb = 10.0;

// The evidence behind a diagnosis (diag/classifier.hpp): for each fault hypothesis, the
// evidence of its own line pattern, that of the strongest rival pattern, and the score.
struct FaultEvidence {
  std::array<double, kFaultKinds> scores_db{};   // own - contrast_weight x rival, >= 0
  std::array<double, kFaultKinds> pattern_db{};  // evidence of the hypothesis's own lines
  std::array<double, kFaultKinds> rival_db{};    // strongest evidence of lines only a rival predicts
};

struct Diagnosis {
  DiagnosisState state = DiagnosisState::unknown;
  double confidence = 0;                           // 0..1
  std::array<double, kFaultKinds> scores_db{};    // inner_race, outer_race, ball
  std::array<double, kFaultKinds> pattern_db{};   // see FaultEvidence
  std::array<double, kFaultKinds> rival_db{};
};

// A one-sided amplitude spectrum on an order axis: bin k at k * order_step orders of the
// reference speed. Peak-held when decimated from the FFT grid, so lines keep their height.
struct OrderSpectrum {
  std::uint32_t bins = 0;
  double order_step = 0;
  std::array<float, kMaxSpectrumBins> amplitude{};
};

struct StageTimes {  // wall seconds of each stage of the last analyze()
  double checks_s = 0, lp_s = 0, med_s = 0, band_s = 0, envelope_s = 0, families_s = 0, spectra_s = 0, total_s = 0;
};

struct WindowResult {
  std::uint64_t sequence = 0;       // windows analysed by this chain so far (1-based)
  std::uint32_t flags = 0;          // quality:: bits
  std::uint32_t samples = 0;
  double sample_rate_hz = 0;        // effective rate of the window
  double reference_speed_hz = 0;    // speed the families scale with (carrier or rotating race)

  double rms = 0;                   // of the raw window, about zero (includes the mean)
  double crest_factor = 0;          // AC crest factor of the raw window
  double kurtosis_raw = 0;          // normalised 4th moment (Gaussian 3)
  double kurtosis_lp = 0;           // of the linear-prediction residual
  double kurtosis_med = 0;          // of the MED output
  int lp_order = 0;
  int med_iterations = 0;

  double band_low_hz = 0, band_high_hz = 0;  // demodulation band
  double band_sk = 0;                        // its spectral kurtosis

  std::uint8_t family_count = 0;
  std::array<FamilyResult, kMaxFamilies> families{};
  Diagnosis diagnosis;

  OrderSpectrum raw_spectrum;       // amplitude of the raw (mean-removed) window
  OrderSpectrum envelope_spectrum;  // squared-envelope spectrum of the demodulated band
  StageTimes times;
};
static_assert(std::is_trivially_copyable_v<WindowResult>);

// What the caller knows about a window besides its samples.
struct WindowContext {
  double sample_rate_hz = 0;   // time-sampled window: samples per second
  double samples_per_rev = 0;  // angle-sampled window (IAS from an encoder): samples per reference revolution;
                               // used when sample_rate_hz == 0, with speed_hz as the mean speed
  double speed_hz = 0;         // measured mean reference speed (carrier for a planet bearing); 0: nominal
  std::uint32_t quality = 0;   // upstream quality:: flags (gap, encoder errors)
};

}  // namespace torsion::diag
