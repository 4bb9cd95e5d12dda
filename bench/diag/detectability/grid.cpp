// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's grid: the encoders and spalls swept, and the order the windows run in.

#include <cmath>
#include <cstdlib>

#include "config/json_reader.hpp"
#include "format.hpp"
#include "model/gearbox_simulator.hpp"
#include "study.hpp"

namespace torsion::detectability {
namespace {

diag::MachineConfig gearbox_machine(const model::GearboxSimulator& sim) {  // as the tests build it
  diag::MachineConfig m;
  m.rotating_race = diag::RotatingRace::outer;
  m.has_gearbox = true;
  m.gearbox.teeth = sim.config().teeth;
  m.gearbox.planets = sim.config().planets;
  m.gearbox.carrier_speed_hz = sim.frequencies().carrier_hz;
  m.shaft_speed_hz = m.race_speed_hz(m.gearbox.carrier_speed_hz);
  m.bearing = sim.config().bearing.geometry;
  return m;
}

// A healthy model run validates the gearbox and gives the frequencies and the output rate.
void probe_model(Study& s) {
  model::GearboxSimulator probe(s.gearbox, model::FaultConfig{}, 1);
  s.carrier_hz = probe.frequencies().carrier_hz;
  s.fs = probe.sample_rate_hz();
  s.machine = gearbox_machine(probe);
}

EncoderCase encoder_case(double lines, double counter_mhz, double jitter_ns, const Options& opt,
                         double carrier_hz) {
  EncoderCase e;
  e.lines = static_cast<std::uint32_t>(lines);
  e.counter_hz = counter_mhz * 1e6;
  e.jitter_s = jitter_ns * 1e-9;
  e.window = opt.window_seconds > 0
                 ? static_cast<std::size_t>(std::lround(opt.window_seconds * carrier_hz * lines))
                 : opt.window;
  encoder::EncoderConfig ec;
  ec.lines_per_rev = e.lines;
  ec.counter_clock_hz = e.counter_hz;
  ec.edge_jitter_s = e.jitter_s;
  encoder::validate(ec);
  return e;
}

// Every (R, f_counter, jitter), R outermost.
void add_encoders(Study& s, const Options& opt) {
  for (double r : opt.lines) {
    if (r != std::floor(r) || r > 1e7) throw BadArguments("--lines: integers only");
    for (double f : opt.counter_mhz)
      for (double j : opt.jitter_ns) s.encoders.push_back(encoder_case(r, f, j, opt, s.carrier_hz));
  }
}

// The run a spall shares with an earlier one of equal length and effective drop, or a new run.
std::size_t model_run_of(Study& s, const SpallCase& sp) {
  std::size_t r = 0;
  for (; r < s.runs.size(); ++r) {
    const double rl = s.runs[r].first, rd = effective_drop_m(s.gearbox, s.kind, s.runs[r].second, rl);
    if (rl == sp.length_m && std::abs(rd - sp.drop_m) <= 1e-12) break;
  }
  if (r == s.runs.size()) s.runs.emplace_back(sp.length_m, sp.depth_m);
  return r;
}

// The model's own validation of the gearbox with this spall seeded.
void check_spall(const Study& s, const SpallCase& sp) {
  model::GearboxConfig check = s.gearbox;
  check.faults.spalls = {model::default_spall(s.kind, 1)};
  check.faults.spalls[0].length_m = sp.length_m;
  check.faults.spalls[0].depth_m = sp.depth_m;
  config::Problems problems;
  model::validate_gearbox_config(check, problems);
  if (!problems.empty()) throw BadArguments("spall " + spall_label(sp) + " mm: " + problems.format("model"));
}

// Spalls: every requested (length, depth), length outermost; equal (length, effective drop) share
// one model run.
void add_spalls(Study& s, const Options& opt) {
  for (double l : opt.lengths_mm)
    for (double d : opt.depths_mm) {
      SpallCase sp;
      sp.length_m = l * 1e-3;
      sp.depth_m = d * 1e-3;
      sp.drop_m = effective_drop_m(s.gearbox, s.kind, sp.depth_m, sp.length_m);
      sp.run = model_run_of(s, sp);
      s.spalls.push_back(sp);
      check_spall(s, sp);
    }
}

}  // namespace

void build_grid(Study& s, const Options& opt) {
  probe_model(s);
  add_encoders(s, opt);
  add_spalls(s, opt);
}

// Healthy windows interleaved with the fault windows so the progress estimate is honest.
std::vector<Task> schedule_tasks(const Study& s, std::uint64_t healthy_seed) {
  std::vector<Task> healthy, faulty;
  for (std::size_t w = 0; w < s.healthy_windows; ++w) healthy.push_back(Task{true, 0, w, healthy_seed + w});
  for (std::size_t w = 0; w < s.fault_windows; ++w)
    for (std::size_t r = 0; r < s.runs.size(); ++r) faulty.push_back(Task{false, r, w, s.seed + w});
  std::vector<Task> tasks;
  std::size_t hi = 0, fi = 0;
  while (hi < healthy.size() || fi < faulty.size()) {
    const double want_h = static_cast<double>(tasks.size() + 1) * static_cast<double>(healthy.size()) /
                          static_cast<double>(healthy.size() + faulty.size());
    if (hi < healthy.size() && (static_cast<double>(hi) < want_h || fi >= faulty.size()))
      tasks.push_back(healthy[hi++]);
    else
      tasks.push_back(faulty[fi++]);
  }
  return tasks;
}

}  // namespace torsion::detectability
