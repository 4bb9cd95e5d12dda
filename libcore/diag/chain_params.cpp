// SPDX-License-Identifier: Apache-2.0
#include "diag/chain_params.hpp"

#include <stdexcept>
#include <string>

#include "diag/window_result.hpp"

namespace torsion::diag {

using config::ObjectReader;
using config::Range;

namespace {

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument("chain parameter " + field + ": " + what);
}

void read_fit(ObjectReader& r, FitMode& out) {
  r.optional_enum("fit", out, {{"per_window", FitMode::per_window}, {"baseline", FitMode::baseline}});
}

}  // namespace

void validate(const ChainParams& p) {
  const auto& c = p.conditioning;
  if (!(c.outlier_factor > 1)) bad("conditioning.outlier_factor", "must be > 1");
  if (c.max_outlier_run < 1 || c.max_outlier_run > 15) bad("conditioning.max_outlier_run", "must be in [1, 15]");
  if (c.min_dropout_run < 2 || c.min_dropout_run > c.max_dropout_run)
    bad("conditioning.min_dropout_run/max_dropout_run", "need 2 <= min_dropout_run <= max_dropout_run");
  if (p.lp.order < 1 || p.lp.order > kMaxLpOrder) bad("lp.order", "must be in [1, " + std::to_string(kMaxLpOrder) + "]");
  if (p.lp.min_order < 1 || p.lp.max_order > kMaxLpOrder || p.lp.min_order > p.lp.max_order)
    bad("lp.min_order/max_order", "need 1 <= min_order <= max_order <= " + std::to_string(kMaxLpOrder));
  if (p.lp.order_step < 1) bad("lp.order_step", "must be >= 1");
  if (p.med.filter_length < 2 || p.med.filter_length > kMaxMedLength)
    bad("med.filter_length", "must be in [2, " + std::to_string(kMaxMedLength) + "]");
  if (p.med.max_iterations < 1) bad("med.max_iterations", "must be >= 1");
  if (!(p.med.tolerance >= 0)) bad("med.tolerance", "must be >= 0");
  if (!(p.med.max_event_share > 0 && p.med.max_event_share <= 1)) bad("med.max_event_share", "must be in (0, 1]");
  if (p.band.max_level < 0 || p.band.max_level > 10) bad("band.max_level", "must be in [0, 10]");
  if (!(p.band.min_bandwidth_factor >= 0)) bad("band.min_bandwidth_factor", "must be >= 0");
  if (p.band.selection == BandSelection::fixed && !(p.band.high_hz > p.band.low_hz && p.band.low_hz >= 0))
    bad("band.low_hz/high_hz", "a fixed band needs 0 <= low_hz < high_hz");
  if (p.families.harmonics < 1 || p.families.harmonics > static_cast<int>(kMaxHarmonics))
    bad("families.harmonics", "must be in [1, " + std::to_string(kMaxHarmonics) + "]");
  if (p.families.sidebands < 0 || p.families.sidebands > 5) bad("families.sidebands", "must be in [0, 5]");
  if (!(p.families.slip_tolerance >= 0 && p.families.slip_tolerance <= 0.2))
    bad("families.slip_tolerance", "must be in [0, 0.2]");
  if (!(p.families.floor_halfwidth_fraction > 0 && p.families.floor_halfwidth_fraction <= 2))
    bad("families.floor_halfwidth_fraction", "must be in (0, 2]");
  if (!(p.families.snr_clip_db > 0)) bad("families.snr_clip_db", "must be > 0");
  if (!(p.classifier.confidence_scale_db > 0)) bad("classifier.confidence_scale_db", "must be > 0");
  if (!(p.classifier.sideband_weight >= 0)) bad("classifier.sideband_weight", "must be >= 0");
  if (!(p.classifier.modulation_weight >= 0)) bad("classifier.modulation_weight", "must be >= 0");
  if (!(p.classifier.contrast_weight >= 0)) bad("classifier.contrast_weight", "must be >= 0");
  if (!(p.classifier.line_noise_db >= 0)) bad("classifier.line_noise_db", "must be >= 0");
  if (!(p.classifier.coincidence_bins >= 0)) bad("classifier.coincidence_bins", "must be >= 0");
  if (!(p.classifier.harmonic_decay >= 0 && p.classifier.harmonic_decay <= 4))
    bad("classifier.harmonic_decay", "must be in [0, 4]");
}

void parse_chain_params(ObjectReader& r, ChainParams& out) {
  {
    ObjectReader c = r.object("conditioning");
    c.optional("enabled", out.conditioning.enabled);
    c.optional("outlier_factor", out.conditioning.outlier_factor, Range{1, 1e6, true, false});
    c.optional("max_outlier_run", out.conditioning.max_outlier_run, Range::closed(1, 15));
    c.optional("min_dropout_run", out.conditioning.min_dropout_run, Range::closed(2, 1 << 20));
    c.optional("max_dropout_run", out.conditioning.max_dropout_run, Range::closed(2, 1 << 20));
    if (out.conditioning.min_dropout_run > out.conditioning.max_dropout_run)
      c.report("min_dropout_run", "must not exceed max_dropout_run");
    c.finish();
  }
  r.optional_enum("whitening", out.whitening, {{"lp", Whitening::lp}, {"cepstrum", Whitening::cepstrum}});
  {
    ObjectReader lp = r.object("lp");
    lp.optional("enabled", out.lp.enabled);
    lp.optional("order", out.lp.order, Range::closed(1, kMaxLpOrder));
    lp.optional("auto_order", out.lp.auto_order);
    lp.optional("min_order", out.lp.min_order, Range::closed(1, kMaxLpOrder));
    lp.optional("max_order", out.lp.max_order, Range::closed(1, kMaxLpOrder));
    lp.optional("order_step", out.lp.order_step, Range::closed(1, kMaxLpOrder));
    lp.optional_enum("method", out.lp.method, {{"yule_walker", LpMethod::yule_walker}, {"burg", LpMethod::burg}});
    read_fit(lp, out.lp.fit);
    if (out.lp.min_order > out.lp.max_order) lp.report("min_order", "must not exceed max_order");
    lp.finish();
  }
  {
    ObjectReader med = r.object("med");
    med.optional("enabled", out.med.enabled);
    med.optional("filter_length", out.med.filter_length, Range::closed(2, kMaxMedLength));
    med.optional("max_iterations", out.med.max_iterations, Range::closed(1, 1000));
    med.optional("tolerance", out.med.tolerance, Range::non_negative());
    med.optional("max_event_share", out.med.max_event_share, Range{0, 1, true, false});
    read_fit(med, out.med.fit);
    med.finish();
  }
  {
    ObjectReader b = r.object("band");
    b.optional_enum("selection", out.band.selection,
                    {{"kurtogram", BandSelection::kurtogram}, {"infogram", BandSelection::infogram},
                     {"infogram_average", BandSelection::infogram_average}, {"fixed", BandSelection::fixed},
                     {"none", BandSelection::none}});
    b.optional("max_level", out.band.max_level, Range::closed(0, 10));
    b.optional("min_bandwidth_factor", out.band.min_bandwidth_factor, Range::non_negative());
    b.optional("low_hz", out.band.low_hz, Range::non_negative());
    b.optional("high_hz", out.band.high_hz, Range::non_negative());
    b.optional("min_low_hz", out.band.min_low_hz, Range::non_negative());
    if (out.band.selection == BandSelection::fixed && !(out.band.high_hz > out.band.low_hz))
      b.report("high_hz", "a fixed band needs high_hz > low_hz");
    b.finish();
  }
  {
    ObjectReader f = r.object("families");
    f.optional("harmonics", out.families.harmonics, Range::closed(1, static_cast<double>(kMaxHarmonics)));
    f.optional("sidebands", out.families.sidebands, Range::closed(0, 5));
    f.optional("slip_tolerance", out.families.slip_tolerance, Range::closed(0, 0.2));
    f.optional("floor_halfwidth_fraction", out.families.floor_halfwidth_fraction, Range{0, 2, true, false});
    f.optional("snr_clip_db", out.families.snr_clip_db, Range::positive());
    f.finish();
  }
  {
    ObjectReader c = r.object("classifier");
    c.optional("detect_db", out.classifier.detect_db, Range::closed(0, 100));
    c.optional("sideband_weight", out.classifier.sideband_weight, Range::closed(0, 10));
    c.optional("modulation_weight", out.classifier.modulation_weight, Range::closed(0, 10));
    c.optional("contrast_weight", out.classifier.contrast_weight, Range::closed(0, 10));
    c.optional("line_noise_db", out.classifier.line_noise_db, Range::closed(0, 30));
    c.optional("coincidence_bins", out.classifier.coincidence_bins, Range::closed(0, 20));
    c.optional("harmonic_decay", out.classifier.harmonic_decay, Range::closed(0, 4));
    c.optional("confidence_scale_db", out.classifier.confidence_scale_db, Range::positive());
    c.finish();
  }
  {
    ObjectReader s = r.object("spectra");
    s.optional("raw_max_order", out.spectra.raw_max_order, Range::non_negative());
    s.optional("envelope_max_order", out.spectra.envelope_max_order, Range::non_negative());
    s.finish();
  }
  r.finish();
}

void load_chain_params(const std::string& path, ChainParams& out) {
  config::Problems problems;
  const auto doc = config::load_document(path, problems);
  if (problems.empty()) {
    ObjectReader top(doc, "", problems);
    if (top.has("chain")) {
      ObjectReader c = top.object("chain");
      parse_chain_params(c, out);
      top.finish();
    } else {
      parse_chain_params(top, out);
    }
  }
  problems.throw_if_any(path);
}

}  // namespace torsion::diag
