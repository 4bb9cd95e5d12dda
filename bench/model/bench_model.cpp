// SPDX-License-Identifier: Apache-2.0
// The virtual gearbox's speed: full model (3 planets x 8 balls, 35 DOF) with an inner-race spall
// and slippage. Reported counters:
//   realtime_factor  simulated seconds per CPU second (start-up excluded)
//   rhs_per_sim_s    right-hand-side evaluations per simulated second
// and, separately, the start-up (validation, static solve, modes, 0.5 s settle).
#include <benchmark/benchmark.h>

#include <vector>

#include "model/gearbox_simulator.hpp"
#include "model/planetary_model.hpp"
#include "model/steady_state.hpp"

using namespace torsion::model;

namespace {
GearboxConfig faulty_config() {
  GearboxConfig c;
  c.faults.spalls.push_back(default_spall(FaultKind::inner_race, 1));
  c.faults.slip.model = SlipModel::jitter;
  return c;
}
}  // namespace

// One simulated second per iteration.
static void BM_SimulateOneSecond(benchmark::State& state) {
  GearboxSimulator sim(faulty_config(), 1);
  std::vector<CarrierSample> buf(static_cast<std::size_t>(sim.sample_rate_hz()));
  const auto rhs0 = sim.stats().rhs_evals;
  double seconds = 0;
  for (auto _ : state) {
    sim.produce(buf);
    benchmark::DoNotOptimize(buf.data());
    seconds += 1.0;
  }
  state.counters["realtime_factor"] = benchmark::Counter(seconds, benchmark::Counter::kIsRate);
  state.counters["rhs_per_sim_s"] = static_cast<double>(sim.stats().rhs_evals - rhs0) / seconds;
  state.counters["time_step_s"] = sim.stats().time_step_s;
  state.counters["highest_mode_hz"] = sim.stats().highest_mode_hz;
}
BENCHMARK(BM_SimulateOneSecond)->Unit(benchmark::kMillisecond)->MinTime(3.0);

// Start-up alone: validation, static steady state, linearised modes, 0.5 s settle.
static void BM_Startup(benchmark::State& state) {
  const auto c = faulty_config();
  for (auto _ : state) {
    GearboxSimulator sim(c, 1);
    benchmark::DoNotOptimize(sim.stats().rhs_evals);
  }
}
BENCHMARK(BM_Startup)->Unit(benchmark::kMillisecond);

// Start-up without the settle: what a caller pays before the first sample if settle_s = 0.
static void BM_SteadyStateAndModes(benchmark::State& state) {
  const auto c = faulty_config();
  for (auto _ : state) {
    PlanetaryModel m(c);
    const auto st = solve_steady_state(m);
    benchmark::DoNotOptimize(linear_modes(m, st.y).highest_mode_hz);
  }
}
BENCHMARK(BM_SteadyStateAndModes)->Unit(benchmark::kMillisecond);

// One right-hand-side evaluation.
static void BM_RightHandSide(benchmark::State& state) {
  PlanetaryModel m(faulty_config());
  auto st = solve_steady_state(m);
  std::vector<PlanetaryModel::Spall> spalls{m.resolve(default_spall(FaultKind::inner_race, 1), st.y.data())};
  m.set_spalls(spalls);
  std::vector<double> f(st.y.size());
  for (auto _ : state) {
    m.rhs(st.y.data(), f.data());
    benchmark::DoNotOptimize(f.data());
    st.y[PlanetaryModel::kThetaCarrier] += 1e-6;  // let the cage move as it does
  }
}
BENCHMARK(BM_RightHandSide);

BENCHMARK_MAIN();
