// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's stdout report (report.hpp).

#include <cstdio>
#include <ostream>
#include <sstream>

#include "format.hpp"
#include "report.hpp"
#include "statistics.hpp"

namespace torsion::detectability {
namespace {

// snprintf into N characters (longer output is cut), appended to out. The tables' column widths
// are printf widths.
template <std::size_t N, typename... Args>
void put(std::ostream& out, const char* format, Args... args) {
  char b[N];
  std::snprintf(b, sizeof b, format, args...);
  out << b;
}

void write_setup(std::ostream& out, const Options& opt, const Study& s, const RunCost& cost) {
  out << "torsion-detectability: " << model::to_string(s.kind)
      << " spall on planet 1 (load zone), slippage (jitter) "
      << "in every window; model " << s.fs << " Hz, carrier " << fmt("%.4f", s.carrier_hz) << " Hz\n";
  out << "windows: " << s.fault_windows << " per spall, " << s.healthy_windows
      << " healthy (slippage); detection = "
      << "offline diagnosis '" << diag::to_string(expected_state(s.kind))
      << "'; false alarm = healthy window diagnosed as any fault\n";
  if (s.noise_ref_lines > 0)
    out << "noise: rms per sample scaled by sqrt(R/" << s.noise_ref_lines
        << ") (the same density per Hz for every R)\n";
  out << "criterion: P_d >= " << opt.pd_target * 100 << " % (observed), false alarms < "
      << opt.fa_target * 100 << " % (observed)\n";
  out << "wall " << fmt("%.0f", cost.wall_s) << " s, CPU " << fmt("%.0f", cost.cpu_s) << " s, " << opt.threads
      << " threads, " << cpu_model() << "\n\n";
}

void write_encoders(std::ostream& out, const Study& s) {
  out << "encoders                 window        ticks/line  eq.41 min f   quant. step  jitter noise (rad/s "
         "rms, est.)\n";
  for (const auto& e : s.encoders) {
    const EncoderFigures f = encoder_figures(s, e);
    put<256>(out, "  %-22s %6zu l %5.2f s  %9.0f  %8.0f Hz  %.2e     %.2e\n", encoder_label(e, true).c_str(),
             e.window, f.window_s, f.ticks_per_line, f.eq41_min_counter_clock_hz, f.quantisation_step_rad_s,
             f.jitter_noise_rms_rad_s);
  }
  out << "  (eq. 41 with f_shaft = f_c, n_h = 20, Δf = 0.5 Hz; quantisation step = one tick of eq. 40;\n"
         "   jitter noise ≈ √2 σ_t ω f_line, per sample)\n";
  out << "spall runs: " << s.runs.size() << " distinct of " << s.spalls.size()
      << " requested (depths beyond what the ball can drop are the same spall)\n";
}

// One noise level under one rule: a row per spall, a column per encoder.
void write_detection_table(std::ostream& out, const Options& opt, const Study& s,
                           const std::vector<Cell>& cells, Rule rule, std::size_t n) {
  const Criteria criteria{opt.pd_target, opt.fa_target};
  out << "\nDetections / windows, " << rule_name(rule) << ", noise " << s.noise[n] << " rad/s\n";
  put<128>(out, "  %-24s", "L x depth mm (drop um)");
  for (std::size_t e = 0; e < s.encoders.size(); ++e)
    put<128>(out, " %12s", encoder_label(s.encoders[e], opt.several_jitters()).c_str());
  out << "\n";
  for (std::size_t k = 0; k < s.spalls.size(); ++k) {
    const auto& sp = s.spalls[k];
    put<128>(out, "  %-12s (%6.1f)      ", spall_label(sp).c_str(), sp.drop_m * 1e6);
    for (std::size_t e = 0; e < s.encoders.size(); ++e) {
      const auto& p = cells[s.column(e, n)].spalls_under(rule)[k];
      put<128>(out, " %9zu/%-2zu%s", p.detections, p.windows, criteria.detected(p) ? "*" : " ");
    }
    out << "\n";
  }
  put<128>(out, "  %-24s", "false alarms / healthy");
  for (std::size_t e = 0; e < s.encoders.size(); ++e) {
    const auto& c = cells[s.column(e, n)];
    put<128>(out, " %9zu/%-3zu", c.alarms_under(rule), c.healthy);
  }
  out << "\n";
  if (rule == Rule::calibrated) {
    put<128>(out, "  %-24s", "threshold (dB)");
    for (std::size_t e = 0; e < s.encoders.size(); ++e)
      put<128>(out, " %12.1f", cells[s.column(e, n)].threshold_db);
    out << "\n";
  }
}

// The false-alarm column: alarms/healthy, rate and upper bound (offline), or the threshold.
std::string false_alarm_summary(const Cell& cell, Rule rule) {
  if (rule == Rule::calibrated) return fmt("%.1f dB", cell.threshold_db);
  const std::size_t al = cell.alarms;
  return std::to_string(al) + "/" + std::to_string(cell.healthy) + " " +
         fmt("%.1f%%",
             cell.healthy ? 100.0 * static_cast<double>(al) / static_cast<double>(cell.healthy) : 0.0) +
         " <" + fmt("%.1f%%", 100 * upper95(al, cell.healthy));
}

// One column's row: per length the smallest detected depth, then the smallest spall overall.
void write_smallest_row(std::ostream& out, const Options& opt, const Study& s, const Cell& cell, Rule rule,
                        std::size_t c) {
  const Criteria criteria{opt.pd_target, opt.fa_target};
  put<256>(out, "  %-16s %-8g %-24s", encoder_label(s.encoder_of(c), opt.several_jitters()).c_str(),
           s.noise_of(c), false_alarm_summary(cell, rule).c_str());
  const auto& ps = cell.spalls_under(rule);
  for (double l : opt.lengths_mm) {
    std::string v = "-";
    for (std::size_t k = 0; k < s.spalls.size(); ++k) {
      if (s.spalls[k].length_m == l * 1e-3 && criteria.detected(ps[k])) {
        v = fmt("%g", s.spalls[k].depth_m * 1e3);
        break;
      }
    }
    put<256>(out, " %-7s", v.c_str());
  }
  const long k = criteria.smallest(s.spalls, ps);
  std::string sm = k < 0 ? std::string("none")
                         : spall_label(s.spalls[static_cast<std::size_t>(k)]) + " (" +
                               fmt("%.1f", s.spalls[static_cast<std::size_t>(k)].drop_m * 1e6) + ")";
  if (rule == Rule::offline && !criteria.meets_fa_target(cell)) sm += "  [false alarms fail]";
  out << "  " << sm << "\n";
}

void write_smallest_table(std::ostream& out, const Options& opt, const Study& s,
                          const std::vector<Cell>& cells, Rule rule) {
  const bool offline = rule == Rule::offline;
  out << "\nSmallest detectable spall, " << rule_name(rule) << " (P_d >= " << opt.pd_target * 100 << " %; "
      << (offline ? "FA: alarms/healthy, observed rate, one-sided 95 % upper bound)\n"
                  : "threshold in dB; FA 0 in-sample, ~1/(n+1) on new windows)\n");
  put<256>(out, "  %-16s %-8s %-24s", "encoder", "noise", offline ? "false alarms" : "threshold");
  for (double l : opt.lengths_mm) put<256>(out, " L=%-5g", l);
  out << "  smallest (L x depth mm, drop um)\n";
  for (std::size_t c = 0; c < cells.size(); ++c) write_smallest_row(out, opt, s, cells[c], rule, c);
  out << "  (per length: the smallest depth in mm with P_d >= target; '-': none)\n";
}

}  // namespace

const char* rule_name(Rule r) {
  return r == Rule::offline ? "offline rule (the chain's diagnosis)"
                            : "calibrated threshold (highest healthy score, >= detect_db)";
}

std::string text_report(const Options& opt, const Study& s, const std::vector<Cell>& cells,
                        const RunCost& cost) {
  std::ostringstream out;
  write_setup(out, opt, s, cost);
  write_encoders(out, s);
  for (Rule rule : kRules)
    for (std::size_t n = 0; n < s.noise.size(); ++n) write_detection_table(out, opt, s, cells, rule, n);
  out << "  (* = P_d >= " << opt.pd_target * 100 << " %)\n";
  for (Rule rule : kRules) write_smallest_table(out, opt, s, cells, rule);
  return out.str();
}

}  // namespace torsion::detectability
