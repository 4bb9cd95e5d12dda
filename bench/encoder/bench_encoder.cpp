// SPDX-License-Identifier: Apache-2.0
// Ticks -> IAS (eq. 40 with edge checks), the virtual encoder, and angle <-> time resampling.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "encoder/ias_from_ticks.hpp"
#include "encoder/resample.hpp"
#include "encoder/virtual_encoder.hpp"

using namespace torsion::encoder;

namespace {

void BM_IasFromTicks(benchmark::State& state) {
  std::mt19937 rng(1);
  std::uniform_int_distribution<int> q(-3, 3);
  std::vector<std::uint32_t> ticks(1 << 16);
  for (auto& t : ticks) t = static_cast<std::uint32_t>(3650 + q(rng));
  std::vector<IasSample> out(ticks.size());
  IasFromTicks ias(EncoderConfig{});
  std::uint64_t n = 0;
  for (auto _ : state) {
    n += ias.push_ticks(ticks, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
}

void BM_VirtualEncoder(benchmark::State& state) {
  // The simulator's output step (1e-4 s) at the paper's carrier speed: ~2.2 edges per sample.
  EncoderConfig cfg;
  cfg.line_error_rms_rad = 1e-5;
  std::uint64_t edges = 0, samples = 0;
  double t = 0;
  VirtualEncoder enc(cfg);
  const double w = 27.5;
  for (auto _ : state) {
    for (int i = 0; i < 10000; ++i) {
      t += 1e-4;
      enc.push(CarrierState{t, w * t + 1e-3 * std::sin(2700 * t), w + 2.7 * std::cos(2700 * t)},
               [&](const EncoderEdge& e) { edges += e.ticks > 0; });
    }
    samples += 10000;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(samples));
  state.counters["edges_per_s"] = benchmark::Counter(static_cast<double>(edges), benchmark::Counter::kIsRate);
}

void resample(benchmark::State& state, ResampleMethod method) {
  const std::size_t n = 65536;
  std::vector<double> coord(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    coord[i] = static_cast<double>(i) * 4.57e-5 * (1 + 1e-3 * std::sin(0.001 * static_cast<double>(i)));
    y[i] = std::sin(0.05 * static_cast<double>(i));
  }
  Resampler r({method, 16, 0.45, 8.0});
  std::vector<double> out(n);
  std::uint64_t total = 0;
  for (auto _ : state) {
    total += r.resample(coord, y, 0.0, 4.57e-5, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
}
void BM_ResampleLinear(benchmark::State& state) { resample(state, ResampleMethod::linear); }
void BM_ResampleWindowedSinc(benchmark::State& state) { resample(state, ResampleMethod::windowed_sinc); }

}  // namespace

BENCHMARK(BM_IasFromTicks);
BENCHMARK(BM_VirtualEncoder);
BENCHMARK(BM_ResampleLinear);
BENCHMARK(BM_ResampleWindowedSinc)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
