// SPDX-License-Identifier: Apache-2.0
// Virtual encoder + counter card against an analytic speed profile, and eq. 40 back to IAS.
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

using namespace torsion::encoder;

namespace {

constexpr double kPi = std::numbers::pi;

// ω(t) = ω0 + a sin(2π fm t), θ(t) = ω0 t + a/(2π fm) (1 − cos 2π fm t): a carrier with a
// torsional oscillation, the kind of speed profile the encoder has to follow.
struct Profile {
  double w0 = 27.5, a = 0.3, fm = 37.0;
  [[nodiscard]] double speed(double t) const { return w0 + a * std::sin(2 * kPi * fm * t); }
  [[nodiscard]] double angle(double t) const { return w0 * t + a / (2 * kPi * fm) * (1 - std::cos(2 * kPi * fm * t)); }
  // Time at which θ(t) = target (θ is strictly increasing): bisection, the obviously-right oracle.
  [[nodiscard]] double time_of(double target, double lo, double hi) const {
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
      const double mid = 0.5 * (lo + hi);
      (angle(mid) < target ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
};

std::vector<EncoderEdge> run(const EncoderConfig& cfg, const Profile& p, double seconds, double dt,
                             std::uint32_t initial_counter = 0) {
  VirtualEncoder enc(cfg, initial_counter);
  std::vector<EncoderEdge> edges;
  const auto n = static_cast<std::size_t>(seconds / dt);
  for (std::size_t i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) * dt;
    enc.push(CarrierState{t, p.angle(t), p.speed(t)}, edges);
  }
  return edges;
}

}  // namespace

TEST(VirtualEncoder, EdgeTimesAndCountsMatchTheAnalyticProfile) {
  EncoderConfig cfg;
  const Profile p;
  const auto edges = run(cfg, p, 1.0, 1e-4);
  const double pitch = 2 * kPi / cfg.lines_per_rev;
  const auto expected_edges = static_cast<std::size_t>(std::floor(p.angle(1.0) / pitch));
  ASSERT_EQ(edges.size(), expected_edges);
  std::size_t count_mismatch = 0;
  std::uint64_t prev_total = 0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const double k = static_cast<double>(i + 1);
    const double t_true = p.time_of(k * pitch, edges[i].t_s - 1e-6, edges[i].t_s + 1e-6);
    ASSERT_NEAR(edges[i].t_s, t_true, 1e-11) << "edge " << i;  // Hermite between 1e-4 s samples
    EXPECT_EQ(edges[i].edge_index, i);
    EXPECT_EQ(edges[i].line, static_cast<std::uint32_t>((i + 1) % cfg.lines_per_rev));
    EXPECT_EQ(edges[i].first_edge, i == 0);
    const auto total = static_cast<std::uint64_t>(std::floor(t_true * cfg.counter_clock_hz));
    const auto ticks = static_cast<std::uint32_t>(total - prev_total);
    prev_total = total;
    if (ticks != edges[i].ticks) {
      ++count_mismatch;  // only when t·f lies within ~1e-3 ticks of an integer
      EXPECT_LE(std::abs(static_cast<double>(ticks) - edges[i].ticks), 1.0);
    }
  }
  EXPECT_LE(count_mismatch, edges.size() / 200);
}

// Quantisation bound (eq. 40): the card counts n = floor(T_i f) − floor(T_(i−1) f) = Δt f + ε with
// |ε| < 1, Δt = 2π/(R ω̄) the true interval (ω̄ its mean speed). So ω_meas = 2π f/(R n) =
// ω̄ Δt f / (Δt f + ε), ω_meas − ω̄ = −ω̄ ε/(Δt f + ε), and |ω_meas − ω̄| < ω̄ / (Δt f − 1)
// = ω̄² R/(2π f) / (1 − ω̄ R/(2π f)) — to first order ±ω² R/(2π f) (7.5 mrad/s for the paper).
TEST(IasFromTicks, Eq40ReproducesTheSpeedProfileWithinTheQuantisationBound) {
  EncoderConfig cfg;
  const Profile p;
  const auto edges = run(cfg, p, 2.0, 1e-4);
  IasFromTicks ias(cfg);
  const double pitch = 2 * kPi / cfg.lines_per_rev;
  double worst_ratio = 0.0;
  double prev_t = 0.0;
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const IasSample s = ias.push_ticks(edges[i].ticks, edges[i].first_edge ? kIasFirstEdge : 0);
    ASSERT_EQ(s.angle_index, i);
    const double t_true = p.time_of(static_cast<double>(i + 1) * pitch, edges[i].t_s - 1e-6, edges[i].t_s + 1e-6);
    if (i > 0) {
      EXPECT_EQ(s.flags & kIasBadMask, 0u) << "sample " << i;
      const double mean_speed = pitch / (t_true - prev_t);
      const double bound = quantisation_bound_rad_s(mean_speed, cfg.lines_per_rev, cfg.counter_clock_hz);
      const double err = std::abs(s.speed_rad_s - mean_speed);
      ASSERT_LE(err, bound * (1 + 1e-6)) << "sample " << i;
      worst_ratio = std::max(worst_ratio, err / bound);
      // Time from accumulated counts is within one tick of the true edge time.
      EXPECT_NEAR(s.t_s, t_true, 1.0 / cfg.counter_clock_hz);
    }
    prev_t = t_true;
  }
  EXPECT_GT(worst_ratio, 0.8);  // the bound is tight: errors reach it
  EXPECT_EQ(ias.stats().outliers + ias.stats().extra_edges + ias.stats().missing_edges, 0u);
}

TEST(IasFromTicks, QuantisationShrinksWithAFasterClock) {
  const Profile p;
  double rms[2] = {0, 0};
  const double clocks[2] = {1e6, 80e6};
  for (int c = 0; c < 2; ++c) {
    EncoderConfig cfg;
    cfg.counter_clock_hz = clocks[c];
    const auto edges = run(cfg, p, 0.5, 1e-4);
    IasFromTicks ias(cfg);
    const double pitch = 2 * kPi / cfg.lines_per_rev;
    double sq = 0, prev_t = 0;
    for (std::size_t i = 0; i < edges.size(); ++i) {
      const IasSample s = ias.push_ticks(edges[i].ticks, edges[i].first_edge ? kIasFirstEdge : 0);
      const double t = p.time_of(static_cast<double>(i + 1) * pitch, edges[i].t_s - 1e-6, edges[i].t_s + 1e-6);
      if (i > 0) sq += std::pow(s.speed_rad_s - pitch / (t - prev_t), 2);
      prev_t = t;
    }
    rms[c] = std::sqrt(sq / static_cast<double>(edges.size() - 1));
  }
  EXPECT_GT(rms[0] / rms[1], 40.0);  // ~80× (error ∝ 1/f)
}

TEST(VirtualEncoder, LatchedCounterWrapsAndDifferencesStayRight) {
  EncoderConfig cfg;
  const Profile p;
  const std::uint32_t start = 0xFFFFFFFFu - 2'000'000u;  // wraps after 25 ms at 80 MHz
  const auto wrapped = run(cfg, p, 0.1, 1e-4, start);
  const auto plain = run(cfg, p, 0.1, 1e-4, 0);
  ASSERT_EQ(wrapped.size(), plain.size());
  bool saw_wrap = false;
  IasFromTicks from_latch(cfg), from_ticks(cfg);
  IasSample a;
  ASSERT_FALSE(from_latch.push_latch(wrapped[0].latch, a));  // the first latch is the reference
  for (std::size_t i = 0; i < wrapped.size(); ++i) {
    EXPECT_EQ(wrapped[i].ticks, plain[i].ticks);
    EXPECT_EQ(wrapped[i].latch, static_cast<std::uint32_t>(plain[i].latch + start));
    if (i > 0 && wrapped[i].latch < wrapped[i - 1].latch) saw_wrap = true;
    if (i > 0) {
      ASSERT_TRUE(from_latch.push_latch(wrapped[i].latch, a));
      const IasSample b = from_ticks.push_ticks(wrapped[i].ticks);
      EXPECT_EQ(a.ticks, b.ticks);
      EXPECT_EQ(a.speed_rad_s, b.speed_rad_s);
      EXPECT_EQ(a.angle_index, b.angle_index);
    }
  }
  EXPECT_TRUE(saw_wrap);
}

TEST(VirtualEncoder, LineErrorsMoveEdgesToTheirLinePositions) {
  EncoderConfig cfg;
  cfg.lines_per_rev = 100;
  cfg.line_error_rms_rad = 1e-3;  // pitch 6.3e-2 rad
  cfg.line_error_seed = 3;
  const auto err = expanded_line_errors(cfg);
  const Profile p;
  const auto edges = run(cfg, p, 0.5, 1e-4);
  const double pitch = 2 * kPi / cfg.lines_per_rev;
  ASSERT_GT(edges.size(), 200u);
  // Line 0 sits at err[0]: when that is > 0 it is the first line after angle 0.
  const std::size_t k0 = err[0] > 0 ? 0 : 1;
  ASSERT_EQ(edges[0].line, k0);
  for (std::size_t i = 0; i < edges.size(); ++i) {
    ASSERT_EQ(edges[i].line, (i + k0) % cfg.lines_per_rev);
    const double k = static_cast<double>(i + k0);
    const double target = k * pitch + err[edges[i].line];
    EXPECT_NEAR(edges[i].t_s, p.time_of(target, edges[i].t_s - 1e-3, edges[i].t_s + 1e-3), 1e-10);
  }
}

TEST(VirtualEncoder, IgnoresNonIncreasingTimesAndStartsMidRevolution) {
  EncoderConfig cfg;
  cfg.lines_per_rev = 10;
  VirtualEncoder enc(cfg);
  std::vector<EncoderEdge> edges;
  const double pitch = 2 * kPi / 10;
  enc.push(CarrierState{0.0, 2.5 * pitch, 1.0}, edges);
  enc.push(CarrierState{0.0, 2.6 * pitch, 1.0}, edges);  // same time: rejected
  EXPECT_EQ(enc.rejected_samples(), 1u);
  // Constant speed 1 rad/s from 2.5 pitches: next line is line 3 at 0.5 pitch later.
  enc.push(CarrierState{2.0 * pitch, 4.5 * pitch, 1.0}, edges);
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].line, 3u);
  EXPECT_NEAR(edges[0].t_s, 0.5 * pitch, 1e-12);
  EXPECT_NEAR(edges[1].t_s, 1.5 * pitch, 1e-12);
  EXPECT_EQ(edges[1].ticks, static_cast<std::uint32_t>(std::floor(1.5 * pitch * 80e6)) -
                                static_cast<std::uint32_t>(std::floor(0.5 * pitch * 80e6)));
}

// Edge jitter: each edge is latched at t + N(0, σ²). With σ much larger than the counter period the
// latch error is (nearly) Gaussian, so the tick-count error n_i − (t_i − t_(i−1)) f has the rms of a
// difference of two independent latch errors: √2 σ f; the true edge times are untouched.
TEST(VirtualEncoder, EdgeJitterHasTheConfiguredRmsAndKeepsEdgesInOrder) {
  EncoderConfig cfg;
  cfg.edge_jitter_s = 200e-9;  // 16 counter periods at 80 MHz: quantisation adds only 1/12 tick²
  const Profile p;
  const auto ideal = run(EncoderConfig{}, p, 0.5, 1e-4);
  const auto jittered = run(cfg, p, 0.5, 1e-4);
  ASSERT_EQ(ideal.size(), jittered.size());
  double sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 1; i < jittered.size(); ++i) {
    EXPECT_EQ(jittered[i].t_s, ideal[i].t_s) << i;
    EXPECT_GT(jittered[i].ticks, 0u) << i;  // never out of order at 45 µs edge spacing
    const double err = static_cast<double>(jittered[i].ticks) - (ideal[i].t_s - ideal[i - 1].t_s) * cfg.counter_clock_hz;
    sum2 += err * err;
    ++n;
  }
  const double rms_ticks = std::sqrt(sum2 / static_cast<double>(n));
  const double expected = std::sqrt(2.0 * std::pow(cfg.edge_jitter_s * cfg.counter_clock_hz, 2) + 1.0 / 6.0);
  EXPECT_NEAR(rms_ticks, expected, 0.03 * expected);  // ~13 700 edges: 1 % standard error
}

TEST(VirtualEncoder, EdgeJitterIsDeterministicPerSeed) {
  EncoderConfig cfg;
  cfg.edge_jitter_s = 20e-9;
  const Profile p;
  const auto a = run(cfg, p, 0.1, 1e-4);
  const auto b = run(cfg, p, 0.1, 1e-4);
  cfg.edge_jitter_seed = 2;
  const auto c = run(cfg, p, 0.1, 1e-4);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].latch, b[i].latch) << i;
    differ += a[i].latch != c[i].latch ? 1 : 0;
  }
  EXPECT_GT(differ, a.size() / 2);
}

// A jitter as large as the edge spacing cannot reorder edges: a latch never precedes the last one.
TEST(VirtualEncoder, HugeJitterNeverReordersEdges) {
  EncoderConfig cfg;
  cfg.edge_jitter_s = 100e-6;  // twice the edge spacing
  const Profile p;
  const auto edges = run(cfg, p, 0.05, 1e-4);
  ASSERT_GT(edges.size(), 100u);
  std::uint64_t total = 0;
  for (std::size_t i = 1; i < edges.size(); ++i) {
    total += edges[i].ticks;
    EXPECT_LT(edges[i].ticks, 0x80000000u) << "negative interval at edge " << i;
  }
  EXPECT_GT(total, 0u);
}
