// SPDX-License-Identifier: Apache-2.0
// torsion-sim: run the virtual gearbox (libcore/model) from the shell.
//   torsion-sim --fault inner --seconds 10 --out ias.wav [--seed N] [--json]
// Exit codes: 0 success, 1 run-time failure, 2 bad arguments or configuration.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include "config/json_reader.hpp"
#include "encoder/encoder_config.hpp"
#include "model/gearbox_config.hpp"
#include "model/gearbox_simulator.hpp"
#include "sim_output.hpp"
#include "sim_run.hpp"

namespace {

using namespace torsion;

struct BadArguments : std::runtime_error {
  using std::runtime_error::runtime_error;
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torsion-sim: the paper's planetary gearbox with planet-bearing faults (Xue, Howard et al. 2019)"};
  std::vector<std::string> faults;
  int planet = 1;
  double depth_mm = 0, length_mm = 0, seconds = 10.0, rate_hz = 0, settle_s = -1;
  std::uint64_t seed = 1;
  std::string config_path, out, edges;
  std::uint32_t lines = 5000;
  double counter_hz = 80e6;
  double noise_rad_s = 0.005;
  double edge_jitter_ns = encoder::kTypicalEdgeJitterS * 1e9;
  bool json = false, frequencies = false, depth_sweep = false, no_progress = false;
  std::vector<double> sweep_depths_mm{0.005, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.4};
  app.add_option("--fault", faults, "faults to seed: none, slip, inner, outer, ball (repeat or comma-separate)")
      ->delimiter(',')
      ->check(CLI::IsMember({"none", "slip", "inner", "outer", "ball"}));
  app.add_option("--planet", planet, "planet (1-based) whose bearing carries the spall faults")->check(CLI::Range(1, 64));
  app.add_option("--depth-mm", depth_mm, "spall depth in mm (default 0.1)")->check(CLI::Range(1e-6, 4.9));
  app.add_option("--length-mm", length_mm, "spall length in mm (default 1.5)")->check(CLI::Range(1e-6, 300.0));
  app.add_option("--seconds", seconds, "simulated seconds of output (after the start-up transient)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--seed", seed, "random seed (slippage)");
  app.add_option("--config", config_path, "gearbox file (default: the shipped paper-gearbox.json)")
      ->check(CLI::ExistingFile);
  app.add_option("--out", out, "carrier IAS file: .wav (float32) or .csv; a .json sidecar is written beside it");
  app.add_option("--noise-rad-s", noise_rad_s,
                 "white measurement noise (rms, rad/s) added to the --out IAS, as every measured IAS has: the "
                 "default is of the order of the eq. 40 quantisation of the paper's encoder (R = 5000, 80 MHz: "
                 "steps of 7.5e-3 rad/s); 0 writes the model's exact IAS (the paper's Table 1 signals, whose "
                 "healthy case is a set of exact lines that any line detector reads as a fault)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e3));
  app.add_option("--rate-hz", rate_hz, "output sample rate (default: the config's simulation.output_rate_hz)")
      ->check(CLI::Range(100.0, 1e6));
  app.add_option("--settle-s", settle_s, "start-up transient to discard (default: the config's)")->check(CLI::Range(0.0, 1e4));
  app.add_option("--edges", edges, "encoder edge file (CSV of counter-card tick counts)");
  app.add_option("--lines", lines, "encoder lines per revolution for --edges")->check(CLI::Range(1u, 1000000u));
  app.add_option("--counter-hz", counter_hz, "counter clock for --edges")->check(CLI::Range(1.0, 1e12));
  app.add_option("--edge-jitter-ns", edge_jitter_ns, "rms edge-timing noise of the encoder for --edges (0: ideal)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1e6));
  app.add_flag("--json", json, "print a JSON summary on stdout");
  app.add_flag("--frequencies", frequencies, "print the kinematic frequencies as JSON (and exit unless --out/--edges)");
  app.add_flag("--depth-sweep", depth_sweep, "rerun the inner-race case over several depths (Fig. 17) and print a table");
  app.add_option("--sweep-depths-mm", sweep_depths_mm, "depths for --depth-sweep")->delimiter(',')->check(CLI::Range(1e-6, 4.9));
  app.add_flag("--no-progress", no_progress, "no progress bar even on a terminal");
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
    if (config_path.empty()) config_path = default_config_path();
    model::GearboxConfig cfg = model::load_gearbox_config(config_path);
    if (rate_hz > 0) cfg.simulation.output_rate_hz = rate_hz;
    if (settle_s >= 0) cfg.simulation.settle_s = settle_s;
    if (planet > cfg.planets) throw BadArguments("--planet " + std::to_string(planet) + ": the gearbox has " + std::to_string(cfg.planets) + " planets");
    std::set<std::string> kinds(faults.begin(), faults.end());
    if (kinds.count("none") && kinds.size() > 1) throw BadArguments("--fault none cannot be combined with other faults");
    if ((depth_mm > 0 || length_mm > 0) && !(kinds.count("inner") || kinds.count("outer") || kinds.count("ball") || depth_sweep)) {
      throw BadArguments("--depth-mm/--length-mm need a spall fault (inner, outer or ball)");
    }
    if (!out.empty()) (void)sim::output_format(out);
    auto spall = [&](model::FaultKind k) {
      auto s = model::default_spall(k, planet);
      if (depth_mm > 0) s.depth_m = depth_mm * 1e-3;
      if (length_mm > 0) s.length_m = length_mm * 1e-3;
      return s;
    };
    if (!faults.empty()) cfg.faults.spalls.clear();
    if (kinds.count("inner")) cfg.faults.spalls.push_back(spall(model::FaultKind::inner_race));
    if (kinds.count("outer")) cfg.faults.spalls.push_back(spall(model::FaultKind::outer_race));
    if (kinds.count("ball")) cfg.faults.spalls.push_back(spall(model::FaultKind::ball));
    if (kinds.count("slip")) {
      if (cfg.faults.slip.model == model::SlipModel::none) cfg.faults.slip.model = model::SlipModel::jitter;
    } else if (!faults.empty()) {
      cfg.faults.slip.model = model::SlipModel::none;
    }
    {
      config::Problems p;
      model::validate_gearbox_config(cfg, p);
      p.throw_if_any("torsion-sim arguments with " + config_path);
    }
    const bool tty = isatty(STDERR_FILENO) != 0 && !no_progress;

    if (depth_sweep) {
      nlohmann::json rows = nlohmann::json::array();
      if (!json) std::printf("%9s %9s %10s %14s %14s %8s\n", "depth_mm", "drop_um", "kurtosis", "rms_rad_s", "p2p_rad_s", "rtf");
      for (double d : sweep_depths_mm) {
        auto c = cfg;
        c.faults.spalls.clear();
        auto s = model::default_spall(model::FaultKind::inner_race, planet);
        s.depth_m = d * 1e-3;
        if (length_mm > 0) s.length_m = length_mm * 1e-3;
        c.faults.spalls.push_back(s);
        sim::RunOptions o;
        o.seconds = seconds;
        o.seed = seed;
        o.progress = tty;
        o.label = "depth " + std::to_string(d) + " mm ";
        const auto r = sim::run_simulation(c, o);
        const double drop_um = inner_race_drop_m(c, s.depth_m, s.length_m) * 1e6;
        if (json) {
          auto row = summary_json(r);
          row["depth_mm"] = d;
          row["drop_um"] = drop_um;
          rows.push_back(row);
        } else {
          std::printf("%9.4f %9.2f %10.3f %14.6e %14.6e %8.1f\n", d, drop_um, r.kurtosis_raw, r.rms_deviation_rad_s,
                      r.peak_to_peak_rad_s, r.realtime_factor);
        }
      }
      if (json) std::cout << nlohmann::json{{"depth_sweep", rows}, {"fault", "inner_race"}, {"planet", planet},
                                            {"kurtosis", "of the raw carrier IAS"}}.dump(1) << "\n";
      else std::printf("kurtosis of the raw carrier IAS; drop = the relief the ball sees (depth limited by its geometry)\n");
      return 0;
    }

    if (frequencies && out.empty() && edges.empty()) {
      auto c = cfg;
      c.simulation.settle_s = 0;
      model::GearboxSimulator sim(c, seed);
      std::cout << sim::frequencies_json(sim.frequencies(), cfg).dump(1) << "\n";
      return 0;
    }
    if (out.empty() && edges.empty() && !json) {
      throw BadArguments("nothing to do: give --out FILE, --edges FILE, --json, --frequencies or --depth-sweep");
    }
    sim::RunOptions o;
    o.seconds = seconds;
    o.seed = seed;
    o.out = out;
    o.edges = edges;
    o.encoder_lines = lines;
    o.counter_clock_hz = counter_hz;
    o.edge_jitter_s = edge_jitter_ns * 1e-9;
    o.measurement_noise_rad_s = noise_rad_s;
    o.progress = tty;
    const auto r = sim::run_simulation(cfg, o);
    if (!out.empty()) {
      std::string note = "carrier IAS from torsion-sim (libcore/model, RK4 " + std::to_string(r.time_step_s) +
                         " s); faults:";
      if (cfg.faults.spalls.empty()) note += " none";
      for (const auto& s : cfg.faults.spalls) {
        note += std::string(" ") + model::to_string(s.kind) + " spall on planet " + std::to_string(s.planet) + " (" +
                std::to_string(s.depth_m * 1e3) + " mm deep, " + std::to_string(s.length_m * 1e3) + " mm long)";
      }
      if (cfg.faults.slip.model != model::SlipModel::none) note += ", slippage";
      note += "; seed " + std::to_string(seed) + "; measurement noise " +
              (noise_rad_s > 0 ? std::to_string(noise_rad_s) + " rad/s rms" : std::string("none (the model's exact IAS)")) +
              "; shaft_speed_hz is f_o^c";
      const auto meta = sim::sidecar(std::filesystem::path(out).filename().string(), cfg.simulation.output_rate_hz, cfg,
                                     r.frequencies, note);
      const std::string sp = sim::sidecar_path(out);
      std::FILE* f = std::fopen(sp.c_str(), "w");
      if (f == nullptr) throw std::runtime_error("cannot write '" + sp + "'");
      const std::string text = meta.dump(1) + "\n";
      std::fwrite(text.data(), 1, text.size(), f);
      if (std::fclose(f) != 0) throw std::runtime_error("write failed on '" + sp + "'");
    }
    if (json) {
      auto j = summary_json(r);
      if (frequencies) j["frequencies"] = sim::frequencies_json(r.frequencies, cfg);
      std::cout << j.dump(1) << "\n";
    } else if (frequencies) {
      std::cout << sim::frequencies_json(r.frequencies, cfg).dump(1) << "\n";
    }
    return 0;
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
