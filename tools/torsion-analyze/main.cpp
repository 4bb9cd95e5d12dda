// SPDX-License-Identifier: Apache-2.0
// torsion-analyze: the diagnostic chain of torsiond, offline, on one recorded signal.
//
//   torsion-analyze SIGNAL [--meta SIDECAR] --json [chain overrides] [--plot DIR]
//   torsion-analyze --bench N [--meta SIDECAR]
//
// Exit status: 0 analysed (the JSON may still carry quality flags, e.g. clipped), 2 bad input or
// usage (unreadable file, sidecar problems, wrong or missing rate, a window the chain cannot
// analyse: empty, constant, NaN, too short), 1 internal error. See docs/chain.md.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "config/json_reader.hpp"
#include "diag/chain.hpp"
#include "diag/window_result.hpp"
#include "report.hpp"
#include "signal/signal_meta.hpp"
#include "signal/signal_reader.hpp"

namespace {

using namespace torsion;

constexpr std::size_t kMaxWholeWindow = std::size_t{1} << 20;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Options whose value overrides a field only when given on the command line (after the sidecar
// and --chain-config have been applied).
class Overrides {
 public:
  explicit Overrides(CLI::App& app) : app_(app) {}
  template <class T>
  CLI::Option* add(const std::string& name, T& target, const std::string& help) {
    auto store = std::make_shared<T>();
    CLI::Option* o = app_.add_option(name, *store, help);
    apply_.push_back([o, store, &target] {
      if (o->count() > 0) target = *store;
    });
    return o;
  }
  CLI::Option* flag(const std::string& name, bool& target, bool value, const std::string& help) {
    CLI::Option* o = app_.add_flag(name, help);
    apply_.push_back([o, &target, value] {
      if (o->count() > 0) target = value;
    });
    return o;
  }
  void apply() const {
    for (const auto& f : apply_) f();
  }

 private:
  CLI::App& app_;
  std::vector<std::function<void()>> apply_;
};

template <class E>
std::map<std::string, E> choices(std::initializer_list<std::pair<const std::string, E>> l) {
  return std::map<std::string, E>(l);
}

int run(int argc, char** argv) {
  CLI::App app{"torsion-analyze: planet-bearing / bearing fault diagnosis of one recorded signal "
               "(linear prediction -> MED -> kurtogram band -> squared envelope -> fault families)"};
  std::string signal_path, meta_path, chain_config, plot_dir, format = "auto", variable;
  bool json = false;
  int bench_runs = 0;
  std::size_t channel = 0, column = 0, window = 0, offset = 0;
  double cli_rate = 0;
  app.add_option("signal", signal_path, "signal file: WAV/FLAC (libsndfile), CSV, MATLAB .mat, raw float32");
  app.add_option("--meta", meta_path, "JSON sidecar (default: SIGNAL with .json beside it, if present)");
  app.add_flag("--json", json, "print the result as one JSON object (default: a short text summary)");
  app.add_option("--format", format, "auto | wav | csv | mat | raw");
  app.add_option("--variable", variable, "MAT variable: NAME, *SUFFIX or STRUCT.FIELD");
  app.add_option("--channel", channel, "WAV channel / MAT column (0-based)");
  app.add_option("--column", column, "CSV column (0-based)");
  app.add_option("--rate", cli_rate, "sample rate in Hz (overrides file and sidecar)");
  app.add_option("--window", window, "samples to analyse (0: the whole signal, at most 2^20)");
  app.add_option("--offset", offset, "first sample to analyse");
  app.add_option("--chain-config", chain_config, "JSON file with a \"chain\" object (docs/chain.md)");
  app.add_option("--plot", plot_dir, "write figures (SVG via gnuplot) into this directory");
  app.add_option("--bench", bench_runs, "run the full chain N times on a synthetic 65,536-sample window");

  diag::MachineConfig machine;
  diag::ChainParams params;
  Overrides ov(app);
  // machine
  double contact_deg = -1;
  ov.add("--shaft-hz", machine.shaft_speed_hz, "rotating-race speed (Hz); planet bearing: f_o^c");
  ov.add("--rotating-race", machine.rotating_race, "inner | outer")
      ->transform(CLI::CheckedTransformer(choices<diag::RotatingRace>({{"inner", diag::RotatingRace::inner},
                                                                       {"outer", diag::RotatingRace::outer}})));
  ov.add("--rolling-elements", machine.bearing.rolling_elements, "number of rolling elements");
  ov.add("--element-diameter-m", machine.bearing.element_diameter_m, "rolling element diameter (m)");
  ov.add("--pitch-diameter-m", machine.bearing.pitch_diameter_m, "pitch diameter (m)");
  ov.add("--contact-angle-deg", contact_deg, "contact angle (deg)");
  int sun = 0, planet = 0, ring = 0;
  double carrier_hz = 0;
  ov.add("--sun-teeth", sun, "planet bearing: sun teeth");
  ov.add("--planet-teeth", planet, "planet bearing: planet teeth");
  ov.add("--ring-teeth", ring, "planet bearing: ring teeth");
  ov.add("--carrier-hz", carrier_hz, "planet bearing: carrier speed (Hz)");
  // chain
  auto fit_map = choices<diag::FitMode>({{"per_window", diag::FitMode::per_window}, {"baseline", diag::FitMode::baseline}});
  ov.flag("--no-lp", params.lp.enabled, false, "skip linear prediction");
  ov.add("--lp-order", params.lp.order, "AR order");
  ov.flag("--lp-auto-order", params.lp.auto_order, true, "choose the AR order maximising residual kurtosis");
  ov.add("--lp-min-order", params.lp.min_order, "order search: lowest");
  ov.add("--lp-max-order", params.lp.max_order, "order search: highest");
  ov.add("--lp-order-step", params.lp.order_step, "order search: step");
  ov.add("--lp-method", params.lp.method, "yule_walker | burg")
      ->transform(CLI::CheckedTransformer(
          choices<diag::LpMethod>({{"yule_walker", diag::LpMethod::yule_walker}, {"burg", diag::LpMethod::burg}})));
  ov.add("--lp-fit", params.lp.fit, "per_window | baseline")->transform(CLI::CheckedTransformer(fit_map));
  ov.flag("--no-med", params.med.enabled, false, "skip MED");
  ov.add("--med-length", params.med.filter_length, "MED filter length (taps)");
  ov.add("--med-iterations", params.med.max_iterations, "MED iteration cap");
  ov.add("--med-tolerance", params.med.tolerance, "MED tolerance (relative objective change)");
  ov.add("--med-fit", params.med.fit, "per_window | baseline")->transform(CLI::CheckedTransformer(fit_map));
  ov.add("--band", params.band.selection, "kurtogram | fixed | none")
      ->transform(CLI::CheckedTransformer(choices<diag::BandSelection>({{"kurtogram", diag::BandSelection::kurtogram},
                                                                        {"fixed", diag::BandSelection::fixed},
                                                                        {"none", diag::BandSelection::none}})));
  ov.add("--band-low-hz", params.band.low_hz, "fixed band: low edge (Hz)");
  ov.add("--band-high-hz", params.band.high_hz, "fixed band: high edge (Hz)");
  ov.add("--kurtogram-level", params.band.max_level, "kurtogram: deepest level");
  ov.add("--min-bandwidth-factor", params.band.min_bandwidth_factor, "kurtogram: band >= factor x highest fault line");
  ov.add("--min-low-hz", params.band.min_low_hz, "kurtogram: bands may not reach below (Hz)");
  ov.add("--harmonics", params.families.harmonics, "harmonics read per family");
  ov.add("--sidebands", params.families.sidebands, "sideband orders read per side");
  ov.add("--slip-tolerance", params.families.slip_tolerance, "relative search range of each fundamental");
  ov.add("--floor-fraction", params.families.floor_halfwidth_fraction, "local floor half-width / fundamental");
  ov.add("--snr-clip-db", params.families.snr_clip_db, "clip of each line's SNR in a family score");
  ov.add("--detect-db", params.classifier.detect_db, "fault score threshold (dB)");
  ov.add("--sideband-weight", params.classifier.sideband_weight, "weight of sidebands in a fault score");
  ov.add("--confidence-scale-db", params.classifier.confidence_scale_db, "confidence scale (dB)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  // Chain params: defaults, then --chain-config, then the command line.
  if (!chain_config.empty()) {
    config::Problems problems;
    const auto doc = config::load_document(chain_config, problems);
    if (problems.empty()) {
      config::ObjectReader top(doc, "", problems);
      if (top.has("chain")) {
        config::ObjectReader c = top.object("chain");
        diag::parse_chain_params(c, params);
        top.finish();
      } else {
        diag::parse_chain_params(top, params);
      }
    }
    problems.throw_if_any(chain_config);
  }

  if (bench_runs == 0 && signal_path.empty()) throw UsageError("no SIGNAL given (see --help)");

  // Machine: the sidecar, then the command line.
  signal::SignalMeta meta;
  bool have_meta = false;
  if (meta_path.empty() && !signal_path.empty()) {
    const std::string guess = signal::default_sidecar_path(signal_path);
    std::error_code ec;
    if (guess != signal_path && std::filesystem::exists(guess, ec)) meta_path = guess;
  }
  if (!meta_path.empty()) {
    meta = signal::load_signal_meta(meta_path);  // throws ConfigError with every problem
    machine = meta.machine;
    have_meta = true;
  } else if (bench_runs > 0 && signal_path.empty()) {
    machine.rotating_race = diag::RotatingRace::outer;  // the paper's planet bearing (Table B2)
    machine.has_gearbox = true;
    machine.gearbox.carrier_speed_hz = 27.5 / (2 * std::numbers::pi);
    machine.shaft_speed_hz = machine.race_speed_hz(machine.gearbox.carrier_speed_hz);
    have_meta = true;
  }
  const bool machine_before = have_meta;
  ov.apply();
  if (contact_deg >= 0) machine.bearing.contact_angle_rad = contact_deg * std::numbers::pi / 180.0;
  if (sun > 0 || planet > 0 || ring > 0 || carrier_hz > 0) {
    if (!machine.has_gearbox && !(sun > 0 && planet > 0 && ring > 0))
      throw UsageError("a planet bearing needs --sun-teeth, --planet-teeth and --ring-teeth");
    machine.has_gearbox = true;
    machine.rotating_race = diag::RotatingRace::outer;
    if (sun > 0) machine.gearbox.teeth.sun = sun;
    if (planet > 0) machine.gearbox.teeth.planet = planet;
    if (ring > 0) machine.gearbox.teeth.ring = ring;
    if (carrier_hz > 0) machine.gearbox.carrier_speed_hz = carrier_hz;
  }
  if (!machine_before) {
    // No sidecar: the bearing must come from the command line in full.
    for (const char* name : {"--rolling-elements", "--element-diameter-m", "--pitch-diameter-m"})
      if (app.count(name) == 0)
        throw UsageError(std::string("no sidecar (") + signal::default_sidecar_path(signal_path) +
                         " absent): give --meta SIDECAR, or the machine with --shaft-hz, --rolling-elements, "
                         "--element-diameter-m, --pitch-diameter-m (missing " + name + ")");
  }
  diag::validate(params);  // throws std::invalid_argument naming the field

  if (bench_runs > 0) {
    std::cout << analyze::run_bench(params, machine, bench_runs).dump(1) << '\n';
    return 0;
  }

  signal::ReadOptions ro;
  ro.format = signal::parse_format(format);
  ro.variable = variable;
  ro.channel = channel;
  ro.column = column;
  const signal::Signal sig = signal::read_signal(signal_path, ro);
  const double rate = signal::reconcile_sample_rate(signal_path, sig.sample_rate_hz, have_meta ? meta.sample_rate_hz : 0.0,
                                                    cli_rate);
  if (!(machine.shaft_speed_hz > 0) && !(machine.has_gearbox && machine.gearbox.carrier_speed_hz > 0)) {
    if (sig.shaft_speed_hz_hint > 0) {
      machine.shaft_speed_hz = sig.shaft_speed_hz_hint;
    } else {
      throw UsageError(signal_path + ": no shaft speed: give --shaft-hz or a sidecar with shaft_speed_hz");
    }
  }
  if (machine.has_gearbox && !(machine.gearbox.carrier_speed_hz > 0))
    machine.gearbox.carrier_speed_hz = machine.nominal_reference_hz();

  if (offset >= sig.samples.size()) throw UsageError(signal_path + ": --offset beyond the signal's " +
                                                     std::to_string(sig.samples.size()) + " samples");
  std::size_t n = sig.samples.size() - offset;
  if (window > 0) n = std::min(n, window);
  n = std::min(n, kMaxWholeWindow);
  const std::span<const float> x(sig.samples.data() + offset, n);

  diag::Chain chain(params, machine, std::max<std::size_t>(n, 1024), rate);
  diag::WindowContext ctx;
  ctx.sample_rate_hz = rate;
  ctx.speed_hz = machine.nominal_reference_hz();
  const diag::WindowResult& r = chain.analyze(x, ctx);

  nlohmann::ordered_json out;
  out["signal"] = signal_path;
  out["variable"] = sig.variable;
  if (have_meta) out["sidecar"] = meta_path;
  if (have_meta && !meta.quantity.empty()) out["quantity"] = meta.quantity;
  out["machine"] = analyze::machine_json(machine);
  out.update(analyze::result_json(r, chain));

  if ((r.flags & diag::quality::kFatalFlags) != 0) {
    std::string why;
    for (std::uint32_t bit = 1; bit != 0; bit <<= 1)
      if ((r.flags & bit) && (bit & diag::quality::kFatalFlags)) why += std::string(why.empty() ? "" : ", ") + diag::quality::flag_name(bit);
    std::cerr << "torsion-analyze: " << signal_path << ": cannot analyse this signal (" << why << "; "
              << n << " samples, chain needs >= " << chain.min_window() << ")\n";
    if (json) std::cout << out.dump(1) << '\n';
    return 2;
  }
  if (!plot_dir.empty()) std::cerr << "torsion-analyze: " << analyze::write_plots(plot_dir, x, chain, r) << '\n';
  if (json) {
    std::cout << out.dump(1) << '\n';
  } else {
    std::printf("%s: %s (confidence %.2f); kurtosis raw %.2f, LP %.2f, MED %.2f; band %.0f-%.0f Hz\n",
                signal_path.c_str(), diag::to_string(r.diagnosis.state), r.diagnosis.confidence, r.kurtosis_raw,
                r.kurtosis_lp, r.kurtosis_med, r.band_low_hz, r.band_high_hz);
    for (std::size_t i = 0; i < r.family_count; ++i) {
      const auto& f = r.families[i];
      std::printf("  %-14s expected %8.3f Hz found %8.3f Hz  SNR %5.1f dB  sidebands %5.1f dB  %d/%d harmonics\n",
                  diag::to_string(f.kind), f.expected_hz, f.found_hz, f.snr_db, f.sideband_snr_db, f.harmonics_found,
                  f.harmonics);
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const torsion::config::ConfigError& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const torsion::signal::SignalError& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "torsion-analyze: internal error: " << e.what() << '\n';
    return 1;
  }
}
