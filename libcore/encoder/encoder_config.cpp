// SPDX-License-Identifier: Apache-2.0
#include "encoder/encoder_config.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>

namespace torsion::encoder {
namespace {

// Edges must stay in angular order: each line may move less than 0.45 pitch.
constexpr double kMaxErrorPitchFraction = 0.45;

double max_line_error_rad(std::uint32_t lines) {
  return kMaxErrorPitchFraction * 2.0 * std::numbers::pi / static_cast<double>(lines);
}

}  // namespace

void parse_encoder_config(config::ObjectReader& r, EncoderConfig& out) {
  r.optional("lines_per_rev", out.lines_per_rev, config::Range::closed(1, 1 << 24));
  r.optional("counter_clock_hz", out.counter_clock_hz, config::Range::positive());
  r.optional("line_error_rad", out.line_error_rad);
  r.optional("line_error_rms_rad", out.line_error_rms_rad, config::Range::non_negative());
  std::int64_t seed = static_cast<std::int64_t>(out.line_error_seed);
  r.optional("line_error_seed", seed, config::Range::non_negative());
  out.line_error_seed = static_cast<std::uint64_t>(seed);
  r.optional("edge_jitter_s", out.edge_jitter_s, config::Range::closed(0.0, 1e-3));
  std::int64_t jitter_seed = static_cast<std::int64_t>(out.edge_jitter_seed);
  r.optional("edge_jitter_seed", jitter_seed, config::Range::non_negative());
  out.edge_jitter_seed = static_cast<std::uint64_t>(jitter_seed);
  r.optional("nominal_shaft_hz", out.nominal_shaft_hz, config::Range::non_negative());
  r.optional("highest_order", out.highest_order, config::Range::non_negative());
  r.optional("speed_variation_hz", out.speed_variation_hz, config::Range::non_negative());
  r.optional("glitch_tolerance", out.glitch_tolerance, {0.0, 1.0, true, true});
  r.optional("median_length", out.median_length, config::Range::closed(3, 63));

  if (out.median_length % 2 == 0) r.report("median_length", "must be odd, got " + std::to_string(out.median_length));
  if (out.lines_per_rev >= 1) {
    const double limit = max_line_error_rad(out.lines_per_rev);
    if (!out.line_error_rad.empty()) {
      if (out.line_error_rad.size() != out.lines_per_rev) {
        r.report("line_error_rad", "expected " + std::to_string(out.lines_per_rev) +
                                       " values (one per line, lines_per_rev), got " +
                                       std::to_string(out.line_error_rad.size()));
      } else {
        for (std::size_t i = 0; i < out.line_error_rad.size(); ++i)
          if (std::abs(out.line_error_rad[i]) >= limit) {
            r.report("line_error_rad", "value " + std::to_string(i) + " exceeds 0.45 line pitch (" +
                                           std::to_string(limit) + " rad): edges would change order");
            break;
          }
      }
    }
    // 4 sigma of a normal stays below the limit.
    if (out.line_error_rms_rad * 4.0 >= limit)
      r.report("line_error_rms_rad", "must be below 0.45 line pitch / 4 = " + std::to_string(limit / 4.0) + " rad");
  }
  r.finish();
}

void validate(const EncoderConfig& cfg) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("encoder config: " + what); };
  if (cfg.lines_per_rev == 0) fail("lines_per_rev must be >= 1");
  if (!(cfg.counter_clock_hz > 0.0) || !std::isfinite(cfg.counter_clock_hz)) fail("counter_clock_hz must be > 0");
  const double limit = max_line_error_rad(cfg.lines_per_rev);
  if (!cfg.line_error_rad.empty()) {
    if (cfg.line_error_rad.size() != cfg.lines_per_rev) fail("line_error_rad must have lines_per_rev values");
    for (double e : cfg.line_error_rad)
      if (!(std::abs(e) < limit)) fail("line_error_rad values must be below 0.45 line pitch");
  }
  if (!(cfg.line_error_rms_rad >= 0.0) || cfg.line_error_rms_rad * 4.0 >= limit)
    fail("line_error_rms_rad must be in [0, 0.45 line pitch / 4)");
  if (!(cfg.edge_jitter_s >= 0.0 && cfg.edge_jitter_s <= 1e-3)) fail("edge_jitter_s must be in [0, 1e-3] s");
  if (!(cfg.glitch_tolerance > 0.0 && cfg.glitch_tolerance < 1.0)) fail("glitch_tolerance must be in (0, 1)");
  if (cfg.median_length < 3 || cfg.median_length > 63 || cfg.median_length % 2 == 0)
    fail("median_length must be odd in [3, 63]");
}

std::vector<double> expanded_line_errors(const EncoderConfig& cfg) {
  if (!cfg.line_error_rad.empty()) return cfg.line_error_rad;
  std::vector<double> e(cfg.lines_per_rev, 0.0);
  if (cfg.line_error_rms_rad <= 0.0) return e;
  std::mt19937_64 rng(cfg.line_error_seed);
  const double limit = max_line_error_rad(cfg.lines_per_rev) * 0.999;
  // Box–Muller on the raw 64-bit engine: reproducible across standard libraries.
  auto uniform = [&rng] { return (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53; };
  double mean = 0.0;
  for (std::size_t i = 0; i < e.size(); ++i) {
    const double v = std::sqrt(-2.0 * std::log(uniform())) * std::cos(2.0 * std::numbers::pi * uniform());
    e[i] = std::clamp(v * cfg.line_error_rms_rad, -limit, limit);
    mean += e[i];
  }
  mean /= static_cast<double>(e.size());
  for (double& v : e) v -= mean;
  return e;
}

double minimum_counter_clock_hz(double lines_per_rev, double shaft_hz, double highest_order,
                                double speed_variation_hz) noexcept {
  // eq. 41
  return 4.0 * (lines_per_rev * shaft_hz + highest_order * shaft_hz + lines_per_rev * speed_variation_hz);
}

std::optional<std::string> check_counter_clock(double counter_clock_hz, double lines_per_rev, double shaft_hz,
                                               double highest_order, double speed_variation_hz) {
  const double need = minimum_counter_clock_hz(lines_per_rev, shaft_hz, highest_order, speed_variation_hz);
  if (counter_clock_hz > need) return std::nullopt;
  std::ostringstream os;
  os << "counter clock " << counter_clock_hz << " Hz is not above the eq. 41 minimum " << need
     << " Hz = 4 (R f_shaft + n_h f_shaft + R Δf) for R = " << lines_per_rev << ", f_shaft = " << shaft_hz
     << " Hz, n_h = " << highest_order << ", Δf = " << speed_variation_hz
     << " Hz: IAS quantisation and speed-variation errors will be large";
  return os.str();
}

std::optional<std::string> check_counter_clock(const EncoderConfig& cfg) {
  if (cfg.nominal_shaft_hz <= 0.0) return std::nullopt;
  return check_counter_clock(cfg.counter_clock_hz, cfg.lines_per_rev, cfg.nominal_shaft_hz, cfg.highest_order,
                             cfg.speed_variation_hz);
}

double quantisation_bound_rad_s(double speed_rad_s, double lines_per_rev, double counter_clock_hz) noexcept {
  // n = Δt f + ε with |ε| < 1 and Δt = 2π / (R ω): ω_meas − ω = −ω ε / (Δt f + ε), so
  // |err| < ω / (Δt f − 1) = ω² R / (2π f) / (1 − ω R / (2π f)).
  const double x = speed_rad_s * lines_per_rev / (2.0 * std::numbers::pi * counter_clock_hz);
  return speed_rad_s * x / (1.0 - x);
}

}  // namespace torsion::encoder
