// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameters of the diagnostic chain (docs/chain.md): IAS window -> linear prediction residual ->
// MED -> band selection -> squared envelope -> fault families -> diagnosis. The "chain" object of
// a channel in the daemon config; torsion-analyze overrides every field from its command line.
//
//   "chain": {
//     "conditioning": { "enabled": true, "outlier_factor": 3, "max_outlier_run": 4,
//                       "min_dropout_run": 24, "max_dropout_run": 2048 },
//     "whitening": "lp",                                                 // lp | cepstrum
//     "lp": { "order": 100, "auto_order": false, "min_order": 10, "max_order": 100, "order_step": 5,
//             "method": "yule_walker", "fit": "per_window" },          // per_window | baseline
//     "med": { "enabled": true, "filter_length": 30, "max_iterations": 30, "tolerance": 1e-4,
//              "fit": "per_window", "max_event_share": 0.5 },
//     "band": { "selection": "none", "max_level": 7, "min_bandwidth_factor": 3.0,
//               "low_hz": 0, "high_hz": 0, "min_low_hz": 0 },
//                   // none | kurtogram | infogram | infogram_average | fixed
//     "families": { "harmonics": 8, "sidebands": 3, "slip_tolerance": 0.02,
//                   "floor_halfwidth_fraction": 0.5, "snr_clip_db": 40 },
//     "classifier": { "detect_db": 3.0, "sideband_weight": 0.5, "modulation_weight": 0.5,
//                     "contrast_weight": 1.0, "line_noise_db": 4.0, "coincidence_bins": 2.5,
//                     "confidence_scale_db": 6.0 },
//     "spectra": { "raw_max_order": 0, "envelope_max_order": 0 }       // 0 = automatic
//   }

#include <cstddef>
#include <string>

#include "config/json_reader.hpp"

namespace torsion::diag {

enum class FitMode { per_window, baseline };  // fit every window, or once (baseline) and hold
enum class BandSelection { kurtogram, infogram, infogram_average, fixed, none };
enum class LpMethod { yule_walker, burg };
// Pre-whitening before MED: the linear-prediction residual (an AR model of the window, paper
// Section 4.2), or cepstrum pre-whitening (Borghesani et al., MSSP 36 (2013): the amplitude
// spectrum flattened, the phase kept; no model order). lp.enabled = false turns either off.
enum class Whitening { lp, cepstrum };

struct LpParams {
  bool enabled = true;
  int order = 100;
  bool auto_order = false;  // choose the order in [min_order, max_order] maximising residual kurtosis
  int min_order = 10;
  int max_order = 100;
  int order_step = 5;
  LpMethod method = LpMethod::yule_walker;
  FitMode fit = FitMode::per_window;
};

// Input conditioning (libcore/dsp/conditioning.hpp): isolated spikes and short dropouts are found,
// flagged and repaired before any statistic is taken, so one EMI spike cannot carry the chain.
struct ConditioningChainParams {
  bool enabled = true;
  double outlier_factor = 3.0;          // x the reference deviation (the k-th largest)
  int max_outlier_run = 4;              // longer runs above the threshold are signal, not spikes
  int min_dropout_run = 24;             // shortest run of equal samples that can be a dropout
  int max_dropout_run = 2048;           // longest one repaired
};

struct MedChainParams {
  bool enabled = true;
  int filter_length = 30;
  int max_iterations = 30;
  double tolerance = 1e-4;
  FitMode fit = FitMode::per_window;
  // An output whose largest event (+- filter_length samples) carries more than this share of the
  // 4th moment has locked onto one event, not a fault's train of impulses: MED is set aside
  // (med_failed) and the pre-whitened window goes on.
  double max_event_share = 0.5;
};

struct BandParams {
  BandSelection selection = BandSelection::none;  // the cross-validated choice (docs/evaluation.md)
  int max_level = 7;                  // deepest kurtogram level
  // The demodulation band must be at least this many times the highest fault fundamental wide,
  // so that the envelope keeps the fault lines and their first harmonics (limits the level).
  double min_bandwidth_factor = 3.0;
  double low_hz = 0.0;                // fixed band (selection = fixed)
  double high_hz = 0.0;
  double min_low_hz = 0.0;            // kurtogram bands may not reach below this (shaft/mesh lines)
};

struct FamilyParams {
  int harmonics = 8;                  // harmonics of each fundamental read (<= kMaxHarmonics)
  int sidebands = 3;                  // sideband orders l, k read on each side
  double slip_tolerance = 0.02;       // relative search range around each expected fundamental
  double floor_halfwidth_fraction = 0.5;  // local floor: +- this fraction of the fundamental
  double snr_clip_db = 40.0;          // a line's SNR counts at most this much in a family score
};

// The diagnosis model's parameters (diag/classifier.hpp, docs/chain.md "Diagnosis").
struct ClassifierParams {
  double detect_db = 3.0;          // a fault score above this is a fault (offline, no baseline)
  double sideband_weight = 0.5;    // weight of the mean sideband evidence in a pattern
  double modulation_weight = 0.5;  // weight of the mean modulation-line evidence (ball: the cage line)
  double contrast_weight = 1.0;    // weight of the strongest rival pattern subtracted from a score
  double line_noise_db = 4.0;      // SNR a noise-only line reading reaches (peak of 3 bins / median)
  double harmonic_decay = 1.0;     // line n of a pattern weighs n^-harmonic_decay
  double coincidence_bins = 2.5;   // two predicted lines closer than this are one line
  double confidence_scale_db = 6.0;  // score distance over which the confidence goes 0.5 -> ~0.9
};

struct SpectraParams {
  double raw_max_order = 0.0;       // order range of the raw IAS order spectrum (0: whole band)
  double envelope_max_order = 0.0;  // of the envelope order spectrum (0: harmonics of the highest family)
};

struct ChainParams {
  ConditioningChainParams conditioning;
  Whitening whitening = Whitening::lp;
  LpParams lp;
  MedChainParams med;
  BandParams band;
  FamilyParams families;
  ClassifierParams classifier;
  SpectraParams spectra;
};

// Throws std::invalid_argument naming the field when a value is out of range or inconsistent
// (used by the Chain constructor, so hand-built params are checked as parsed ones are).
void validate(const ChainParams& p);

void parse_chain_params(config::ObjectReader& r, ChainParams& out);

// A chain-config file (torsion-analyze --chain-config, the detectability study): a document
// holding a "chain" object, or the chain object itself, applied over `out`. Throws
// config::ConfigError with every problem and its pointer.
void load_chain_params(const std::string& path, ChainParams& out);

}  // namespace torsion::diag
