// SPDX-License-Identifier: Apache-2.0
#pragma once
// A synthetic bearing-fault window for tests, the benchmark and torsion-analyze --bench: a train
// of impulses at the fault frequency (with a little timing jitter, as slipping balls give),
// amplitude-modulated at up to two frequencies (a rotating race through the load zone, the cage),
// ringing a single lightly damped resonance, on top of deterministic gear-mesh lines and white
// Gaussian noise. Deterministic for a given seed. Not a model of a gearbox: the virtual gearbox
// lives in libcore/model.

#include <cstdint>
#include <span>

namespace torsion::diag {

struct SyntheticSignal {
  double sample_rate_hz = 20000;
  double offset = 0;             // DC (e.g. the mean speed of an IAS signal)
  double fault_hz = 0;           // impulse rate; 0: no impulses (healthy)
  double impulse_amplitude = 1;
  double jitter = 0.005;         // standard deviation of each impulse's timing, fraction of the period
  double mod1_hz = 0, mod1_depth = 0;  // impulse amplitude x (1 + depth cos(2 pi f t))
  double mod2_hz = 0, mod2_depth = 0;
  double resonance_hz = 3000;
  double damping_ratio = 0.05;
  double mesh_hz = 0;            // gear-mesh fundamental (0: none), with mesh_harmonics harmonics
  int mesh_harmonics = 3;
  double mesh_amplitude = 0;     // amplitude of the fundamental; harmonics fall as 1/n
  double noise_rms = 0.05;
  std::uint64_t seed = 1;
};

// Fills out (any length). Throws nothing; values must be sane (rates > 0).
void synthesize(const SyntheticSignal& s, std::span<float> out) noexcept;

}  // namespace torsion::diag
