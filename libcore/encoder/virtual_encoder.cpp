// SPDX-License-Identifier: Apache-2.0
#include "encoder/virtual_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace torsion::encoder {

VirtualEncoder::VirtualEncoder(const EncoderConfig& cfg, std::uint32_t initial_counter)
    : cfg_(cfg), line_pitch_rad_(0.0), initial_counter_(initial_counter), jitter_rng_(cfg.edge_jitter_seed) {
  validate(cfg_);
  line_error_rad_ = expanded_line_errors(cfg_);
  line_pitch_rad_ = 2.0 * std::numbers::pi / static_cast<double>(cfg_.lines_per_rev);
}

double VirtualEncoder::line_angle(std::int64_t k_abs) const noexcept {
  const std::int64_t r = static_cast<std::int64_t>(cfg_.lines_per_rev);
  const std::int64_t line = ((k_abs % r) + r) % r;
  return static_cast<double>(k_abs) * line_pitch_rad_ + line_error_rad_[static_cast<std::size_t>(line)];
}

double VirtualEncoder::solve_crossing(const CarrierState& a, const CarrierState& b, double angle) noexcept {
  // Cubic Hermite in s ∈ [0, 1]: θ(s) = h00 θa + h10 h ωa + h01 θb + h11 h ωb.
  const double h = b.t_s - a.t_s;
  const double m0 = a.speed_rad_s * h;
  const double m1 = b.speed_rad_s * h;
  auto theta = [&](double s) {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * a.angle_rad + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * b.angle_rad +
           (s3 - s2) * m1;
  };
  auto dtheta = [&](double s) {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * a.angle_rad + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * b.angle_rad +
           (3 * s2 - 2 * s) * m1;
  };
  // Safeguarded Newton on the bracket [lo, hi] with θ(lo) < angle <= θ(hi).
  double lo = 0.0, hi = 1.0;
  const double span = b.angle_rad - a.angle_rad;
  double s = span > 0.0 ? std::clamp((angle - a.angle_rad) / span, 0.0, 1.0) : 0.5;
  for (int it = 0; it < 60; ++it) {
    const double f = theta(s) - angle;
    if (f < 0.0) lo = s; else hi = s;
    if (hi - lo < 1e-15) break;
    const double d = dtheta(s);
    double next = d > 0.0 ? s - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) < 1e-15) { s = next; break; }
    s = next;
  }
  return a.t_s + s * h;
}

double VirtualEncoder::standard_normal() noexcept {
  auto uniform = [this] { return (static_cast<double>(jitter_rng_() >> 11) + 0.5) * 0x1.0p-53; };
  const double u1 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * uniform());
}

EncoderEdge VirtualEncoder::make_edge(double t_edge) noexcept {
  EncoderEdge e;
  e.edge_index = next_edge_index_;
  const std::int64_t r = static_cast<std::int64_t>(cfg_.lines_per_rev);
  e.line = static_cast<std::uint32_t>(((next_line_abs_ % r) + r) % r);
  e.t_s = t_edge;
  // The comparator fires at the noisy crossing time, in order.
  double t_latched = t_edge;
  if (cfg_.edge_jitter_s > 0.0) t_latched = std::max(t_edge + cfg_.edge_jitter_s * standard_normal(), latched_t_s_);
  latched_t_s_ = t_latched;
  // Counter ticks since t0: floor of elapsed · f (the counter advances on clock edges after t0).
  const double elapsed = std::max(0.0, t_latched - t0_s_);
  const auto total = static_cast<std::uint64_t>(std::floor(elapsed * cfg_.counter_clock_hz));
  e.latch = static_cast<std::uint32_t>(initial_counter_ + total);  // mod 2^32
  e.ticks = static_cast<std::uint32_t>(total - prev_ticks_total_);
  e.first_edge = next_edge_index_ == 0;
  prev_ticks_total_ = total;
  ++next_edge_index_;
  return e;
}

void VirtualEncoder::push(const CarrierState& s, std::vector<EncoderEdge>& out) {
  push(s, [&out](const EncoderEdge& e) { out.push_back(e); });
}

void VirtualEncoder::push(std::span<const CarrierState> s, std::vector<EncoderEdge>& out) {
  for (const CarrierState& c : s) push(c, out);
}

}  // namespace torsion::encoder
