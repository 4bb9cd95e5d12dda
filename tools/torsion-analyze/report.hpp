// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-analyze's pieces: the JSON report, the gnuplot figures, the --bench run.

#include <cstddef>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "diag/chain.hpp"

namespace torsion::analyze {

// The report object (contract in docs/chain.md): kurtosis.{raw,lp,med}, diagnosis.{state,confidence},
// families[] with expected/found frequency and SNR, flags, band, indicators.
nlohmann::ordered_json result_json(const diag::WindowResult& r, const diag::Chain& chain);
nlohmann::ordered_json machine_json(const diag::MachineConfig& m);
nlohmann::ordered_json params_json(const diag::ChainParams& p);

// Writes waveform (raw / after LP / after MED), envelope spectrum (fault harmonics marked) and
// order spectrum figures as SVG into dir via gnuplot. Returns a message for stderr: what was
// written, or why nothing was (gnuplot absent, gnuplot failed). Never throws for gnuplot's absence;
// throws std::runtime_error when dir cannot be created or written.
std::string write_plots(const std::string& dir, std::span<const float> window, const diag::Chain& chain,
                        const diag::WindowResult& r);

// Runs the full chain `runs` times on a synthetic 65,536-sample window; JSON with median_s,
// per-stage medians and samples per second at 50 % overlap.
nlohmann::ordered_json run_bench(const diag::ChainParams& params, const diag::MachineConfig& machine, int runs);

}  // namespace torsion::analyze
