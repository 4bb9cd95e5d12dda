// SPDX-License-Identifier: Apache-2.0
// Issue 5 performance target: the daemon pipeline ingests the simulator's stream at 10x the
// paper's edge rate (5000 lines x 4.38 rev/s = 21.9 k edges/s; here ~219 k edges/s, realtime
// paced) with zero unreported loss, through the real loader, rings, eq. 40, windows and the real
// diagnostic chain. Reported counters:
//   edges_per_s       measured input rate into the channel ring
//   generated         samples the simulator produced
//   delivered         samples that reached the channel ring
//   reported_loss     every counted drop (plugin queue, ring, result ring) + discarded at stop
//   unreported_loss   generated - delivered - reported_loss (must be 0)
//   windows           windows analysed; chain_ms_mean / chain_ms_max per window
//   records           AnalysisRecords drained from the result ring (the bench stands in for dds-pub)
//   rss_mib           VmRSS at steady state (after warm-up, before stop)
// Run: build-*/bench/daemon/bench_daemon_ingest [--benchmark_min_time=...] (TORSION_BENCH_SECONDS
// sets the measured duration, default 10 s).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <string>
#include <thread>

#include "daemon/pipeline/pipeline.hpp"
#include "tests/support/paper_channel.hpp"

using namespace torsion::daemon::pipeline;

namespace {

double vm_rss_mib() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  return 0.0;
}

std::uint64_t find(const std::vector<DropCount>& d, const std::string& reason) {
  for (const auto& x : d)
    if (x.reason == reason) return x.count;
  return 0;
}

PipelineConfig make_config(double speed_factor) {
  PipelineConfig cfg;
  cfg.plugin_dir = TORSION_PLUGIN_BUILD_DIR;
  cfg.data_dir = TORSION_SOURCE_DIR;
  SourceSpec s;
  s.name = "sim0";
  s.plugin = "simulator";
  // loop_s: the live model is not required to run at 10x real time on a 2-core VM; 4 s of the
  // gearbox (17.5 revolutions) are simulated once and replayed with the angle continued.
  s.options = {{"mode", "realtime"}, {"fault", "inner"}, {"seed", 7}, {"speed_factor", speed_factor},
               {"loop_s", 4.0}, {"buffer_samples", 1 << 20}};
  cfg.sources.push_back(s);
  ChannelSpec c = torsion::test::paper_carrier_channel("carrier", 0, 4.377 * speed_factor);
  c.ring.overrun = torsion::io::OverrunPolicy::drop_oldest;
  cfg.channels.push_back(c);
  return cfg;
}

void BM_IngestSimulator(benchmark::State& state) {
  const double k = static_cast<double>(state.range(0));
  const char* env = std::getenv("TORSION_BENCH_SECONDS");
  const double seconds = env != nullptr ? std::atof(env) : 10.0;
  for (auto _ : state) {
    Pipeline p(make_config(k));
    p.start();
    // Stand in for the publisher: drain the result ring as dds-pub does.
    std::uint64_t records = 0;
    AnalysisRecord r;
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (std::chrono::steady_clock::now() < end) {
      while (p.results().try_pop(r)) ++records;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const double rss = vm_rss_mib();
    const StatusSnapshot mid = p.status();
    p.stop();
    while (p.results().try_pop(r)) ++records;
    const StatusSnapshot st = p.status();
    const SourceStatus& src = st.sources.at(0);
    const ChannelStatus& ch = st.channels.at(0);
    const std::uint64_t generated = find(src.drops, "samples_generated");
    const std::uint64_t reported = find(src.drops, "queue_overrun") + find(src.drops, "discarded_at_stop") +
                                   find(src.drops, "unrouted_channel") + find(ch.drops, "ring_overrun_newest");
    // Samples that reached the ring (evictions from it are counted separately below).
    const std::uint64_t delivered = ch.samples - find(ch.drops, "ring_overrun_newest");
    state.counters["edges_per_s"] = mid.channels.at(0).input_rate_hz;
    state.counters["generated"] = static_cast<double>(generated);
    state.counters["delivered"] = static_cast<double>(delivered);
    state.counters["reported_loss"] = static_cast<double>(reported + find(ch.drops, "ring_overrun_oldest") +
                                                       find(ch.drops, "result_ring_full"));
    state.counters["unreported_loss"] = static_cast<double>(generated) - static_cast<double>(delivered) -
                                        static_cast<double>(reported);
    state.counters["ring_evicted"] = static_cast<double>(find(ch.drops, "ring_overrun_oldest"));
    state.counters["windows"] = static_cast<double>(ch.windows);
    state.counters["records"] = static_cast<double>(records);
    state.counters["windows_skipped"] = static_cast<double>(ch.windows_skipped);
    state.counters["chain_ms_mean"] = ch.latency_mean_ms;
    state.counters["chain_ms_max"] = ch.latency_max_ms;
    state.counters["ring_fill"] = mid.channels.at(0).ring_fill;  // at the steady-state snapshot
    state.counters["rss_mib"] = rss;
    state.SetLabel(src.name + " " + to_string(src.state) + ", health " + ch.diagnosis);
  }
}

}  // namespace

BENCHMARK(BM_IngestSimulator)->Arg(1)->Arg(10)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

BENCHMARK_MAIN();
