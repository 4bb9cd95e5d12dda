// SPDX-License-Identifier: Apache-2.0
// torsion-false-alarms: an hour (or any time) of a healthy virtual gearbox through the daemon's
// path — model, virtual encoder (10 ns edge jitter), eq. 40, the shipped channel's windows
// (65,536 lines, hop 32,768) and chain (LP and MED fitted on the first window and held), the
// HealthMonitor with its defaults (20-window teach-in, hysteresis 3) — counting what would have
// raised an alarm. Prints one JSON object.
//
//   torsion-false-alarms [--seconds 3600] [--seed 1] [--no-slip]
//
// The figures a rig operator asks for: how many windows a healthy gearbox calls faulty (offline,
// each window judged alone; and by the monitor, against its baseline) and how many Alarms.
#include <chrono>
#include <cstdio>
#include <deque>
#include <numbers>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "diag/chain.hpp"
#include "diag/health_monitor.hpp"
#include "encoder/ias_from_ticks.hpp"
#include "encoder/virtual_encoder.hpp"
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"

namespace {

using namespace torsion;

constexpr std::size_t kWindow = 65536;  // configs/torsiond.json
constexpr std::size_t kHop = 32768;

diag::MachineConfig gearbox_machine(const model::GearboxSimulator& sim) {
  diag::MachineConfig m;
  m.rotating_race = diag::RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.teeth = sim.config().teeth;
  m.gearbox.planets = sim.config().planets;
  m.gearbox.carrier_speed_hz = sim.frequencies().carrier_hz;
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  m.bearing = model::BearingGeometry{};
  return m;
}

struct Tally {
  std::size_t windows = 0, offline_faults = 0, monitor_windows = 0, monitor_fault_votes = 0, alarms = 0;
  double max_offline_score = 0, max_relative_score = -1e300;
};

// One window through the chain and the monitor.
void judge(diag::Chain& chain, diag::HealthMonitor& monitor, const std::vector<float>& x, double lines_per_rev,
           Tally& t) {
  double mean = 0;
  for (float v : x) mean += v;
  mean /= static_cast<double>(x.size());
  diag::WindowContext ctx;
  ctx.samples_per_rev = lines_per_rev;
  ctx.speed_hz = mean / (2 * std::numbers::pi);
  const diag::WindowResult& r = chain.analyze(x, ctx);
  ++t.windows;
  if (r.diagnosis.state != diag::DiagnosisState::healthy) ++t.offline_faults;
  for (double s : r.diagnosis.scores_db) t.max_offline_score = std::max(t.max_offline_score, s);
  const bool judged = !monitor.teaching();
  const auto change = monitor.update(r);
  if (!judged) return;
  ++t.monitor_windows;
  if (monitor.last_vote() != diag::DiagnosisState::healthy) ++t.monitor_fault_votes;
  const auto mean_db = monitor.baseline_mean();
  for (std::size_t i = 0; i < diag::kFaultKinds; ++i)
    t.max_relative_score = std::max(t.max_relative_score, r.diagnosis.scores_db[i] - mean_db[i]);
  if (change && change->to != diag::DiagnosisState::healthy) ++t.alarms;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torsion-false-alarms: a healthy virtual gearbox through the daemon's path, counting alarms"};
  double seconds = 3600;
  std::uint64_t seed = 1;
  bool no_slip = false;
  app.add_option("--seconds", seconds, "simulated time")->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "slip and edge-jitter seed");
  app.add_flag("--no-slip", no_slip, "the paper's slip-free healthy bearing (default: slipping, as a real one)");
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  model::FaultConfig faults;
  if (!no_slip) faults.slip.model = model::SlipModel::jitter;
  model::GearboxSimulator sim(model::GearboxConfig{}, faults, seed);
  encoder::EncoderConfig ec;
  ec.edge_jitter_s = encoder::kTypicalEdgeJitterS;
  ec.edge_jitter_seed = seed;
  encoder::VirtualEncoder enc(ec);
  encoder::IasFromTicks ias(ec);
  diag::ChainParams params;  // configs/torsiond.json: the monitor's form
  params.lp.fit = diag::FitMode::baseline;
  params.med.fit = diag::FitMode::baseline;
  diag::Chain chain(params, gearbox_machine(sim), kWindow, sim.frequencies().carrier_hz * ec.lines_per_rev);
  diag::HealthMonitor monitor(diag::HealthMonitorParams{}, params.classifier);

  Tally t;
  std::deque<float> pending;
  std::vector<float> window(kWindow);
  std::vector<model::CarrierSample> chunk(2000);
  const auto samples = static_cast<std::size_t>(seconds * sim.sample_rate_hz());
  for (std::size_t done = 0; done < samples; done += chunk.size()) {
    sim.produce(chunk);
    for (const auto& cs : chunk)
      enc.push(encoder::CarrierState{cs.t_s, cs.angle_rad, cs.speed_rad_s}, [&](const encoder::EncoderEdge& e) {
        if (!e.first_edge) pending.push_back(static_cast<float>(ias.push_ticks(e.ticks).speed_rad_s));
      });
    while (pending.size() >= kWindow) {
      std::copy(pending.begin(), pending.begin() + kWindow, window.begin());
      judge(chain, monitor, window, ec.lines_per_rev, t);
      pending.erase(pending.begin(), pending.begin() + kHop);
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::ordered_json out{{"simulated_s", seconds},
                             {"slip", !no_slip},
                             {"seed", seed},
                             {"windows", t.windows},
                             {"offline_fault_windows", t.offline_faults},
                             {"max_offline_score_db", t.max_offline_score},
                             {"monitor_windows_after_teach_in", t.monitor_windows},
                             {"monitor_fault_votes", t.monitor_fault_votes},
                             {"max_score_above_baseline_mean_db", t.max_relative_score},
                             {"alarms", t.alarms},
                             {"final_state", diag::to_string(monitor.state())},
                             {"wall_s", wall}};
  std::printf("%s\n", out.dump(1).c_str());
  return 0;
}
