// SPDX-License-Identifier: Apache-2.0
// torsion-sim: run the virtual gearbox (libcore/model) from the shell.
//   torsion-sim --fault inner --seconds 10 --out ias.wav [--seed N] [--json]
//   torsion-sim --faults schedule.json --seconds 120 --out ias.wav   (faults that appear and grow)
// Exit codes: 0 success, 1 run-time failure, 2 bad arguments or configuration (also: --out would
// not fit in the free space of its file system); 128 + the signal (130, 143) when SIGINT/SIGTERM
// cut the run short: the samples written so far are kept in a properly closed file, and the
// sidecar's note and "interrupted_comment" say how much of the asked-for run it holds.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "encoder/encoder_config.hpp"
#include "model/fault_schedule.hpp"
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"
#include "sim_faults.hpp"
#include "sim_guard.hpp"
#include "sim_output.hpp"
#include "sim_run.hpp"

namespace {

using namespace torsion;

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Args {
  sim::FaultArgs faults;
  double seconds = 10.0, rate_hz = 0, settle_s = -1;
  std::uint64_t seed = 1;
  std::string config_path, out, edges;
  std::uint32_t lines = 5000;
  double counter_hz = 80e6;
  double noise_rad_s = 0.005;
  double edge_jitter_ns = encoder::kTypicalEdgeJitterS * 1e9;
  bool json = false, frequencies = false, depth_sweep = false, no_progress = false;
  std::vector<double> sweep_depths_mm{0.005, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.4};
};

std::string default_config_path() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    // <prefix>/bin/torsion-sim → <prefix>/share/torsion/configs/paper-gearbox.json
    const auto installed = exe.parent_path().parent_path() / TORSION_SIM_DATADIR_REL;
    if (std::filesystem::exists(installed, ec)) return installed.string();
  }
  return TORSION_SIM_SOURCE_CONFIG;
}

void add_fault_options(CLI::App& app, Args& a) {
  auto& f = a.faults;
  auto* fault = app.add_option("--fault", f.kinds, "faults to seed: none, slip, inner, outer, ball (repeat or comma-separate)")
                    ->delimiter(',')
                    ->check(CLI::IsMember({"none", "slip", "inner", "outer", "ball"}));
  auto* planet = app.add_option("--planet", f.planet, "planet (1-based) whose bearing carries the spall faults")
                     ->check(CLI::Range(1, 64));
  auto* depth = app.add_option("--depth-mm", f.depth_mm, "spall depth in mm (default 0.1)")->check(CLI::Range(1e-6, 4.9));
  auto* length = app.add_option("--length-mm", f.length_mm, "spall length in mm (default 1.5)")->check(CLI::Range(1e-6, 300.0));
  auto* onset = app.add_option("--fault-onset-s", f.onset_s,
                               "the --fault faults appear at this simulated time (s); before it the gearbox is healthy")
                    ->check(CLI::Range(0.0, 1e7));
  auto* growth = app.add_option("--growth-mm-per-h", f.growth_mm_per_h,
                                "the --fault spalls deepen at this rate from their onset (capped at the ball radius)")
                     ->check(CLI::Range(0.0, 1e6));
  auto* schedule = app.add_option("--faults", f.schedule_path,
                                  "fault schedule (JSON: [{\"kind\": \"inner\", \"planet\": 1, \"onset_s\": 60, "
                                  "\"depth_mm\": 0.05, \"growth_mm_per_h\": 0.5}, ...]; docs/model.md)")
                       ->check(CLI::ExistingFile);
  for (auto* o : {fault, planet, depth, length, onset, growth}) schedule->excludes(o);
  auto* sweep = app.add_flag("--depth-sweep", a.depth_sweep,
                             "rerun the inner-race case over several depths (Fig. 17) and print a table");
  for (auto* o : {schedule, onset, growth}) sweep->excludes(o);
  app.add_option("--sweep-depths-mm", a.sweep_depths_mm, "depths for --depth-sweep")->delimiter(',')->check(CLI::Range(1e-6, 4.9));
}

void add_run_options(CLI::App& app, Args& a) {
  app.add_option("--seconds", a.seconds, "simulated seconds of output (after the start-up transient)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--seed", a.seed, "random seed (slippage)");
  app.add_option("--config", a.config_path, "gearbox file (default: the shipped paper-gearbox.json)")->check(CLI::ExistingFile);
  app.add_option("--rate-hz", a.rate_hz, "output sample rate (default: the config's simulation.output_rate_hz)")
      ->check(CLI::Range(100.0, 1e6));
  app.add_option("--settle-s", a.settle_s, "start-up transient to discard (default: the config's)")->check(CLI::Range(0.0, 1e4));
  app.add_flag("--json", a.json, "print a JSON summary on stdout");
  app.add_flag("--frequencies", a.frequencies, "print the kinematic frequencies as JSON (and exit unless --out/--edges)");
  app.add_flag("--no-progress", a.no_progress, "no progress bar even on a terminal");
}

void add_output_options(CLI::App& app, Args& a) {
  app.add_option("--out", a.out, "carrier IAS file: .wav (float32) or .csv; a .json sidecar is written beside it");
  app.add_option("--noise-rad-s", a.noise_rad_s,
                 "white measurement noise (rms, rad/s) added to the --out IAS, as every measured IAS has: the "
                 "default is of the order of the eq. 40 quantisation of the paper's encoder (R = 5000, 80 MHz: "
                 "steps of 7.5e-3 rad/s); 0 writes the model's exact IAS (the paper's Table 1 signals, whose "
                 "healthy case is a set of exact lines that any line detector reads as a fault)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  app.add_option("--edges", a.edges, "encoder edge file (CSV of counter-card tick counts)");
  app.add_option("--lines", a.lines, "encoder lines per revolution for --edges")->check(CLI::Range(1u, 1000000u));
  app.add_option("--counter-hz", a.counter_hz, "counter clock for --edges")->check(CLI::Range(1.0, 1e12));
  app.add_option("--edge-jitter-ns", a.edge_jitter_ns, "rms edge-timing noise of the encoder for --edges (0: ideal)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
}

nlohmann::json summary_json(const sim::RunSummary& r) {
  return {{"mean_carrier_speed_rad_s", r.mean_carrier_speed_rad_s},
          {"simulated_s", r.simulated_s},
          {"wall_s", r.wall_s},
          {"realtime_factor", r.realtime_factor},
          {"startup_s", r.startup_s},
          {"rhs_evals_per_sim_s", r.rhs_evals_per_sim_s},
          {"time_step_s", r.time_step_s},
          {"highest_mode_hz", r.highest_mode_hz},
          {"kurtosis_raw", r.kurtosis_raw},
          {"rms_deviation_rad_s", r.rms_deviation_rad_s},
          {"peak_to_peak_rad_s", r.peak_to_peak_rad_s},
          {"samples", r.samples},
          {"edges", r.edges}};
}

// Geometric relief of an inner-race spall of the given length and depth (eqs 28-30 logic).
double inner_race_drop_m(const model::GearboxConfig& c, double depth_m, double length_m) {
  const auto& g = c.bearing.geometry;
  const double rb = g.element_diameter_m / 2, ri = (g.pitch_diameter_m - g.element_diameter_m) / 2, x = length_m / 2;
  return std::min(depth_m, rb - std::sqrt(rb * rb - x * x) + ri - std::sqrt(ri * ri - x * x));
}

// The gearbox file with the arguments applied, validated.
model::GearboxConfig build_config(Args& a) {
  if (a.config_path.empty()) a.config_path = default_config_path();
  model::GearboxConfig cfg = model::load_gearbox_config(a.config_path);
  if (a.rate_hz > 0) cfg.simulation.output_rate_hz = a.rate_hz;
  if (a.settle_s >= 0) cfg.simulation.settle_s = a.settle_s;
  a.faults.depth_sweep = a.depth_sweep;
  sim::apply_fault_args(a.faults, cfg);
  if (!a.out.empty()) (void)sim::output_format(a.out);
  config::Problems p;
  model::validate_gearbox_config(cfg, p);
  p.throw_if_any("torsion-sim arguments with " + a.config_path);
  return cfg;
}

int run_depth_sweep(const Args& a, const model::GearboxConfig& cfg, bool tty) {
  nlohmann::json rows = nlohmann::json::array();
  if (!a.json) std::printf("%9s %9s %10s %14s %14s %8s\n", "depth_mm", "drop_um", "kurtosis", "rms_rad_s", "p2p_rad_s", "rtf");
  for (double d : a.sweep_depths_mm) {
    auto c = cfg;
    c.faults.spalls.clear();
    auto s = model::default_spall(model::FaultKind::inner_race, a.faults.planet);
    s.depth_m = d * 1e-3;
    if (a.faults.length_mm > 0) s.length_m = a.faults.length_mm * 1e-3;
    c.faults.spalls.push_back(s);
    sim::RunOptions o;
    o.seconds = a.seconds;
    o.seed = a.seed;
    o.progress = tty;
    o.label = "depth " + std::to_string(d) + " mm ";
    const auto r = sim::run_simulation(c, o);
    const double drop_um = inner_race_drop_m(c, s.depth_m, s.length_m) * 1e6;
    if (a.json) {
      auto row = summary_json(r);
      row["depth_mm"] = d;
      row["drop_um"] = drop_um;
      rows.push_back(row);
    } else {
      std::printf("%9.4f %9.2f %10.3f %14.6e %14.6e %8.1f\n", d, drop_um, r.kurtosis_raw, r.rms_deviation_rad_s,
                  r.peak_to_peak_rad_s, r.realtime_factor);
    }
  }
  if (a.json) std::cout << nlohmann::json{{"depth_sweep", rows}, {"fault", "inner_race"}, {"planet", a.faults.planet},
                                          {"kurtosis", "of the raw carrier IAS"}}.dump(1) << "\n";
  else std::printf("kurtosis of the raw carrier IAS; drop = the relief the ball sees (depth limited by its geometry)\n");
  return 0;
}

// The --out file's sidecar: the signal-metadata shape, the faults in its note and, entry by entry,
// in "fault_schedule_comment".
void write_sidecar(const Args& a, const model::GearboxConfig& cfg, const sim::RunSummary& r) {
  std::string note = "carrier IAS from torsion-sim (libcore/model, RK4 " + std::to_string(r.time_step_s) +
                     " s); faults: " + model::describe_faults(cfg.faults);
  note += "; seed " + std::to_string(a.seed) + "; measurement noise " +
          (a.noise_rad_s > 0 ? std::to_string(a.noise_rad_s) + " rad/s rms" : std::string("none (the model's exact IAS)")) +
          "; t = 0 is the first sample; shaft_speed_hz is f_o^c";
  if (r.interrupted) note = "INTERRUPTED (cut short, see interrupted_comment); " + note;
  auto meta = sim::sidecar(std::filesystem::path(a.out).filename().string(), cfg.simulation.output_rate_hz, cfg,
                           r.frequencies, note);
  meta["fault_schedule_comment"] = sim::fault_schedule_comment(cfg.faults);
  if (r.interrupted)
    meta["interrupted_comment"] = "stopped by signal " + std::to_string(sim::stop_signal()) + " after " +
                                  std::to_string(r.simulated_s) + " s of the " + std::to_string(a.seconds) +
                                  " s asked for: the file holds the " + std::to_string(r.samples) + " samples written";
  const std::string sp = sim::sidecar_path(a.out);
  std::FILE* f = std::fopen(sp.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write '" + sp + "'");
  const std::string text = meta.dump(1) + "\n";
  std::fwrite(text.data(), 1, text.size(), f);
  if (std::fclose(f) != 0) throw std::runtime_error("write failed on '" + sp + "'");
}

int run_once(const Args& a, const model::GearboxConfig& cfg, bool tty) {
  sim::RunOptions o;
  o.seconds = a.seconds;
  o.seed = a.seed;
  o.out = a.out;
  o.edges = a.edges;
  o.encoder_lines = a.lines;
  o.counter_clock_hz = a.counter_hz;
  o.edge_jitter_s = a.edge_jitter_ns * 1e-9;
  o.measurement_noise_rad_s = a.noise_rad_s;
  o.progress = tty;
  o.stop = &sim::stop_flag();
  if (!a.out.empty()) {
    const auto samples = static_cast<std::uint64_t>(std::llround(a.seconds * cfg.simulation.output_rate_hz));
    sim::require_free_space("--out", a.out, sim::estimated_signal_bytes(a.out, samples));
  }
  sim::install_stop_handlers();
  const auto r = sim::run_simulation(cfg, o);
  // A diverging model (e.g. an absurd mesh stiffness) writes inf/NaN: say so and fail. RK4 is
  // stable for omega h < 2.8, i.e. f h < 0.45; past it, or with a speed no float holds, the output
  // is not the gearbox.
  const bool unstable = r.highest_mode_hz * r.time_step_s > 0.45;
  if (unstable || !std::isfinite(static_cast<float>(r.mean_carrier_speed_rad_s)) ||
      !std::isfinite(static_cast<float>(r.rms_deviation_rad_s))) {
    std::error_code ec;
    for (const std::string& p : {a.out, a.edges})
      if (!p.empty()) std::filesystem::remove(p, ec);
    char why[256];
    std::snprintf(why, sizeof why, "mean carrier speed %g rad/s, highest mode %g Hz at a %g s step", r.mean_carrier_speed_rad_s,
                  r.highest_mode_hz, r.time_step_s);
    throw BadArguments(std::string("the model diverged (") + why +
                       "): check the gearbox's stiffnesses and masses; nothing was kept of the output");
  }
  if (!a.out.empty()) write_sidecar(a, cfg, r);
  if (r.interrupted) {
    std::fprintf(stderr, "torsion-sim: interrupted by signal %d after %.3f of %g s%s\n", sim::stop_signal(),
                 r.simulated_s, a.seconds, a.out.empty() ? "" : "; the output is closed and its sidecar marked as cut short");
    return 128 + sim::stop_signal();
  }
  if (a.json) {
    auto j = summary_json(r);
    j["faults"] = model::fault_schedule_json(cfg.faults);
    if (a.frequencies) j["frequencies"] = sim::frequencies_json(r.frequencies, cfg);
    std::cout << j.dump(1) << "\n";
  } else if (a.frequencies) {
    std::cout << sim::frequencies_json(r.frequencies, cfg).dump(1) << "\n";
  }
  return 0;
}

// True when two paths name one file (existing or not: compared after making them absolute).
bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

// Nothing torsion-sim writes may be one of its inputs: `--config box.json --out box.wav` would
// otherwise replace box.json by the signal's sidecar without a word.
void refuse_overwriting_inputs(const Args& a) {
  std::vector<std::pair<std::string, std::string>> outputs;
  if (!a.out.empty()) outputs = {{"--out", a.out}, {"the sidecar of --out", sim::sidecar_path(a.out)}};
  if (!a.edges.empty()) outputs.emplace_back("--edges", a.edges);
  const std::pair<std::string, std::string> inputs[] = {{"--config", a.config_path},
                                                        {"--faults", a.faults.schedule_path}};
  for (const auto& [oname, opath] : outputs)
    for (const auto& [iname, ipath] : inputs)
      if (same_file(opath, ipath))
        throw BadArguments(oname + " would overwrite " + iname + " '" + ipath + "': choose another output name");
}

int run(Args& a) {
  refuse_overwriting_inputs(a);
  const model::GearboxConfig cfg = build_config(a);
  const bool tty = isatty(STDERR_FILENO) != 0 && !a.no_progress;
  if (a.depth_sweep) return run_depth_sweep(a, cfg, tty);
  if (a.frequencies && a.out.empty() && a.edges.empty()) {
    auto c = cfg;
    c.simulation.settle_s = 0;
    model::GearboxSimulator sim(c, a.seed);
    std::cout << sim::frequencies_json(sim.frequencies(), cfg).dump(1) << "\n";
    return 0;
  }
  if (a.out.empty() && a.edges.empty() && !a.json) {
    throw BadArguments("nothing to do: give --out FILE, --edges FILE, --json, --frequencies or --depth-sweep");
  }
  return run_once(a, cfg, tty);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torsion-sim: the paper's planetary gearbox with planet-bearing faults (Xue, Howard et al. 2019)"};
  Args a;
  add_fault_options(app, a);
  add_run_options(app, a);
  add_output_options(app, a);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    (void)app.exit(e);
    return 2;
  }
  try {
    return run(a);
  } catch (const BadArguments& e) {
    std::fprintf(stderr, "torsion-sim: %s\n", e.what());
    return 2;
  } catch (const config::ConfigError& e) {
    std::fprintf(stderr, "torsion-sim: invalid configuration:\n%s\n", e.what());
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "torsion-sim: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "torsion-sim: %s\n", e.what());
    return 1;
  }
}
