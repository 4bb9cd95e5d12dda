// SPDX-License-Identifier: Apache-2.0
#include <algorithm>
#include <vector>

#include "diag/synthetic_signal.hpp"
#include "report.hpp"

namespace torsion::analyze {

namespace {
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}
}  // namespace

nlohmann::ordered_json run_bench(const diag::ChainParams& params, const diag::MachineConfig& machine, int runs) {
  constexpr std::size_t kWindow = 65536;
  const double ref = machine.nominal_reference_hz() > 0 ? machine.nominal_reference_hz() : 25.0;
  const diag::FamilySet fam = diag::expected_families(machine, ref);
  // The rate: enough for ten harmonics of the highest fault line and a resonance above them.
  double f_max = 0;
  for (std::size_t i = 0; i < 3; ++i) f_max = std::max(f_max, fam.specs[i].fundamental_hz);
  const double fs = std::max(20000.0, 40.0 * f_max);
  diag::SyntheticSignal s;
  s.sample_rate_hz = fs;
  s.fault_hz = fam.specs[0].fundamental_hz;
  s.mod1_hz = fam.race_hz;
  s.mod1_depth = 0.5;
  s.resonance_hz = 0.2 * fs;
  s.mesh_hz = 30 * ref;
  s.mesh_amplitude = 2.0;
  s.noise_rms = 0.2;
  std::vector<float> x(kWindow);
  diag::synthesize(s, x);

  diag::Chain chain(params, machine, kWindow, fs);
  diag::WindowContext ctx;
  ctx.sample_rate_hz = fs;
  ctx.speed_hz = ref;
  std::vector<double> total, checks, lp, med, band, env, fams, spectra;
  runs = std::max(runs, 1);
  for (int i = 0; i < runs; ++i) {
    const auto& r = chain.analyze(x, ctx);
    total.push_back(r.times.total_s);
    checks.push_back(r.times.checks_s);
    lp.push_back(r.times.lp_s);
    med.push_back(r.times.med_s);
    band.push_back(r.times.band_s);
    env.push_back(r.times.envelope_s);
    fams.push_back(r.times.families_s);
    spectra.push_back(r.times.spectra_s);
  }
  const double m = median(total);
  nlohmann::ordered_json j;
  j["window_samples"] = kWindow;
  j["runs"] = runs;
  j["sample_rate_hz"] = fs;
  j["median_s"] = m;
  j["min_s"] = *std::min_element(total.begin(), total.end());
  j["stages_median_s"] = {{"checks", median(checks)}, {"lp", median(lp)},         {"med", median(med)},
                          {"band", median(band)},     {"envelope", median(env)}, {"families", median(fams)},
                          {"spectra", median(spectra)}};
  // 50 % overlap: each window brings kWindow / 2 new samples.
  j["samples_per_s_50pct_overlap"] = m > 0 ? 0.5 * kWindow / m : 0.0;
  j["diagnosis"] = diag::to_string(chain.result().diagnosis.state);
  j["params"] = params_json(params);
  return j;
}

}  // namespace torsion::analyze
