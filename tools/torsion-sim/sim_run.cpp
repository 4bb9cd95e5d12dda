// SPDX-License-Identifier: Apache-2.0
#include "sim_run.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

#include "encoder/virtual_encoder.hpp"
#include "sim_guard.hpp"
#include "sim_output.hpp"

namespace torsion::sim {

namespace {
void draw_progress(const std::string& label, double done_s, double total_s, double wall_s) {
  const int width = 30;
  const double frac = total_s > 0 ? std::min(done_s / total_s, 1.0) : 1.0;
  const int filled = static_cast<int>(frac * width);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(width, ' ');
  std::fprintf(stderr, "\r%s[%s] %3d%%  %.1f/%.1f s  %.1fx real time ", label.c_str(), bar.c_str(),
               static_cast<int>(frac * 100), done_s, total_s, wall_s > 0 ? done_s / wall_s : 0.0);
  std::fflush(stderr);
}
// White Gaussian measurement noise (Box–Muller on the raw 64-bit engine: the same file on every
// standard library for a given seed).
class WhiteNoise {
 public:
  WhiteNoise(double rms, std::uint64_t seed) : rms_(rms), rng_(seed ^ 0x9e3779b97f4a7c15ULL) {}
  double next() {
    auto uniform = [this] { return (static_cast<double>(rng_() >> 11) + 0.5) * 0x1.0p-53; };
    const double u1 = uniform();
    return rms_ * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * uniform());
  }

 private:
  double rms_;
  std::mt19937_64 rng_;
};

}  // namespace

namespace {

// Raw moments of the carrier IAS about the static speed (deviations are small: no cancellation).
struct Moments {
  double ref = 0, s1 = 0, s2 = 0, s3 = 0, s4 = 0, lo = 1e300, hi = -1e300;
  void add(const std::vector<model::CarrierSample>& buf) {
    for (const auto& x : buf) {
      const double d = x.speed_rad_s - ref;
      s1 += d;
      s2 += d * d;
      s3 += d * d * d;
      s4 += d * d * d * d;
      lo = std::min(lo, x.speed_rad_s);
      hi = std::max(hi, x.speed_rad_s);
    }
  }
  void finish(std::uint64_t total, RunSummary& r) const {
    if (total == 0) return;
    const double n = static_cast<double>(total);
    const double m = s1 / n;
    const double c2 = s2 / n - m * m;
    const double c4 = s4 / n - 4 * m * s3 / n + 6 * m * m * s2 / n - 3 * m * m * m * m;
    r.mean_carrier_speed_rad_s = ref + m;
    r.rms_deviation_rad_s = std::sqrt(std::max(c2, 0.0));
    r.kurtosis_raw = c2 > 0 ? c4 / (c2 * c2) : 0;
    r.peak_to_peak_rad_s = hi - lo;
  }
};

// The --edges file and the virtual encoder feeding it.
struct EdgeOutput {
  std::FILE* file = nullptr;
  std::unique_ptr<encoder::VirtualEncoder> enc;
  std::string path;

  EdgeOutput(const RunOptions& o, double nominal_shaft_hz) : path(o.edges) {
    if (path.empty()) return;
    encoder::EncoderConfig ec;
    ec.lines_per_rev = o.encoder_lines;
    ec.counter_clock_hz = o.counter_clock_hz;
    ec.edge_jitter_s = o.edge_jitter_s;
    ec.edge_jitter_seed = o.seed;
    ec.nominal_shaft_hz = nominal_shaft_hz;
    if (auto warn = encoder::check_counter_clock(ec)) std::fprintf(stderr, "torsion-sim: warning: %s\n", warn->c_str());
    enc = std::make_unique<encoder::VirtualEncoder>(ec);
    file = std::fopen(path.c_str(), "w");
    if (file == nullptr) throw std::runtime_error("cannot write '" + path + "'");
    std::fprintf(file, "# lines_per_rev=%u counter_clock_hz=%.0f\nedge_index,line,latch,ticks\n", o.encoder_lines,
                 o.counter_clock_hz);
  }
  ~EdgeOutput() {
    if (file != nullptr) std::fclose(file);
  }
  EdgeOutput(const EdgeOutput&) = delete;
  EdgeOutput& operator=(const EdgeOutput&) = delete;
  void push(const std::vector<model::CarrierSample>& buf) {
    if (!enc) return;
    for (const auto& x : buf)
      enc->push(encoder::CarrierState{x.t_s, x.angle_rad, x.speed_rad_s}, [&](const encoder::EncoderEdge& e) {
        std::fprintf(file, "%llu,%u,%u,%u\n", static_cast<unsigned long long>(e.edge_index), e.line, e.latch, e.ticks);
      });
  }
  void close() {
    if (file == nullptr) return;
    const int rc = std::fclose(file);
    file = nullptr;
    if (rc != 0) throw std::runtime_error("write failed on '" + path + "'");
  }
};

// --edges's size needs the solved speed (edges = lines x revolutions), so it is checked here,
// after the model's start-up and before the file is opened; --out is checked before the start-up.
void require_edge_space(const RunOptions& o, double shaft_hz) {
  if (o.edges.empty()) return;
  const double edges = o.seconds * o.encoder_lines * shaft_hz;
  require_free_space("--edges", o.edges, estimated_edge_bytes(edges));
}

bool stop_requested(const RunOptions& o) { return o.stop != nullptr && o.stop->load(std::memory_order_relaxed); }

}  // namespace

RunSummary run_simulation(const model::GearboxConfig& config, const RunOptions& o) {
  model::GearboxSimulator sim(config, o.seed);
  RunSummary r;
  r.startup_s = sim.stats().startup_wall_s;
  r.time_step_s = sim.stats().time_step_s;
  r.highest_mode_hz = sim.stats().highest_mode_hz;
  const double fs = sim.sample_rate_hz();
  const auto total = static_cast<std::uint64_t>(std::llround(o.seconds * fs));

  const double shaft_hz = sim.stats().static_speed_rad_s / (2 * std::numbers::pi);
  require_edge_space(o, shaft_hz);  // before any file is opened
  std::unique_ptr<IasWriter> writer;
  if (!o.out.empty()) writer = std::make_unique<IasWriter>(o.out, fs);
  EdgeOutput edges(o, shaft_hz);
  WhiteNoise noise(o.measurement_noise_rad_s, o.seed);
  std::vector<model::CarrierSample> measured;  // what is written when there is measurement noise
  Moments moments;
  moments.ref = sim.stats().static_speed_rad_s;
  const std::uint64_t rhs0 = sim.stats().rhs_evals;
  std::vector<model::CarrierSample> buf(std::min<std::uint64_t>(4000, std::max<std::uint64_t>(total, 1)));
  const auto t0 = std::chrono::steady_clock::now();
  std::uint64_t done = 0;
  auto last_draw = t0;
  // A stop request (SIGINT/SIGTERM) ends the run between blocks: what was written is closed
  // properly below (a valid WAV header) and the caller marks the sidecar as interrupted.
  while (done < total) {
    if (stop_requested(o)) {
      r.interrupted = true;
      break;
    }
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), total - done));
    buf.resize(n);
    sim.produce(buf);
    moments.add(buf);
    if (writer && o.measurement_noise_rad_s > 0) {
      measured = buf;
      for (auto& x : measured) x.speed_rad_s += noise.next();
      writer->write(measured);
    } else if (writer) {
      writer->write(buf);
    }
    edges.push(buf);
    done += n;
    const auto now = std::chrono::steady_clock::now();
    if (o.progress && (now - last_draw > std::chrono::milliseconds(200) || done == total)) {
      draw_progress(o.label, static_cast<double>(done) / fs, o.seconds, std::chrono::duration<double>(now - t0).count());
      last_draw = now;
    }
  }
  if (o.progress) std::fprintf(stderr, "\n");
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (writer) writer->close();
  if (edges.enc) r.edges = edges.enc->edges();
  edges.close();
  r.samples = done;
  r.simulated_s = static_cast<double>(done) / fs;
  r.realtime_factor = r.wall_s > 0 ? r.simulated_s / r.wall_s : 0;
  r.rhs_evals_per_sim_s = r.simulated_s > 0 ? static_cast<double>(sim.stats().rhs_evals - rhs0) / r.simulated_s : 0;
  moments.finish(done, r);
  r.frequencies = model::planetary_frequencies(config.teeth, config.bearing.geometry,
                                               r.mean_carrier_speed_rad_s / (2 * std::numbers::pi));
  return r;
}

}  // namespace torsion::sim
