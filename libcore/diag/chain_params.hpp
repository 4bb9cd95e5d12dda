// SPDX-License-Identifier: Apache-2.0
#pragma once
// Parameters of the diagnostic chain (docs/chain.md): IAS window -> linear prediction residual ->
// MED -> band selection -> squared envelope -> fault families -> diagnosis. The "chain" object of
// a channel in the daemon config; torsion-analyze overrides every field from its command line.
//
//   "chain": {
//     "lp": { "order": 100, "auto_order": false, "min_order": 10, "max_order": 100, "order_step": 5,
//             "method": "yule_walker", "fit": "per_window" },          // per_window | baseline
//     "med": { "enabled": true, "filter_length": 30, "max_iterations": 30, "tolerance": 1e-4,
//              "fit": "per_window" },
//     "band": { "selection": "kurtogram", "max_level": 7, "min_bandwidth_factor": 3.0,
//               "low_hz": 0, "high_hz": 0, "min_low_hz": 0 },           // kurtogram | fixed | none
//     "families": { "harmonics": 8, "sidebands": 3, "slip_tolerance": 0.02,
//                   "floor_halfwidth_fraction": 0.5, "snr_clip_db": 30 },
//     "classifier": { "detect_db": 12.0, "sideband_weight": 0.3 },
//     "spectra": { "raw_max_order": 0, "envelope_max_order": 0 }       // 0 = automatic
//   }

#include <cstddef>

#include "config/json_reader.hpp"

namespace torsion::diag {

enum class FitMode { per_window, baseline };  // fit every window, or once (baseline) and hold
enum class BandSelection { kurtogram, fixed, none };
enum class LpMethod { yule_walker, burg };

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

struct MedChainParams {
  bool enabled = true;
  int filter_length = 30;
  int max_iterations = 30;
  double tolerance = 1e-4;
  FitMode fit = FitMode::per_window;
};

struct BandParams {
  BandSelection selection = BandSelection::kurtogram;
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
  double snr_clip_db = 30.0;          // a line's SNR counts at most this much in a family score
};

struct ClassifierParams {
  double detect_db = 12.0;       // a fault score above this is a fault (offline, no baseline)
  double sideband_weight = 0.3;  // weight of the sideband score in a fault score
  double confidence_scale_db = 6.0;  // score distance over which the confidence goes 0.5 -> ~0.9
};

struct SpectraParams {
  double raw_max_order = 0.0;       // order range of the raw IAS order spectrum (0: whole band)
  double envelope_max_order = 0.0;  // of the envelope order spectrum (0: harmonics of the highest family)
};

struct ChainParams {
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

}  // namespace torsion::diag
