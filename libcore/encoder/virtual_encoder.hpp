// SPDX-License-Identifier: Apache-2.0
#pragma once
// Virtual encoder + counter card (Section 5.2).
//
// Fed the carrier's state at sample times (t_s, angle_rad, speed_rad_s), it finds every time the
// carrier angle crosses an encoder line, θ_k = k·2π/R + e_(k mod R) (e = line-position errors),
// with a cubic Hermite interpolant of angle between samples (angle and speed at both ends: the
// interpolant is C1 and edge times are accurate to O(Δt⁴ θ'''')), and reports each edge as a
// counter card does:
//
//  * latched form: a free-running 32-bit counter at f_counter, started at `initial_counter` at
//    the first sample's time, is latched at each edge: latch = (initial + floor((t_edge − t0)·f))
//    mod 2^32. The value wraps every 2^32 / f (53.7 s at 80 MHz).
//  * difference form: n_i = (latch_i − latch_(i−1)) mod 2^32, the number of clock ticks between
//    edges i−1 and i: the n_i of eq. 40. Unsigned modular subtraction removes wrap-around as long
//    as one edge interval is shorter than 2^32 ticks.
//
// Edge-timing noise (EncoderConfig::edge_jitter_s > 0): the counter latches each edge at
// t_edge + N(0, σ²), drawn from a seeded generator (deterministic per seed), never before the
// previous edge's latch time (edges cannot change order).
//
// Edge 0 is the first line crossed after the first sample; it has no predecessor, so its
// `ticks` is the count since the first sample (the counter start), flagged first_edge.
// Rotation must be forward (angle non-decreasing between samples): a segment whose end angle is
// below the highest angle reached yields no edges until the carrier passes it again.
// Not for the hot path of the daemon's analysis; the simulator source runs it in its own thread.
// No allocation per call after construction (the sink-based push).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "encoder/encoder_config.hpp"

namespace torsion::encoder {

// One carrier state sample (same layout as model::CarrierSample).
struct CarrierState {
  double t_s = 0.0;
  double angle_rad = 0.0;
  double speed_rad_s = 0.0;
};

struct EncoderEdge {
  std::uint64_t edge_index = 0;  // 0-based count of edges since the start (the angle index)
  std::uint32_t line = 0;        // which encoder line (edge_index + first line) mod R
  std::uint32_t latch = 0;       // counter value latched at this edge (wraps mod 2^32)
  std::uint32_t ticks = 0;       // n_i = latch − previous latch (mod 2^32)
  bool first_edge = false;       // edge 0: ticks counted from the counter start
  double t_s = 0.0;              // true (unquantised, jitter-free) edge time, for tests and diagnostics
};

class VirtualEncoder {
 public:
  // Throws std::invalid_argument (via validate) for an unusable config.
  explicit VirtualEncoder(const EncoderConfig& cfg, std::uint32_t initial_counter = 0);

  // Feeds the next carrier sample (t_s strictly increasing; a sample with t_s <= the previous
  // one is ignored and counted in rejected_samples()). Calls sink(const EncoderEdge&) for every
  // edge between the previous sample and this one, in order. The first sample only sets t0 and
  // the starting angle.
  template <class Sink>
  void push(const CarrierState& s, Sink&& sink);

  // Convenience: appends edges to `out`.
  void push(const CarrierState& s, std::vector<EncoderEdge>& out);
  void push(std::span<const CarrierState> s, std::vector<EncoderEdge>& out);

  [[nodiscard]] std::uint64_t edges() const noexcept { return next_edge_index_; }
  [[nodiscard]] std::uint64_t rejected_samples() const noexcept { return rejected_; }
  [[nodiscard]] const EncoderConfig& config() const noexcept { return cfg_; }

 private:
  // Angle of line crossing number `k_abs` (absolute line count from angle 0).
  [[nodiscard]] double line_angle(std::int64_t k_abs) const noexcept;
  // Time in [a.t_s, b.t_s] where the Hermite interpolant reaches `angle`.
  [[nodiscard]] static double solve_crossing(const CarrierState& a, const CarrierState& b, double angle) noexcept;
  [[nodiscard]] EncoderEdge make_edge(double t_edge) noexcept;
  // Standard normal deviate (Box–Muller on the raw 64-bit engine: the same on every library).
  [[nodiscard]] double standard_normal() noexcept;

  EncoderConfig cfg_;
  std::vector<double> line_error_rad_;
  double line_pitch_rad_;
  std::uint32_t initial_counter_;
  bool have_prev_ = false;
  CarrierState prev_{};
  double t0_s_ = 0.0;
  std::int64_t next_line_abs_ = 0;  // absolute index of the next line to cross
  std::uint64_t next_edge_index_ = 0;
  std::uint64_t prev_ticks_total_ = 0;  // counter ticks since t0 at the previous edge
  std::uint64_t rejected_ = 0;
  std::mt19937_64 jitter_rng_;
  double latched_t_s_ = -std::numeric_limits<double>::infinity();  // previous edge's latch time
};

template <class Sink>
void VirtualEncoder::push(const CarrierState& s, Sink&& sink) {
  if (!have_prev_) {
    have_prev_ = true;
    prev_ = s;
    t0_s_ = s.t_s;
    // First line strictly after the starting angle.
    next_line_abs_ = static_cast<std::int64_t>(std::floor(s.angle_rad / line_pitch_rad_)) + 1;
    while (line_angle(next_line_abs_ - 1) > s.angle_rad) --next_line_abs_;
    while (line_angle(next_line_abs_) <= s.angle_rad) ++next_line_abs_;
    return;
  }
  if (!(s.t_s > prev_.t_s)) {
    ++rejected_;
    return;
  }
  for (;;) {
    const double target = line_angle(next_line_abs_);
    if (target > s.angle_rad) break;
    sink(make_edge(solve_crossing(prev_, s, target)));
    ++next_line_abs_;
  }
  prev_ = s;
}

}  // namespace torsion::encoder
