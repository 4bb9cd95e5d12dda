// SPDX-License-Identifier: Apache-2.0
#include "encoder/encoder_config.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

using namespace torsion;
using encoder::EncoderConfig;

namespace {

config::Problems parse(const char* text, EncoderConfig& cfg) {
  const auto j = nlohmann::json::parse(text);
  config::Problems problems;
  config::ObjectReader r(j, "/channels/0/encoder", problems);
  encoder::parse_encoder_config(r, cfg);
  return problems;
}

bool has_pointer(const config::Problems& p, const std::string& ptr) {
  for (const auto& e : p.list())
    if (e.pointer == ptr) return true;
  return false;
}

}  // namespace

TEST(EncoderConfig, DefaultsAreThePapersEncoderAndCard) {
  EncoderConfig cfg;
  const auto p = parse("{}", cfg);
  EXPECT_TRUE(p.empty()) << p.format("t");
  EXPECT_EQ(cfg.lines_per_rev, 5000u);
  EXPECT_EQ(cfg.counter_clock_hz, 80e6);
  EXPECT_NO_THROW(encoder::validate(cfg));
}

TEST(EncoderConfig, ReadsEveryKey) {
  EncoderConfig cfg;
  const auto p = parse(R"({"lines_per_rev": 4, "counter_clock_hz": 1e6, "line_error_rad": [0.01, -0.01, 0, 0.02],
      "line_error_seed": 7, "nominal_shaft_hz": 4.4, "highest_order": 10, "speed_variation_hz": 0.2,
      "glitch_tolerance": 0.2, "median_length": 5, "edge_jitter_s": 1e-8, "edge_jitter_seed": 3})",
                       cfg);
  EXPECT_TRUE(p.empty()) << p.format("t");
  EXPECT_EQ(cfg.lines_per_rev, 4u);
  EXPECT_DOUBLE_EQ(cfg.edge_jitter_s, 1e-8);
  EXPECT_EQ(cfg.edge_jitter_seed, 3u);
  EXPECT_EQ(cfg.line_error_rad.size(), 4u);
  EXPECT_EQ(cfg.line_error_seed, 7u);
  EXPECT_EQ(cfg.median_length, 5u);
  EXPECT_EQ(encoder::expanded_line_errors(cfg), cfg.line_error_rad);
}

TEST(EncoderConfig, ReportsEachBadKeyWithItsPointer) {
  EncoderConfig cfg;
  const auto p = parse(R"({"lines_per_rev": 0, "counter_clock_hz": -5, "median_length": 4, "glitch_tolerance": 1.5,
      "bogus": 1, "edge_jitter_s": -1e-9, "edge_jitter_seed": -2})",
                       cfg);
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/edge_jitter_s"));
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/edge_jitter_seed"));
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/lines_per_rev")) << p.format("t");
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/counter_clock_hz"));
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/median_length"));
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/glitch_tolerance"));
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/bogus"));
}

TEST(EncoderConfig, RefusesLineErrorsThatReorderEdges) {
  EncoderConfig cfg;
  auto p = parse(R"({"lines_per_rev": 4, "line_error_rad": [0, 0, 1.0, 0]})", cfg);
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/line_error_rad")) << p.format("t");
  cfg = {};
  p = parse(R"({"lines_per_rev": 4, "line_error_rad": [0, 0]})", cfg);
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/line_error_rad"));
  cfg = {};
  p = parse(R"({"line_error_rms_rad": 0.01})", cfg);  // pitch is 1.26e-3 rad
  EXPECT_TRUE(has_pointer(p, "/channels/0/encoder/line_error_rms_rad"));
  EncoderConfig bad;
  bad.line_error_rad = {0.1};
  EXPECT_THROW(encoder::validate(bad), std::invalid_argument);
  EncoderConfig noisy;
  noisy.edge_jitter_s = 2e-3;  // longer than any sensible edge interval
  EXPECT_THROW(encoder::validate(noisy), std::invalid_argument);
}

TEST(EncoderConfig, GeneratedLineErrorsAreDeterministicZeroMeanWithTheRms) {
  EncoderConfig cfg;
  cfg.line_error_rms_rad = 2e-5;
  cfg.line_error_seed = 42;
  const auto a = encoder::expanded_line_errors(cfg);
  const auto b = encoder::expanded_line_errors(cfg);
  ASSERT_EQ(a.size(), 5000u);
  EXPECT_EQ(a, b);
  double mean = 0, sq = 0;
  for (double v : a) mean += v;
  mean /= static_cast<double>(a.size());
  for (double v : a) sq += v * v;
  EXPECT_NEAR(mean, 0.0, 1e-18);
  EXPECT_NEAR(std::sqrt(sq / static_cast<double>(a.size())), 2e-5, 2e-5 * 0.05);
  cfg.line_error_seed = 43;
  EXPECT_NE(encoder::expanded_line_errors(cfg), a);
}

TEST(Eq41, PaperExampleGivesAbout98kHz) {
  // R = 5000, f_shaft = 4.4 Hz, n_h = 20, Δf = 0.5 Hz: 4 (22000 + 88 + 2500) = 98 352 Hz.
  EXPECT_NEAR(encoder::minimum_counter_clock_hz(5000, 4.4, 20, 0.5), 98352.0, 1e-6);
  EXPECT_NEAR(encoder::minimum_counter_clock_hz(1000, 10, 5, 1), 4 * (10000 + 50 + 1000), 1e-9);
}

TEST(Eq41, WarnsOnlyBelowTheBound) {
  EXPECT_FALSE(encoder::check_counter_clock(80e6, 5000, 4.4, 20, 0.5).has_value());
  const auto w = encoder::check_counter_clock(50e3, 5000, 4.4, 20, 0.5);
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("eq. 41"), std::string::npos) << *w;
  EXPECT_NE(w->find("98352"), std::string::npos) << *w;
  const double need = encoder::minimum_counter_clock_hz(5000, 4.4, 20, 0.5);
  EXPECT_TRUE(encoder::check_counter_clock(need, 5000, 4.4, 20, 0.5).has_value());  // not strictly above

  EncoderConfig cfg;
  EXPECT_FALSE(encoder::check_counter_clock(cfg).has_value());  // shaft speed unknown: no check
  cfg.nominal_shaft_hz = 4.4;
  cfg.counter_clock_hz = 2.5e3;  // the paper's garbled "2.5 kHz"
  EXPECT_TRUE(encoder::check_counter_clock(cfg).has_value());
}

TEST(QuantisationBound, MatchesTheFirstOrderFormula) {
  const double w = 27.5, r = 5000, f = 80e6;
  const double first_order = w * w * r / (2 * std::numbers::pi * f);
  const double b = encoder::quantisation_bound_rad_s(w, r, f);
  EXPECT_GT(b, first_order);
  EXPECT_NEAR(b, first_order, first_order * 1e-3);
  EXPECT_NEAR(first_order, 7.52e-3, 1e-4);
}
