// SPDX-License-Identifier: Apache-2.0
#pragma once
// The encoder and counter card of Section 5.2: R lines per carrier revolution, a free-running
// counter clock f_counter, optional line-position errors, and the eq. 41 minimum-clock check.
//
// JSON (a channel's "encoder" block; every key optional):
//   { "lines_per_rev": 5000,            // R, integer >= 1
//     "counter_clock_hz": 80e6,         // f_counter, > 0
//     "line_error_rad": [ ... ],        // per-line angular position error, exactly R values, each
//                                       //   |e| < 0.45 * 2π/R (edges must stay in order)
//     "line_error_rms_rad": 0.0,        // or: errors drawn N(0, rms) from line_error_seed (ignored
//     "line_error_seed": 1,             //   when line_error_rad is given); same bound as above
//     "edge_jitter_s": 0.0,             // rms timing noise of each detected edge (virtual encoder
//     "edge_jitter_seed": 1,            //   only): comparator noise on the photodiode signal; < 0.1 of
//                                       //   the shortest edge interval expected
//     "nominal_shaft_hz": 0.0,          // f_shaft for the eq. 41 check (0 = unknown: no check)
//     "highest_order": 20,              // n_h, eq. 41
//     "speed_variation_hz": 0.5,        // Δf, eq. 41
//     "glitch_tolerance": 0.3,          // IasFromTicks: relative deviation from the running median
//                                       //   beyond which a tick count is flagged (0 < tol < 1)
//     "median_length": 9 }              // IasFromTicks: running-median length (odd, 3..63)

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "config/json_reader.hpp"

namespace torsion::encoder {

struct EncoderConfig {
  std::uint32_t lines_per_rev = 5000;   // R
  double counter_clock_hz = 80e6;       // f_counter
  // Line-position errors: either an explicit per-line array (size R) or an rms + seed.
  std::vector<double> line_error_rad;
  double line_error_rms_rad = 0.0;
  std::uint64_t line_error_seed = 1;
  // Edge-timing noise of the virtual encoder: each edge is detected at t + N(0, edge_jitter_s²).
  // A real encoder's edge is where a noisy analogue signal crosses the comparator threshold, so
  // its time scatters by σ_v / slew rate — nanoseconds to tens of nanoseconds. This broadband
  // noise is what a real IAS floor is made of; without it a simulated healthy gearbox is a set of
  // exact lines over a numerical floor (docs/model.md, "Measurement noise").
  double edge_jitter_s = 0.0;
  std::uint64_t edge_jitter_seed = 1;
  // eq. 41 check inputs (nominal_shaft_hz = 0: no check possible).
  double nominal_shaft_hz = 0.0;
  double highest_order = 20.0;
  double speed_variation_hz = 0.5;
  // Missing/extra edge detection in IasFromTicks.
  double glitch_tolerance = 0.3;
  std::uint32_t median_length = 9;
};

// Edge jitter of a typical optical encoder and comparator (tens of mV of noise on a signal slewing
// a few V/µs): what the simulator source, torsion-sim and torsion-canplay give their virtual
// encoders unless told otherwise. With the paper's encoder (R = 5000, 80 MHz) it makes the eq. 40
// IAS noise ≈ 9e-3 rad/s rms at 4.4 rev/s.
inline constexpr double kTypicalEdgeJitterS = 10e-9;

// Reads every key above with defaults, reports problems through `r`, calls r.finish().
void parse_encoder_config(config::ObjectReader& r, EncoderConfig& out);

// Throws std::invalid_argument naming the field when the config cannot work (R = 0, clock <= 0,
// wrong error-array size, errors too large for edge order, bad tolerance/median length).
// parse_encoder_config reports the same problems with pointers; constructors call this.
void validate(const EncoderConfig& cfg);

// The per-line position errors the virtual encoder applies (size R; zeros when none configured).
// Deterministic for a given seed; the generated set has zero mean.
[[nodiscard]] std::vector<double> expanded_line_errors(const EncoderConfig& cfg);

// eq. 41: f_counter > 4 (R f_shaft + n_h f_shaft + R Δf). Returns the right-hand side in Hz.
// Paper example (R = 5000, f_shaft = 4.4 Hz, n_h = 20, Δf = 0.5 Hz): 98 352 Hz (the text's
// "2.5 kHz" is an extraction/arithmetic garble; see NOTES.md).
[[nodiscard]] double minimum_counter_clock_hz(double lines_per_rev, double shaft_hz,
                                              double highest_order, double speed_variation_hz) noexcept;

// A warning text when counter_clock_hz <= the eq. 41 bound, else nullopt.
[[nodiscard]] std::optional<std::string> check_counter_clock(double counter_clock_hz, double lines_per_rev,
                                                             double shaft_hz, double highest_order,
                                                             double speed_variation_hz);
// The same, from a config's nominal_shaft_hz / highest_order / speed_variation_hz (nullopt when
// nominal_shaft_hz is 0).
[[nodiscard]] std::optional<std::string> check_counter_clock(const EncoderConfig& cfg);

// Quantisation bound of eq. 40 for one sample at speed ω: a count is off by less than one tick,
// so |ω_measured − ω_mean| < ω² R / (2π f_counter) · 1/(1 − ω R/(2π f_counter)).
// (First order: ω² R / (2π f); the factor is the exact correction, ~1 + 4e-5 for the paper.)
[[nodiscard]] double quantisation_bound_rad_s(double speed_rad_s, double lines_per_rev,
                                              double counter_clock_hz) noexcept;

}  // namespace torsion::encoder
