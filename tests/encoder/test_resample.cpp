// SPDX-License-Identifier: Apache-2.0
// Angle <-> time resampling against naive oracles and band-limited signals.
#include "encoder/resample.hpp"

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

using namespace torsion::encoder;

namespace {

constexpr double kPi = std::numbers::pi;

// Fractional index where the piecewise-linear coord reaches c: a plain linear scan.
double naive_index(const std::vector<double>& coord, double c) {
  for (std::size_t i = 0; i + 1 < coord.size(); ++i)
    if (c <= coord[i + 1]) return static_cast<double>(i) + (c - coord[i]) / (coord[i + 1] - coord[i]);
  return static_cast<double>(coord.size() - 1);
}

double band_limited(double u) { return std::sin(2 * kPi * 0.05 * u) + 0.5 * std::cos(2 * kPi * 0.21 * u + 0.3); }

}  // namespace

TEST(Resample, LinearMatchesANaiveInterpolator) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> step(0.2, 2.0), val(-1, 1);
  std::vector<double> coord(500), y(500);
  double c = 3.0;
  for (std::size_t i = 0; i < coord.size(); ++i) {
    coord[i] = c;
    c += step(rng);
    y[i] = val(rng);
  }
  Resampler lin;
  std::vector<double> out(2000);
  const double c0 = 3.0, dc = 0.37;
  const std::size_t n = lin.resample(coord, y, c0, dc, out);
  EXPECT_EQ(n, static_cast<std::size_t>(std::floor((coord.back() - c0) / dc)) + 1);
  for (std::size_t k = 0; k < n; ++k) {
    const double u = naive_index(coord, c0 + static_cast<double>(k) * dc);
    const auto i = std::min(static_cast<std::size_t>(u), coord.size() - 2);
    const double expect = y[i] + (u - static_cast<double>(i)) * (y[i + 1] - y[i]);
    ASSERT_NEAR(out[k], expect, 1e-12) << k;
  }
}

TEST(Resample, WindowedSincRecoversABandLimitedSignalOnAWarpedGrid) {
  // Source uniformly sampled in its own index; its coordinate in the other domain is warped, as
  // edge times are under a fluctuating speed.
  const std::size_t n = 4000;
  std::vector<double> coord(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i);
    coord[i] = u + 3.0 * std::sin(2 * kPi * u / 1000.0);
    y[i] = band_limited(u);
  }
  Resampler sinc({ResampleMethod::windowed_sinc, 16, 0.45, 8.0});
  Resampler lin;
  std::vector<double> a(6000), b(6000);
  const double c0 = 0.0, dc = 0.7;
  const std::size_t na = sinc.resample(coord, y, c0, dc, a);
  ASSERT_EQ(na, lin.resample(coord, y, c0, dc, b));
  double worst_sinc = 0, worst_lin = 0;
  for (std::size_t k = 0; k < na; ++k) {
    const double u = naive_index(coord, c0 + static_cast<double>(k) * dc);
    if (u < 20 || u > static_cast<double>(n) - 20) continue;  // kernel support inside the record
    // The oracle evaluates the source at the same fractional index (coord inverted linearly).
    worst_sinc = std::max(worst_sinc, std::abs(a[k] - band_limited(u)));
    worst_lin = std::max(worst_lin, std::abs(b[k] - band_limited(u)));
  }
  EXPECT_LT(worst_sinc, 2e-3);
  EXPECT_GT(worst_lin, 20 * worst_sinc);
}

TEST(Resample, WindowedSincDecimationDoesNotAlias) {
  const std::size_t n = 8000;
  std::vector<double> coord(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double u = static_cast<double>(i);
    coord[i] = u;
    y[i] = std::sin(2 * kPi * 0.02 * u) + std::sin(2 * kPi * 0.4 * u);  // 0.4 is above the output Nyquist
  }
  Resampler sinc({ResampleMethod::windowed_sinc, 16, 0.45, 8.0});
  Resampler lin;
  std::vector<double> a(n / 4), b(n / 4);
  const std::size_t na = sinc.resample(coord, y, 0.0, 4.1, a);
  lin.resample(coord, y, 0.0, 4.1, b);
  double worst_sinc = 0, worst_lin = 0;
  for (std::size_t k = 20; k + 20 < na; ++k) {
    const double c = static_cast<double>(k) * 4.1;
    worst_sinc = std::max(worst_sinc, std::abs(a[k] - std::sin(2 * kPi * 0.02 * c)));
    worst_lin = std::max(worst_lin, std::abs(b[k] - std::sin(2 * kPi * 0.02 * c)));
  }
  EXPECT_LT(worst_sinc, 0.02);  // the 0.4 cycles/sample line is removed, the 0.02 line kept
  EXPECT_GT(worst_lin, 0.5);    // linear interpolation folds it down
}

TEST(Resample, AngleToTimeAndBackAtConstantSpeed) {
  // Angle-domain speed samples (one per line) at their edge times; resample to time and back.
  const double w = 27.5, pitch = 2 * kPi / 5000;
  std::vector<double> t(10000), speed(10000);
  for (std::size_t i = 0; i < t.size(); ++i) {
    t[i] = static_cast<double>(i) * pitch / w;
    speed[i] = w + 0.01 * std::sin(2 * kPi * 40.0 * t[i]);
  }
  Resampler lin;
  const double fs = 20000.0;
  std::vector<double> timed(4000);
  const std::size_t nt = lin.resample(t, speed, 0.0, 1.0 / fs, timed);
  ASSERT_GT(nt, 3000u);
  for (std::size_t k = 0; k < nt; ++k) {
    const double tk = static_cast<double>(k) / fs;
    EXPECT_NEAR(timed[k], w + 0.01 * std::sin(2 * kPi * 40.0 * tk), 1e-5);
  }
  std::vector<double> angle(nt);
  integrate_angle(std::span<const double>(timed.data(), nt), fs, 0.0, angle);
  EXPECT_NEAR(angle[nt - 1], w * static_cast<double>(nt - 1) / fs, 1e-4);
}

TEST(Resample, RefusesBadOptionsAndDegenerateInput) {
  EXPECT_THROW(Resampler({ResampleMethod::windowed_sinc, 0, 0.45, 8.0}), std::invalid_argument);
  EXPECT_THROW(Resampler({ResampleMethod::windowed_sinc, 8, 0.6, 8.0}), std::invalid_argument);
  Resampler lin;
  std::vector<double> out(10);
  const std::vector<double> one{1.0};
  EXPECT_EQ(lin.resample(one, one, 1.0, 0.1, out), 0u);
  const std::vector<double> c{0.0, 1.0}, y{0.0, 2.0};
  EXPECT_EQ(lin.resample(c, y, -0.5, 0.1, out), 0u);  // c0 before the data
  EXPECT_EQ(lin.resample(c, y, 0.0, 0.0, out), 0u);
  EXPECT_EQ(lin.resample(c, y, 0.0, 0.25, out), 5u);
  EXPECT_DOUBLE_EQ(out[4], 2.0);
}
