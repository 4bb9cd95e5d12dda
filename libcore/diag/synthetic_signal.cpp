// SPDX-License-Identifier: Apache-2.0
#include "diag/synthetic_signal.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace torsion::diag {

void synthesize(const SyntheticSignal& s, std::span<float> out) noexcept {
  const double fs = s.sample_rate_hz;
  const double two_pi = 2 * std::numbers::pi;
  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const double t = static_cast<double>(i) / fs;
    double v = s.offset;
    if (s.mesh_hz > 0)
      for (int h = 1; h <= s.mesh_harmonics; ++h)
        v += s.mesh_amplitude / h * std::cos(two_pi * h * s.mesh_hz * t + 0.7 * h);
    v += s.noise_rms * gauss(rng);
    out[i] = static_cast<float>(v);
  }
  if (!(s.fault_hz > 0)) return;
  const double wn = two_pi * s.resonance_hz;
  const double zeta = s.damping_ratio;
  const double wd = wn * std::sqrt(std::max(1e-9, 1 - zeta * zeta));
  const auto ring = static_cast<std::size_t>(std::ceil(8.0 / (zeta * wn) * fs));  // ~ e^-8
  const double period = 1.0 / s.fault_hz;
  for (double t0 = 0.25 * period; t0 < static_cast<double>(out.size()) / fs; t0 += period) {
    const double tj = t0 + s.jitter * period * gauss(rng);
    const double a = s.impulse_amplitude * (1 + s.mod1_depth * std::cos(two_pi * s.mod1_hz * tj)) *
                     (1 + s.mod2_depth * std::cos(two_pi * s.mod2_hz * tj));
    const auto first = static_cast<std::size_t>(std::max(0.0, std::ceil(tj * fs)));
    for (std::size_t k = first; k < std::min(out.size(), first + ring); ++k) {
      const double dt = static_cast<double>(k) / fs - tj;
      out[k] += static_cast<float>(a * std::exp(-zeta * wn * dt) * std::sin(wd * dt));
    }
  }
}

}  // namespace torsion::diag
