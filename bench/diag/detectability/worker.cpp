// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's windows: what the daemon sees, per window, and the threads that run them.
// A task runs the model once for all its columns (common random numbers, main.cpp).

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <numbers>
#include <random>
#include <span>
#include <string>
#include <thread>

#include "diag/chain.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "model/gearbox_simulator.hpp"
#include "study.hpp"

namespace torsion::detectability {
namespace {

// Every window slips a little (the tests' slip / fault cases); a fault window has the run's spall
// on planet 1.
model::FaultConfig fault_config(const Study& s, const Task& t) {
  model::FaultConfig f;
  f.slip.model = model::SlipModel::jitter;
  if (!t.healthy) {
    model::SpallConfig sp = model::default_spall(s.kind, 1);
    sp.length_m = s.runs[t.run].first;
    sp.depth_m = s.runs[t.run].second;
    f.spalls.push_back(sp);
  }
  return f;
}

encoder::EncoderConfig encoder_config(const EncoderCase& e, std::uint64_t seed) {
  encoder::EncoderConfig ec;
  ec.lines_per_rev = e.lines;
  ec.counter_clock_hz = e.counter_hz;
  ec.edge_jitter_s = e.jitter_s;
  ec.edge_jitter_seed = seed;
  return ec;
}

Outcome outcome_of(const diag::WindowResult& r, std::size_t target_score, std::uint32_t bad_edges) {
  Outcome o;
  o.state = r.diagnosis.state;
  o.flags = r.flags;
  o.bad_edges = bad_edges;
  o.target_score_db = static_cast<float>(r.diagnosis.scores_db[target_score]);
  o.band_low_hz = static_cast<float>(r.band_low_hz);
  o.band_high_hz = static_cast<float>(r.band_high_hz);
  o.kurtosis_lp = static_cast<float>(r.kurtosis_lp);
  o.kurtosis_med = static_cast<float>(r.kurtosis_med);
  for (std::size_t q = 0; q < diag::kFaultKinds; ++q)
    o.scores_db[q] = static_cast<float>(r.diagnosis.scores_db[q]);
  o.max_score_db = static_cast<float>(
      std::max({r.diagnosis.scores_db[0], r.diagnosis.scores_db[1], r.diagnosis.scores_db[2]}));
  return o;
}

// What IasFromTicks flagged in a window.
struct EdgeFaults {
  std::uint32_t mask = 0;   // kIasBadMask bits seen
  std::uint32_t count = 0;  // samples with any of them
};

// One window through one thread's chains (one per encoder, built on first use).
class Worker {
 public:
  explicit Worker(const Study& s) : s_(s), chains_(s.encoders.size()) {}

  // out: encoders x noise outcomes.
  void run(const Task& t, std::vector<Outcome>& out) {
    model::GearboxSimulator sim(s_.gearbox, fault_config(s_, t), t.seed);
    traj_.clear();
    for (std::size_t e = 0; e < s_.encoders.size(); ++e) {
      const EdgeFaults edges = measure_ias(sim, s_.encoders[e], t.seed);
      draw_noise(t.seed);
      for (std::size_t n = 0; n < s_.noise.size(); ++n) out[s_.column(e, n)] = analyze(e, n, edges);
    }
  }

 private:
  // The trajectory grows as the encoders need it, so every encoder sees the same one.
  void extend_trajectory(model::GearboxSimulator& sim, std::size_t n) {
    while (traj_.size() < n) {
      const std::size_t old = traj_.size();
      traj_.resize(old + 4096);
      sim.produce(std::span<model::CarrierSample>(traj_).subspan(old));
    }
  }

  // x_: one eq. 40 IAS sample per line, the encoder's window of them.
  EdgeFaults measure_ias(model::GearboxSimulator& sim, const EncoderCase& ecase, std::uint64_t seed) {
    const encoder::EncoderConfig ec = encoder_config(ecase, seed);
    encoder::VirtualEncoder enc(ec);
    encoder::IasFromTicks ias(ec);
    x_.clear();
    EdgeFaults edges;
    auto sink = [&](const encoder::EncoderEdge& edge) {
      if (edge.first_edge || x_.size() >= ecase.window) return;
      const encoder::IasSample o = ias.push_ticks(edge.ticks);
      if (o.flags & encoder::kIasBadMask) ++edges.count;
      edges.mask |= o.flags & encoder::kIasBadMask;
      x_.push_back(o.speed_rad_s);
    };
    for (std::size_t i = 0; x_.size() < ecase.window; ++i) {
      extend_trajectory(sim, i + 1);
      const auto& cs = traj_[i];
      enc.push(encoder::CarrierState{cs.t_s, cs.angle_rad, cs.speed_rad_s}, sink);
    }
    return edges;
  }

  // g_: the same standard-normal draw for every noise level (seeded by the window, not the level).
  void draw_noise(std::uint64_t seed) {
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 0x5DEECE66DULL);
    std::normal_distribution<double> gauss(0.0, 1.0);
    g_.resize(x_.size());
    for (double& v : g_) v = gauss(rng);
  }

  diag::Chain& chain_for(std::size_t e) {
    if (!chains_[e]) {
      const EncoderCase& ecase = s_.encoders[e];
      chains_[e] = std::make_unique<diag::Chain>(s_.chain, s_.machine, ecase.window,
                                                 s_.carrier_hz * static_cast<double>(ecase.lines));
    }
    return *chains_[e];
  }

  // The chain on x_ + noise level n, with the speed the daemon would measure (the window's mean).
  Outcome analyze(std::size_t e, std::size_t n, const EdgeFaults& edges) {
    const EncoderCase& ecase = s_.encoders[e];
    const double scale = s_.noise_ref_lines > 0 ? std::sqrt(ecase.lines / s_.noise_ref_lines) : 1.0;
    const double sigma = s_.noise[n] * scale;
    y_.resize(x_.size());
    double mean = 0;
    for (std::size_t i = 0; i < x_.size(); ++i) {
      const double v = x_[i] + sigma * g_[i];
      y_[i] = static_cast<float>(v);
      mean += v;
    }
    mean /= static_cast<double>(x_.size());
    diag::WindowContext ctx;
    ctx.samples_per_rev = ecase.lines;
    ctx.speed_hz = mean / (2 * std::numbers::pi);
    ctx.quality = edges.mask ? diag::quality::kEncoderErrors : 0u;
    return outcome_of(chain_for(e).analyze(y_, ctx), score_index(s_.kind), edges.count);
  }

  const Study& s_;
  std::vector<std::unique_ptr<diag::Chain>> chains_;
  std::vector<model::CarrierSample> traj_;
  std::vector<double> x_, g_;
  std::vector<float> y_;
};

// "d/total windows" on stderr about 50 times a run, with the time left at the rate so far.
void report_progress(std::size_t d, std::size_t total, std::chrono::steady_clock::time_point t_start) {
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const std::size_t step = std::max<std::size_t>(1, total / 50);
  if (d % step == 0 || d == total) {
    std::fprintf(stderr, "  %zu/%zu windows, %.0f s elapsed, ~%.0f s to go\n", d, total, el,
                 el / static_cast<double>(d) * static_cast<double>(total - d));
  }
}

}  // namespace

Outcomes run_workers(const Study& s, const std::vector<Task>& tasks, unsigned threads, bool quiet,
                     std::chrono::steady_clock::time_point t_start) {
  Outcomes results(tasks.size(), std::vector<Outcome>(s.columns()));
  if (!quiet) {
    std::fprintf(stderr,
                 "torsion-detectability: %zu windows (%zu healthy, %zu spall runs x %zu) x %zu encoders x "
                 "%zu noise levels, %u threads\n",
                 tasks.size(), s.healthy_windows, s.runs.size(), s.fault_windows, s.encoders.size(),
                 s.noise.size(), threads);
  }
  std::atomic<std::size_t> next{0}, done{0};
  std::mutex err_mutex, progress_mutex;
  std::string first_error;
  // Each thread takes the next task until none is left; a failure stops every thread.
  auto worker = [&] {
    try {
      Worker w(s);
      for (;;) {
        const std::size_t i = next.fetch_add(1);
        if (i >= tasks.size()) break;
        w.run(tasks[i], results[i]);
        const std::size_t d = done.fetch_add(1) + 1;
        if (!quiet) {
          const std::lock_guard lock(progress_mutex);
          report_progress(d, tasks.size(), t_start);
        }
      }
    } catch (const std::exception& e) {
      const std::lock_guard lock(err_mutex);
      if (first_error.empty()) first_error = e.what();
      next = tasks.size();
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!first_error.empty()) throw std::runtime_error(first_error);
  return results;
}

}  // namespace torsion::detectability
