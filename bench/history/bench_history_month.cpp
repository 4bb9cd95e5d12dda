// SPDX-License-Identifier: Apache-2.0
// A simulated month of one channel through the history's real path: an AnalysisRecord per window
// at the daemon's default rate (one every 1.5 s: 65536-sample windows, hop 32768, at 5000 lines x
// 4.377 Hz), make_history_row, the writer's queue, one transaction per window (write_pending, as
// the writer thread does when windows come one by one), the hourly aging it triggers, with the
// default periods (7 days whole, 12 months of hours). Then the query torsion-trend runs over the
// whole month (HistoryReader::rows).
//
//   build/bench/history/bench_history_month --benchmark_filter=BM_HistoryMonth/30/  # the month (~5 min)
//   build/bench/history/bench_history_month --benchmark_filter=BM_HistoryMonth/2/ # 2 days, a quick look
//   TORSION_BENCH_HISTORY_DIR=DIR ... --benchmark_filter=BM_HistoryQuery          # the query again, on DIR
//
// Counters: db_MiB (file + WAL) after the month and at day 7, 14 and 21; write_p50_us /
// write_p99_us / write_max_us per window over the month (aging and checkpoints included), and
// p99 per week; query_ms (wall) and query_cpu_ms, and query_rows for the month. TORSION_BENCH_HISTORY_DIR=DIR keeps the
// database in DIR (for timing torsion-trend on it).
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "daemon/history/history_reader.hpp"
#include "daemon/history/history_writer.hpp"
#include "daemon/history/schema.hpp"
#include "daemon/pipeline/result_ring.hpp"

namespace {

using namespace torsion::daemon;
using Clock = std::chrono::steady_clock;

constexpr std::int64_t kWindowNs = 1'500'000'000;
constexpr std::int64_t kDayNs = 86'400'000'000'000;
constexpr std::int64_t kT0 = 1'798'761'600'000'000'000;  // 2027-01-01T00:00:00Z

double mib(const std::string& path) {
  double total = 0;
  for (const char* suffix : {"", "-wal"}) {
    struct stat st{};
    if (::stat((path + suffix).c_str(), &st) == 0) total += static_cast<double>(st.st_size);
  }
  return total / (1024.0 * 1024.0);
}

double cpu_ms() {  // this process's CPU time: the machine may be shared
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

double percentile(std::vector<float> v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// A window whose numbers drift like a monitored machine's: scores and kurtosis with noise.
void fill(pipeline::AnalysisRecord& r, std::uint64_t i) {
  const double x = static_cast<double>((i * 2654435761u) % 1000) / 1000.0;
  r.window_index = i + 1;
  r.window_end_ns = kT0 + static_cast<std::int64_t>(i) * kWindowNs;
  r.window_start_ns = r.window_end_ns - 2 * kWindowNs;
  r.mean_speed_rad_s = 27.5 + 0.2 * x;
  r.latency_ms = 40 + 10 * x;
  r.result.diagnosis.scores_db = {4 + 3 * x, 2 + x, 1 + x};
  r.result.kurtosis_raw = 3 + x;
  r.result.kurtosis_lp = 3.2 + x;
  r.result.kurtosis_med = 5 + 2 * x;
  r.result.diagnosis.state = torsion::diag::DiagnosisState::healthy;
  r.health = torsion::diag::DiagnosisState::healthy;
  r.result.diagnosis.confidence = 0.8 + 0.1 * x;
}

void BM_HistoryMonth(benchmark::State& state) {
  const auto days = static_cast<std::int64_t>(state.range(0));
  const std::uint64_t windows = static_cast<std::uint64_t>(days * kDayNs / kWindowNs);
  char tmpl[] = "/tmp/torsion-bench-history-XXXXXX";
  const char* keep = std::getenv("TORSION_BENCH_HISTORY_DIR");  // keeps the database there, for torsion-trend
  const std::string dir = keep != nullptr ? std::string(keep) : std::string(::mkdtemp(tmpl));
  const std::string path = history::history_path(dir);
  auto record = std::make_unique<pipeline::AnalysisRecord>();
  std::vector<float> cost_us;
  cost_us.reserve(windows);
  double query_ms = 0, query_cpu_ms = 0, db_day7 = 0, db_day14 = 0, db_day21 = 0;
  std::size_t query_rows = 0;
  for (auto _ : state) {
    {
      history::HistoryWriter w(dir, history::HistoryConfig{}, {"carrier"});
      for (std::uint64_t i = 0; i < windows; ++i) {
        fill(*record, i);
        (void)w.push(0, history::make_history_row(*record));
        const auto t0 = Clock::now();
        (void)w.write_pending();
        cost_us.push_back(std::chrono::duration<float, std::micro>(Clock::now() - t0).count());
        const std::int64_t day_ns = static_cast<std::int64_t>(i + 1) * kWindowNs;
        if (day_ns == 7 * kDayNs) db_day7 = mib(path);
        if (day_ns == 14 * kDayNs) db_day14 = mib(path);
        if (day_ns == 21 * kDayNs) db_day21 = mib(path);
      }
    }
    const auto q0 = Clock::now();
    const double cpu0 = cpu_ms();
    history::HistoryReader reader(path);
    history::TrendQuery q;
    q.channel = "carrier";
    query_rows = reader.rows(q, [](std::span<const history::FieldValue> v) { benchmark::DoNotOptimize(v.data()); });
    query_ms = std::chrono::duration<double, std::milli>(Clock::now() - q0).count();
    query_cpu_ms = cpu_ms() - cpu0;
  }
  const std::size_t per_day = static_cast<std::size_t>(kDayNs / kWindowNs);
  state.counters["db_MiB"] = mib(path);
  state.counters["db_MiB_day7"] = db_day7;
  state.counters["db_MiB_day14"] = db_day14;
  state.counters["db_MiB_day21"] = db_day21;
  state.counters["windows"] = static_cast<double>(windows);
  state.counters["write_p50_us"] = percentile(cost_us, 0.50);
  state.counters["write_p99_us"] = percentile(cost_us, 0.99);
  state.counters["write_max_us"] = *std::max_element(cost_us.begin(), cost_us.end());
  for (std::size_t week = 0; (week + 1) * 7 * per_day <= cost_us.size(); ++week) {  // flat once aging runs (day 7)
    const auto from = cost_us.begin() + static_cast<std::ptrdiff_t>(week * 7 * per_day);
    state.counters["write_p99_us_week" + std::to_string(week + 1)] =
        percentile({from, from + static_cast<std::ptrdiff_t>(7 * per_day)}, 0.99);
  }
  state.counters["query_ms"] = query_ms;
  state.counters["query_cpu_ms"] = query_cpu_ms;
  state.counters["query_rows"] = static_cast<double>(query_rows);
  if (keep == nullptr) std::filesystem::remove_all(dir);
}
BENCHMARK(BM_HistoryMonth)->Arg(30)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

// The query alone, over the database BM_HistoryMonth left in TORSION_BENCH_HISTORY_DIR.
void BM_HistoryQuery(benchmark::State& state) {
  const char* dir = std::getenv("TORSION_BENCH_HISTORY_DIR");
  if (dir == nullptr || !std::filesystem::exists(history::history_path(dir))) {
    state.SkipWithError("set TORSION_BENCH_HISTORY_DIR to a directory BM_HistoryMonth wrote");
    return;
  }
  std::size_t rows = 0;
  double cpu = 0;
  for (auto _ : state) {
    const double cpu0 = cpu_ms();
    history::HistoryReader reader(history::history_path(dir));
    history::TrendQuery q;
    q.channel = "carrier";
    rows = reader.rows(q, [](std::span<const history::FieldValue> v) { benchmark::DoNotOptimize(v.data()); });
    cpu += cpu_ms() - cpu0;
  }
  state.counters["query_rows"] = static_cast<double>(rows);
  state.counters["query_cpu_ms"] = cpu / static_cast<double>(state.iterations());
}
BENCHMARK(BM_HistoryQuery)->Iterations(5)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
