// SPDX-License-Identifier: Apache-2.0
// Figures of the paper's kinds through gnuplot (tools/common/gnuplot.hpp): data files and a script
// are written into the directory, then gnuplot renders SVGs from them.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "gnuplot.hpp"
#include "report.hpp"

namespace torsion::analyze {

using tools::gnuplot::quote_path;
using tools::gnuplot::write_or_throw;

std::string write_plots(const std::string& dir_s, std::span<const float> window, const diag::Chain& chain,
                        const diag::WindowResult& r) {
  namespace fs = std::filesystem;
  const fs::path dir(dir_s);
  tools::gnuplot::make_plot_dir(dir);
  const double rate = r.sample_rate_hz;
  const auto lp = chain.lp_residual();
  const auto med = chain.med_output();
  {  // waveforms: time, raw, after LP, after MED (decimated to at most 20000 points per trace)
    std::ofstream o(dir / "waveform.dat");
    const std::size_t n = window.size();
    const std::size_t step = std::max<std::size_t>(1, n / 20000);
    for (std::size_t i = 0; i < n; i += step) {
      o << static_cast<double>(i) / rate << ' ' << window[i] << ' ' << (i < lp.size() ? lp[i] : 0.0f) << ' '
        << (i < med.size() ? med[i] : 0.0f) << '\n';
    }
    if (!o) throw std::runtime_error("cannot write " + (dir / "waveform.dat").string());
  }
  double f_top = 0;
  for (std::size_t i = 0; i < 3 && i < r.family_count; ++i) f_top = std::max(f_top, r.families[i].expected_hz);
  f_top *= 10.0;
  {  // squared-envelope spectrum up to 10 x the highest fault fundamental
    std::ofstream o(dir / "envelope.dat");
    const auto ses = chain.envelope_spectrum();
    const double bin = chain.bin_hz();
    for (std::size_t k = 0; k < ses.size() && k * bin <= f_top; ++k) o << k * bin << ' ' << ses[k] << '\n';
  }
  {  // raw order spectrum
    std::ofstream o(dir / "order.dat");
    for (std::size_t k = 0; k < r.raw_spectrum.bins; ++k) o << k * r.raw_spectrum.order_step << ' ' << r.raw_spectrum.amplitude[k] << '\n';
  }
  std::string marks;
  static const char* kColours[3] = {"#d62728", "#1f77b4", "#2ca02c"};
  for (std::size_t i = 0; i < 3 && i < r.family_count; ++i) {
    const auto& f = r.families[i];
    const double f0 = f.found_hz > 0 ? f.found_hz : f.expected_hz;
    for (int n = 1; n <= 10 && n * f0 <= f_top; ++n)
      marks += "set arrow from " + std::to_string(n * f0) + ", graph 0 to " + std::to_string(n * f0) +
               ", graph 1 nohead dt 2 lc rgb '" + kColours[i] + "'\n";
  }
  std::string script;
  script += "set terminal svg size 1000,800 dynamic background rgb 'white'\n";
  script += "set output " + quote_path(dir / "waveform.svg") + "\n";
  script += "set multiplot layout 3,1 title 'Waveform: raw, after linear prediction, after MED'\n";
  script += "set xlabel 'time (s)'\nunset key\n";
  script += "plot " + quote_path(dir / "waveform.dat") + " using 1:2 with lines lc rgb '#333333' title 'raw'\n";
  script += "plot " + quote_path(dir / "waveform.dat") + " using 1:3 with lines lc rgb '#1f77b4' title 'LP'\n";
  script += "plot " + quote_path(dir / "waveform.dat") + " using 1:4 with lines lc rgb '#d62728' title 'MED'\n";
  script += "unset multiplot\n";
  script += "set terminal svg size 1000,500 dynamic background rgb 'white'\n";
  script += "set output " + quote_path(dir / "envelope_spectrum.svg") + "\n";
  script += "set title sprintf('Squared-envelope spectrum, band %.0f-%.0f Hz: BPFI red, BPFO blue, BSF green (diagnosis: " +
            std::string(diag::to_string(r.diagnosis.state)) + ")', " + std::to_string(r.band_low_hz) + ", " +
            std::to_string(r.band_high_hz) + ")\n";
  script += "set xlabel 'frequency (Hz)'\nset ylabel 'amplitude'\n" + marks;
  script += "plot " + quote_path(dir / "envelope.dat") + " using 1:2 with lines lc rgb '#333333'\n";
  script += "unset arrow\n";
  script += "set output " + quote_path(dir / "order_spectrum.svg") + "\n";
  script += "set title 'Order spectrum of the raw signal'\nset xlabel 'order (of the reference speed)'\n";
  script += "set logscale y\n";
  script += "plot " + quote_path(dir / "order.dat") + " using 1:($2 > 0 ? $2 : NaN) with lines lc rgb '#333333'\n";
  write_or_throw(dir / "figures.gp", script);
  const tools::gnuplot::Rendered rendered = tools::gnuplot::render(dir, dir / "figures.gp");
  if (!rendered.ok) return rendered.message;
  return "wrote " + (dir / "waveform.svg").string() + ", envelope_spectrum.svg, order_spectrum.svg";
}

}  // namespace torsion::analyze
