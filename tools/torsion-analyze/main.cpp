// SPDX-License-Identifier: Apache-2.0
// torsion-analyze: the diagnostic chain of torsiond, offline, on one recorded signal.
//
//   torsion-analyze SIGNAL [--meta SIDECAR] --json [chain overrides] [--plot DIR]
//                          [--baseline HEALTHY_SIGNAL|BASELINE.json] [--save-baseline FILE]
//   torsion-analyze --bench N [--meta SIDECAR]
//
// Exit status: 0 analysed (the JSON may still carry quality flags, e.g. clipped), 2 bad input or
// usage (unreadable file, sidecar problems, wrong or missing rate, a window the chain cannot
// analyse: empty, constant, NaN, too short; a baseline of another machine or chain), 1 internal
// error. See docs/chain.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "baseline.hpp"
#include "config/json_reader.hpp"
#include "diag/chain.hpp"
#include "diag/classifier.hpp"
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

// What the command line says besides the machine and the chain.
struct Options {
  std::string signal_path, meta_path, chain_config, plot_dir, format = "auto", variable;
  std::string baseline, save_baseline;
  double baseline_margin_db = 6.0;
  bool json = false;
  int bench_runs = 0;
  std::size_t channel = 0, column = 0, window = 0, offset = 0;
  double cli_rate = 0;
  // planet-bearing and contact-angle options, applied after the sidecar
  double contact_deg = -1;
  int sun = 0, planet = 0, ring = 0;
  double carrier_hz = 0;
};

void add_io_options(CLI::App& app, Options& o) {
  app.add_option("signal", o.signal_path, "signal file: WAV/FLAC (libsndfile), CSV, MATLAB .mat, raw float32");
  app.add_option("--meta", o.meta_path, "JSON sidecar (default: SIGNAL with .json beside it, if present)");
  app.add_flag("--json", o.json, "print the result as one JSON object (default: a short text summary)");
  app.add_option("--format", o.format, "auto | wav | csv | mat | raw");
  app.add_option("--variable", o.variable, "MAT variable: NAME, *SUFFIX or STRUCT.FIELD");
  app.add_option("--channel", o.channel, "WAV channel / MAT column (0-based)");
  app.add_option("--column", o.column, "CSV column (0-based)");
  app.add_option("--rate", o.cli_rate, "sample rate in Hz (overrides file and sidecar)");
  app.add_option("--window", o.window, "samples to analyse (0: the whole signal, at most 2^20)");
  app.add_option("--offset", o.offset, "first sample to analyse");
  app.add_option("--chain-config", o.chain_config, "JSON file with a \"chain\" object (docs/chain.md)");
  app.add_option("--plot", o.plot_dir, "write figures (SVG via gnuplot) into this directory");
  app.add_option("--bench", o.bench_runs, "run the full chain N times on a synthetic 65,536-sample window");
  app.add_option("--baseline", o.baseline,
                 "judge the scores against a healthy reference: a healthy signal of the same machine "
                 "(same read options), or a file written by --save-baseline");
  app.add_option("--baseline-margin-db", o.baseline_margin_db,
                 "with --baseline: a fault needs score >= baseline + max(detect_db, this)");
  app.add_option("--save-baseline", o.save_baseline, "write this signal's scores as a baseline file");
}

void add_machine_options(Overrides& ov, Options& o, diag::MachineConfig& machine) {
  ov.add("--shaft-hz", machine.shaft_speed_hz, "rotating-race speed (Hz); planet bearing: f_o^c");
  ov.add("--rotating-race", machine.rotating_race, "inner | outer")
      ->transform(CLI::CheckedTransformer(choices<diag::RotatingRace>({{"inner", diag::RotatingRace::inner},
                                                                       {"outer", diag::RotatingRace::outer}})));
  ov.add("--rolling-elements", machine.bearing.rolling_elements, "number of rolling elements");
  ov.add("--element-diameter-m", machine.bearing.element_diameter_m, "rolling element diameter (m)");
  ov.add("--pitch-diameter-m", machine.bearing.pitch_diameter_m, "pitch diameter (m)");
  ov.add("--contact-angle-deg", o.contact_deg, "contact angle (deg)");
  ov.add("--sun-teeth", o.sun, "planet bearing: sun teeth");
  ov.add("--planet-teeth", o.planet, "planet bearing: planet teeth");
  ov.add("--ring-teeth", o.ring, "planet bearing: ring teeth");
  ov.add("--carrier-hz", o.carrier_hz, "planet bearing: carrier speed (Hz)");
}

void add_conditioning_and_whitening_options(Overrides& ov, diag::ChainParams& p,
                                            const std::map<std::string, diag::FitMode>& fit_map) {
  ov.flag("--no-conditioning", p.conditioning.enabled, false, "analyse spikes and dropouts as they are");
  ov.add("--outlier-factor", p.conditioning.outlier_factor, "spike threshold, x the reference deviation");
  ov.add("--whitening", p.whitening, "lp | cepstrum")
      ->transform(CLI::CheckedTransformer(
          choices<diag::Whitening>({{"lp", diag::Whitening::lp}, {"cepstrum", diag::Whitening::cepstrum}})));
  ov.flag("--no-lp", p.lp.enabled, false, "skip pre-whitening (LP or cepstrum)");
  ov.add("--lp-order", p.lp.order, "AR order");
  ov.flag("--lp-auto-order", p.lp.auto_order, true, "choose the AR order maximising residual kurtosis");
  ov.add("--lp-min-order", p.lp.min_order, "order search: lowest");
  ov.add("--lp-max-order", p.lp.max_order, "order search: highest");
  ov.add("--lp-order-step", p.lp.order_step, "order search: step");
  ov.add("--lp-method", p.lp.method, "yule_walker | burg")
      ->transform(CLI::CheckedTransformer(
          choices<diag::LpMethod>({{"yule_walker", diag::LpMethod::yule_walker}, {"burg", diag::LpMethod::burg}})));
  ov.add("--lp-fit", p.lp.fit, "per_window | baseline")->transform(CLI::CheckedTransformer(fit_map));
}

void add_chain_options(Overrides& ov, diag::ChainParams& p) {
  const auto fit_map =
      choices<diag::FitMode>({{"per_window", diag::FitMode::per_window}, {"baseline", diag::FitMode::baseline}});
  add_conditioning_and_whitening_options(ov, p, fit_map);
  ov.flag("--no-med", p.med.enabled, false, "skip MED");
  ov.add("--med-length", p.med.filter_length, "MED filter length (taps)");
  ov.add("--med-iterations", p.med.max_iterations, "MED iteration cap");
  ov.add("--med-tolerance", p.med.tolerance, "MED tolerance (relative objective change)");
  ov.add("--med-fit", p.med.fit, "per_window | baseline")->transform(CLI::CheckedTransformer(fit_map));
  ov.add("--med-max-event-share", p.med.max_event_share, "MED output carried by one event: set MED aside");
  ov.add("--band", p.band.selection, "none | kurtogram | infogram | infogram_average | fixed")
      ->transform(CLI::CheckedTransformer(choices<diag::BandSelection>(
          {{"kurtogram", diag::BandSelection::kurtogram}, {"infogram", diag::BandSelection::infogram},
           {"infogram_average", diag::BandSelection::infogram_average}, {"fixed", diag::BandSelection::fixed},
           {"none", diag::BandSelection::none}})));
  ov.add("--band-low-hz", p.band.low_hz, "fixed band: low edge (Hz)");
  ov.add("--band-high-hz", p.band.high_hz, "fixed band: high edge (Hz)");
  ov.add("--kurtogram-level", p.band.max_level, "kurtogram / infogram: deepest level");
  ov.add("--min-bandwidth-factor", p.band.min_bandwidth_factor, "band >= factor x highest fault line");
  ov.add("--min-low-hz", p.band.min_low_hz, "kurtogram / infogram: bands may not reach below (Hz)");
  ov.add("--harmonics", p.families.harmonics, "harmonics read per family");
  ov.add("--sidebands", p.families.sidebands, "sideband orders read per side");
  ov.add("--slip-tolerance", p.families.slip_tolerance, "relative search range of each fundamental");
  ov.add("--floor-fraction", p.families.floor_halfwidth_fraction, "local floor half-width / fundamental");
  ov.add("--snr-clip-db", p.families.snr_clip_db, "a line's SNR counts at most this much");
  ov.add("--detect-db", p.classifier.detect_db, "fault score threshold (dB)");
  ov.add("--sideband-weight", p.classifier.sideband_weight, "weight of the sideband evidence in a pattern");
  ov.add("--modulation-weight", p.classifier.modulation_weight, "weight of the modulation-line evidence");
  ov.add("--contrast-weight", p.classifier.contrast_weight, "weight of the strongest rival pattern");
  ov.add("--line-noise-db", p.classifier.line_noise_db, "SNR of a noise-only line reading (dB)");
  ov.add("--coincidence-bins", p.classifier.coincidence_bins, "lines closer than this are one line");
  ov.add("--harmonic-decay", p.classifier.harmonic_decay, "line n weighs n^-decay");
  ov.add("--confidence-scale-db", p.classifier.confidence_scale_db, "confidence scale (dB)");
}

// Chain params: the defaults, then --chain-config (a "chain" object, or the object itself).
void apply_chain_config(const std::string& path, diag::ChainParams& params) {
  if (!path.empty()) diag::load_chain_params(path, params);
}

// The machine: the sidecar (given, or SIGNAL.json beside it), then the command line.
struct MachineSource {
  signal::SignalMeta meta;
  bool have_meta = false;
};

MachineSource resolve_machine(Options& o, const CLI::App& app, const Overrides& ov, diag::MachineConfig& machine) {
  MachineSource src;
  if (o.meta_path.empty() && !o.signal_path.empty()) {
    const std::string guess = signal::default_sidecar_path(o.signal_path);
    std::error_code ec;
    if (guess != o.signal_path && std::filesystem::exists(guess, ec)) o.meta_path = guess;
  }
  if (!o.meta_path.empty()) {
    src.meta = signal::load_signal_meta(o.meta_path);  // throws ConfigError with every problem
    machine = src.meta.machine;
    src.have_meta = true;
  } else if (o.bench_runs > 0 && o.signal_path.empty()) {
    machine.rotating_race = diag::RotatingRace::outer;  // the paper's planet bearing (Table B2)
    machine.has_gearbox = true;
    machine.gearbox.carrier_speed_hz = 27.5 / (2 * std::numbers::pi);
    machine.shaft_speed_hz = machine.race_speed_hz(machine.gearbox.carrier_speed_hz);
    src.have_meta = true;
  }
  ov.apply();
  if (o.contact_deg >= 0) machine.bearing.contact_angle_rad = o.contact_deg * std::numbers::pi / 180.0;
  if (o.sun > 0 || o.planet > 0 || o.ring > 0 || o.carrier_hz > 0) {
    if (!machine.has_gearbox && !(o.sun > 0 && o.planet > 0 && o.ring > 0))
      throw UsageError("a planet bearing needs --sun-teeth, --planet-teeth and --ring-teeth");
    machine.has_gearbox = true;
    machine.rotating_race = diag::RotatingRace::outer;
    if (o.sun > 0) machine.gearbox.teeth.sun = o.sun;
    if (o.planet > 0) machine.gearbox.teeth.planet = o.planet;
    if (o.ring > 0) machine.gearbox.teeth.ring = o.ring;
    if (o.carrier_hz > 0) machine.gearbox.carrier_speed_hz = o.carrier_hz;
  }
  if (!src.have_meta) {
    // No sidecar: the bearing must come from the command line in full.
    for (const char* name : {"--rolling-elements", "--element-diameter-m", "--pitch-diameter-m"})
      if (app.count(name) == 0)
        throw UsageError(std::string("no sidecar (") + signal::default_sidecar_path(o.signal_path) +
                         " absent): give --meta SIDECAR, or the machine with --shaft-hz, --rolling-elements, "
                         "--element-diameter-m, --pitch-diameter-m (missing " + name + ")");
  }
  return src;
}

// One signal read and cut to the analysed window.
struct Loaded {
  signal::Signal sig;
  double rate = 0;
  std::span<const float> x;
};

Loaded load_window(const std::string& path, const Options& o, double sidecar_rate, std::size_t window) {
  signal::ReadOptions ro;
  ro.format = signal::parse_format(o.format);
  ro.variable = o.variable;
  ro.channel = o.channel;
  ro.column = o.column;
  // Only offset + the window is analysed: the reader stops there instead of expanding a whole
  // (possibly highly compressed) file into memory first.
  const std::size_t span = window > 0 ? std::min(window, kMaxWholeWindow) : kMaxWholeWindow;
  ro.max_samples = o.offset > SIZE_MAX - span ? SIZE_MAX : o.offset + span;
  ro.over_limit = signal::OverLimit::cut;
  Loaded l;
  l.sig = signal::read_signal(path, ro);
  l.rate = signal::reconcile_sample_rate(path, l.sig.sample_rate_hz, sidecar_rate, o.cli_rate);
  if (o.offset >= l.sig.samples.size())
    throw UsageError(path + ": --offset beyond the signal's " + std::to_string(l.sig.samples.size()) + " samples");
  std::size_t n = l.sig.samples.size() - o.offset;
  if (window > 0) n = std::min(n, window);
  n = std::min(n, kMaxWholeWindow);
  l.x = std::span<const float>(l.sig.samples.data() + o.offset, n);
  return l;
}

// The shaft speed from the file when neither sidecar nor command line gave one.
void complete_speed(diag::MachineConfig& machine, const Loaded& l, const std::string& path) {
  if (!(machine.shaft_speed_hz > 0) && !(machine.has_gearbox && machine.gearbox.carrier_speed_hz > 0)) {
    if (!(l.sig.shaft_speed_hz_hint > 0))
      throw UsageError(path + ": no shaft speed: give --shaft-hz or a sidecar with shaft_speed_hz");
    machine.shaft_speed_hz = l.sig.shaft_speed_hz_hint;
  }
  if (machine.has_gearbox && !(machine.gearbox.carrier_speed_hz > 0))
    machine.gearbox.carrier_speed_hz = machine.nominal_reference_hz();
}

diag::WindowContext context_of(const Loaded& l, const diag::MachineConfig& machine) {
  diag::WindowContext ctx;
  ctx.sample_rate_hz = l.rate;
  ctx.speed_hz = machine.nominal_reference_hz();
  if (l.sig.truncated) ctx.quality |= diag::quality::kTruncated;
  return ctx;
}

// Flags after which a window has no diagnosis: the chain's fatal ones, and a failed envelope stage.
constexpr std::uint32_t kUnanalysable = diag::quality::kFatalFlags | diag::quality::kEnvelopeFailed;

std::string fatal_reasons(std::uint32_t flags) {
  std::string why;
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1)
    if ((flags & bit) && (bit & kUnanalysable))
      why += std::string(why.empty() ? "" : ", ") + diag::quality::flag_name(bit);
  return why;
}

// The healthy reference's scores: a saved baseline, or a healthy signal analysed here with the
// same chain on a window of the same length.
analyze::Baseline baseline_scores(const Options& o, const diag::ChainParams& params, const diag::MachineConfig& machine,
                                  double sidecar_rate, std::size_t n) {
  const auto mj = analyze::machine_json(machine);
  const auto cj = analyze::params_json(params);
  if (analyze::is_saved_baseline(o.baseline)) return analyze::load_baseline(o.baseline, mj, cj);
  Options bo = o;
  bo.offset = 0;
  const Loaded l = load_window(o.baseline, bo, sidecar_rate, n);
  diag::Chain chain(params, machine, std::max<std::size_t>(l.x.size(), 1024), l.rate);
  const diag::WindowResult& r = chain.analyze(l.x, context_of(l, machine));
  if (r.flags & kUnanalysable)
    throw UsageError(o.baseline + ": the baseline signal cannot be analysed (" + fatal_reasons(r.flags) + ")");
  analyze::Baseline b;
  b.source = o.baseline;
  b.samples = l.x.size();
  b.scores_db = r.diagnosis.scores_db;
  return b;
}

// The window's diagnosis again, its scores now judged against the baseline's.
void judge_against(const analyze::Baseline& base, const diag::ClassifierParams& cp, double margin_db,
                   diag::WindowResult& r) {
  const diag::FaultEvidence e{r.diagnosis.scores_db, r.diagnosis.pattern_db, r.diagnosis.rival_db};
  r.diagnosis = diag::diagnose(e, cp, analyze::baseline_offsets(base, cp.detect_db, margin_db));
  if (r.flags & diag::quality::kDoubtFlags) r.diagnosis.confidence *= 0.5;  // as the chain does
}

nlohmann::ordered_json baseline_json(const analyze::Baseline& b, double margin_db) {
  return {{"source", b.source},
          {"samples", b.samples},
          {"margin_db", margin_db},
          {"scores_db", {{"inner_race", b.scores_db[0]}, {"outer_race", b.scores_db[1]}, {"ball", b.scores_db[2]}}}};
}

void print_text(const std::string& path, const diag::WindowResult& r) {
  auto shown = [](double v) { return std::isfinite(v) ? v : 0.0; };  // as the JSON reports them
  std::printf("%s: %s (confidence %.2f); kurtosis raw %.2f, LP %.2f, MED %.2f; band %.0f-%.0f Hz\n", path.c_str(),
              diag::to_string(r.diagnosis.state), r.diagnosis.confidence, shown(r.kurtosis_raw), shown(r.kurtosis_lp),
              shown(r.kurtosis_med), r.band_low_hz, r.band_high_hz);
  for (std::size_t i = 0; i < r.family_count; ++i) {
    const auto& f = r.families[i];
    std::printf("  %-14s expected %8.3f Hz found %8.3f Hz  SNR %5.1f dB  sidebands %5.1f dB  %d/%d harmonics\n",
                diag::to_string(f.kind), f.expected_hz, f.found_hz, f.snr_db, f.sideband_snr_db, f.harmonics_found,
                f.harmonics);
  }
  std::string flags;
  for (std::uint32_t bit = 1; bit != 0; bit <<= 1)
    if (r.flags & bit) flags += std::string(flags.empty() ? "" : ", ") + diag::quality::flag_name(bit);
  if (!flags.empty()) std::printf("  flags: %s\n", flags.c_str());
}

// A window the chain refused: what it lacks on stderr, the flags in the JSON; exit status 2.
int report_unanalysable(const Options& o, const Loaded& l, const diag::Chain& chain, const diag::WindowResult& r,
                        nlohmann::ordered_json& out) {
  out.update(analyze::result_json(r, chain));
  std::cerr << "torsion-analyze: " << o.signal_path << ": cannot analyse this signal (" << fatal_reasons(r.flags)
            << "; " << l.x.size() << " samples at " << r.sample_rate_hz << " Hz, reference speed "
            << r.reference_speed_hz << " Hz";
  if (r.flags & (diag::quality::kTooShort | diag::quality::kTooLong))
    std::cerr << "; the chain takes " << chain.min_window() << " to " << chain.max_window() << " samples";
  std::cerr << ")\n";
  if (o.json) std::cout << out.dump(1) << '\n';
  return 2;
}

int run(int argc, char** argv) {
  CLI::App app{"torsion-analyze: planet-bearing / bearing fault diagnosis of one recorded signal "
               "(conditioning -> pre-whitening -> MED -> band -> squared envelope -> fault evidence)"};
  Options o;
  diag::MachineConfig machine;
  diag::ChainParams params;
  Overrides ov(app);
  add_io_options(app, o);
  add_machine_options(ov, o, machine);
  add_chain_options(ov, params);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  apply_chain_config(o.chain_config, params);
  if (o.bench_runs == 0 && o.signal_path.empty()) throw UsageError("no SIGNAL given (see --help)");
  const MachineSource src = resolve_machine(o, app, ov, machine);
  diag::validate(params);  // throws std::invalid_argument naming the field
  if (o.bench_runs > 0) {
    std::cout << analyze::run_bench(params, machine, o.bench_runs).dump(1) << '\n';
    return 0;
  }
  const double sidecar_rate = src.have_meta ? src.meta.sample_rate_hz : 0.0;
  const Loaded l = load_window(o.signal_path, o, sidecar_rate, o.window);
  complete_speed(machine, l, o.signal_path);

  diag::Chain chain(params, machine, std::max<std::size_t>(l.x.size(), 1024), l.rate);
  diag::WindowResult r = chain.analyze(l.x, context_of(l, machine));

  nlohmann::ordered_json out;
  out["signal"] = o.signal_path;
  out["variable"] = l.sig.variable;
  if (src.have_meta) out["sidecar"] = o.meta_path;
  if (src.have_meta && !src.meta.quantity.empty()) out["quantity"] = src.meta.quantity;
  out["machine"] = analyze::machine_json(machine);
  if ((r.flags & kUnanalysable) != 0) return report_unanalysable(o, l, chain, r, out);
  if (!o.save_baseline.empty()) {
    analyze::Baseline b{o.signal_path, r.diagnosis.scores_db, l.x.size()};
    analyze::save_baseline(o.save_baseline, b, analyze::machine_json(machine), analyze::params_json(params));
  }
  std::optional<analyze::Baseline> base;
  if (!o.baseline.empty()) {
    base = baseline_scores(o, params, machine, sidecar_rate, l.x.size());
    judge_against(*base, params.classifier, o.baseline_margin_db, r);
  }
  out.update(analyze::result_json(r, chain));
  if (base) out["baseline"] = baseline_json(*base, std::max(params.classifier.detect_db, o.baseline_margin_db));
  if (!o.plot_dir.empty()) {
    // An unwritable --plot folder is the user's to fix (exit 2), not an internal error.
    try {
      std::cerr << "torsion-analyze: " << analyze::write_plots(o.plot_dir, l.x, chain, r) << '\n';
    } catch (const std::runtime_error& e) {
      throw UsageError("--plot " + o.plot_dir + ": " + e.what());
    }
  }
  if (o.json) {
    std::cout << out.dump(1) << '\n';
  } else {
    print_text(o.signal_path, r);
    if (base) std::printf("  judged against the baseline %s\n", base->source.c_str());
  }
  return 0;
}

// "<path>: <operation>: <reason>" from libstdc++'s "filesystem error: <operation>: <reason> [<path>]".
std::string filesystem_message(const std::filesystem::filesystem_error& e) {
  std::string what = e.what();
  const std::string prefix = "filesystem error: ";
  if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
  if (const auto bracket = what.find(" ["); bracket != std::string::npos) what.erase(bracket);
  return e.path1().empty() ? what : e.path1().string() + ": " + what;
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
  } catch (const torsion::analyze::BaselineError& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const UsageError& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "torsion-analyze: " << e.what() << '\n';
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // A path the user gave that the file system refused: not an internal error.
    std::cerr << "torsion-analyze: " << filesystem_message(e) << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "torsion-analyze: internal error: " << e.what() << '\n';
    return 1;
  }
}
