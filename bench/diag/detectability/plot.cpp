// SPDX-License-Identifier: Apache-2.0
// torsion-detectability's --gnuplot figure: P(detect) against the spall, one row per noise level,
// the offline rule on the left and the calibrated threshold on the right, a curve per encoder.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "format.hpp"
#include "report.hpp"
#include "statistics.hpp"

namespace torsion::detectability {
namespace {

namespace fs = std::filesystem;

// The x axis: the distinct spalls (model runs) grouped by length, by relief within a length
// (requested depths beyond the geometric limit are the same point); a curve is broken between lengths.
struct SpallAxis {
  std::vector<std::size_t> order;  // the runs, left to right
  std::vector<double> xpos;        // x of order[x]; a gap between lengths
  std::vector<std::size_t> spall;  // the first Study::spalls entry of order[x]'s run
  // order[x] is its length's only distinct spall: no line to draw, so it gets a point (the only
  // points drawn, which keeps the SVG small).
  std::vector<bool> single;

  bool new_length(const Study& s, std::size_t x) const {
    return x > 0 && s.runs[order[x]].first != s.runs[order[x - 1]].first;
  }
  bool any_single() const { return std::find(single.begin(), single.end(), true) != single.end(); }
};

std::size_t first_spall_of_run(const Study& s, std::size_t r) {
  for (std::size_t k = 0; k < s.spalls.size(); ++k)
    if (s.spalls[k].run == r) return k;
  return std::size_t{0};
}

SpallAxis spall_axis(const Study& s) {
  SpallAxis a;
  a.order.resize(s.runs.size());
  for (std::size_t r = 0; r < a.order.size(); ++r) a.order[r] = r;
  auto drop_of = [&](std::size_t r) {
    return effective_drop_m(s.gearbox, s.kind, s.runs[r].second, s.runs[r].first);
  };
  std::sort(a.order.begin(), a.order.end(), [&](std::size_t x, std::size_t y) {
    return s.runs[x].first != s.runs[y].first ? s.runs[x].first < s.runs[y].first : drop_of(x) < drop_of(y);
  });
  const std::size_t n = a.order.size();
  a.xpos.resize(n);
  for (std::size_t x = 0, group = 0; x < n; ++x) {
    if (a.new_length(s, x)) ++group;
    a.xpos[x] = static_cast<double>(x) + 0.7 * static_cast<double>(group);
  }
  a.spall.resize(n);
  a.single.resize(n);
  for (std::size_t x = 0; x < n; ++x) {
    a.spall[x] = first_spall_of_run(s, a.order[x]);
    a.single[x] = (x == 0 || a.new_length(s, x)) && (x + 1 == n || a.new_length(s, x + 1));
  }
  return a;
}

// detectability.dat: a block per (noise, encoder), noise outermost; a blank line between lengths.
void write_plot_data(const fs::path& dat, const Study& s, const std::vector<Cell>& cells,
                     const SpallAxis& a) {
  std::ofstream d(dat);
  d << "# torsion-detectability: one block per (noise, encoder), a blank line between lengths; columns: x, "
       "P_d (offline rule), its 95% lower bound, length_mm, drop_um, P_d (calibrated threshold), the only "
       "spall of its length (1/0)\n";
  for (std::size_t n = 0; n < s.noise.size(); ++n)
    for (std::size_t e = 0; e < s.encoders.size(); ++e) {
      const Cell& cell = cells[s.column(e, n)];
      d << "# noise " << s.noise[n] << " rad/s, " << encoder_label(s.encoders[e], true) << "\n";
      for (std::size_t x = 0; x < a.order.size(); ++x) {
        const std::size_t k = a.spall[x];
        const auto& p = cell.spalls[k];
        if (a.new_length(s, x)) d << "\n";  // break the curve
        d << a.xpos[x] << " " << fraction(p.detections, p.windows) << " " << lower95(p.detections, p.windows)
          << " " << s.spalls[k].length_m * 1e3 << " " << s.spalls[k].drop_m * 1e6 << " "
          << fraction(cell.cal_spalls[k].detections, p.windows) << " " << (a.single[x] ? 1 : 0) << "\n";
      }
      d << "\n\n";
    }
}

// Explicit x tic positions, labelled "length/drop" under the bottom row only.
struct XTics {
  std::string labelled, bare;  // whole "set xtics" commands
};

XTics x_tics(const Study& s, const SpallAxis& a) {
  XTics t{"set xtics rotate by -40 font 'sans,8' (", "set xtics ("};
  for (std::size_t x = 0; x < a.order.size(); ++x) {
    const auto& sp = s.spalls[a.spall[x]];
    t.labelled += (x ? ", \"" : "\"") + fmt("%g", sp.length_m * 1e3) + "/" + fmt("%.1f", sp.drop_m * 1e6) +
                  "\" " + fmt("%g", a.xpos[x]);
    t.bare += (x ? ", \"\" " : "\"\" ") + fmt("%g", a.xpos[x]);
  }
  t.labelled += ")\n";
  t.bare += ")\n";
  return t;
}

// Colour: R; dash: the counter clock (and jitter); each in order of first appearance.
class CurveStyles {
 public:
  explicit CurveStyles(const std::vector<EncoderCase>& encoders) {
    for (const auto& e : encoders) {
      if (std::find(lines_.begin(), lines_.end(), e.lines) == lines_.end()) lines_.push_back(e.lines);
      const auto ck = std::make_pair(e.counter_hz, e.jitter_s);
      if (std::find(clocks_.begin(), clocks_.end(), ck) == clocks_.end()) clocks_.push_back(ck);
    }
  }
  const char* colour(const EncoderCase& e) const {
    static const char* const colours[] = {"#1b9e77", "#d95f02", "#7570b3", "#e7298a",
                                          "#66a61e", "#e6ab02", "#a6761d", "#666666"};
    const auto i =
        static_cast<std::size_t>(std::find(lines_.begin(), lines_.end(), e.lines) - lines_.begin());
    return colours[i % 8];
  }
  int dash(const EncoderCase& e) const {
    static const int dashes[] = {2, 1, 4, 5, 3};
    const auto i = static_cast<std::size_t>(
        std::find(clocks_.begin(), clocks_.end(), std::make_pair(e.counter_hz, e.jitter_s)) -
        clocks_.begin());
    return dashes[i % 5];
  }

 private:
  std::vector<std::uint32_t> lines_;
  std::vector<std::pair<double, double>> clocks_;
};

// Everything write_panel() needs besides the panel's place.
struct Figure {
  const Options& opt;
  const Study& s;
  SpallAxis axis;
  XTics tics;
  CurveStyles styles;
  std::size_t rows;                // one per noise level
  double top, bottom, row_height;  // screen fractions
};

// Encoder e's curve in panel (n, rule), nudged sideways so equal curves stay visible; the single
// spalls as points.
void write_curve(std::ostream& g, const Figure& f, std::size_t n, std::size_t e, Rule rule) {
  const auto& ec = f.s.encoders[e];
  const std::size_t idx = n * f.s.encoders.size() + e;  // the data block (noise outermost)
  const double off = 0.007 * (static_cast<double>(e) - 0.5 * static_cast<double>(f.s.encoders.size() - 1));
  const int col = rule == Rule::offline ? 2 : 6;
  g << ", \\\n  'detectability.dat' index " << idx << " using 1:($" << col << fmt("%+.4f", off)
    << ") with lines lw 1.5 lc rgb '" << f.styles.colour(ec) << "' dt " << f.styles.dash(ec) << " title '"
    << encoder_label(ec, f.opt.several_jitters()) << "'";
  if (f.axis.any_single())
    g << ", \\\n  '' index " << idx << " using 1:($7 > 0 ? $" << col << fmt("%+.4f", off)
      << " : NaN) with points pt 7 ps 0.5 lc rgb '" << f.styles.colour(ec) << "' notitle";
}

// Row n (noise level n), left or right column by the rule; the key goes top right of the first row.
void write_panel(std::ostream& g, const Figure& f, std::size_t n, Rule rule) {
  const bool offline = rule == Rule::offline;
  const double x0 = offline ? 0.0 : 0.43, x1 = offline ? 0.43 : 0.86;
  const double noise = f.s.noise[n];
  g << "set lmargin at screen " << x0 + 0.045 << "; set rmargin at screen " << x1 - 0.01 << "\n";
  g << "set tmargin at screen " << f.top - f.row_height * static_cast<double>(n) - 0.03
    << "; set bmargin at screen " << f.top - f.row_height * static_cast<double>(n + 1) + 0.012 << "\n";
  g << (n + 1 == f.rows ? f.tics.labelled : f.tics.bare);
  g << "set title \"" << (offline ? "offline rule" : "calibrated threshold") << ", extra IAS noise " << noise
    << " rad/s" << (noise == 0 ? " (encoder only)" : "") << "\" offset 0,-0.6\n";
  g << (offline ? "set ylabel 'P(detect)' offset 1,0\nset format y '%g'\n"
                : "unset ylabel\nset format y ''\n");
  if (n == 0 && !offline)
    g << "set key at screen 0.995, screen " << f.top - 0.03 << " right top box font 'sans,9' spacing 1.1\n";
  else
    g << "unset key\n";
  g << "plot " << f.opt.pd_target << " with lines dt 3 lc rgb 'gray' notitle";
  for (std::size_t e = 0; e < f.s.encoders.size(); ++e) write_curve(g, f, n, e, rule);
  g << "\n";
}

// detectability.gp: a multiplot of rows x 2 panels, then an empty full-screen plot for the x label.
void write_plot_script(const fs::path& gp, const std::string& svg, const Figure& f) {
  std::ofstream g(gp);
  g << "# torsion-detectability figure: gnuplot detectability.gp (from this directory)\n";
  g << "set terminal svg size 1100," << 215 * f.rows + 120 << " font 'sans,10'\n";
  g << "set termoption noenhanced\n";
  g << "set output '" << fs::absolute(svg).string() << "'\n";
  g << "set yrange [-0.03:1.03]\nset xrange [-0.5:" << (f.axis.xpos.empty() ? 0.0 : f.axis.xpos.back()) + 0.5
    << "]\n";
  g << "set ytics 0.25\nset grid ytics\n";
  g << "set multiplot title \"" << model::to_string(f.s.kind) << " spall: P(detect), " << f.s.fault_windows
    << " windows per spall. Left: the chain's offline diagnosis; right: a threshold set on "
    << f.s.healthy_windows << " healthy windows\"\n";
  for (std::size_t n = 0; n < f.rows; ++n)
    for (Rule rule : kRules) write_panel(g, f, n, rule);
  g << "set label 1 'spall: length (mm) / relief the ball drops (um), grouped by length; curves offset by < "
       "0.03 to stay visible' at screen 0.43, screen 0.012 center font 'sans,9'\n";
  g << "set title ''\nunset key\nunset tics\nunset border\nunset grid\n";
  g << "set lmargin at screen 0; set rmargin at screen 1; set tmargin at screen 1; set bmargin at screen 0\n";
  g << "plot [0:1][0:1] NaN notitle\n";
  g << "unset multiplot\n";
}

bool have_gnuplot() {
  return std::system("command -v gnuplot >/dev/null 2>&1") == 0;
}

}  // namespace

void write_figure(const Options& opt, const Study& s, const std::vector<Cell>& cells) {
  fs::create_directories(opt.gnuplot_dir);
  const std::size_t rows = s.noise.size();
  const double height = 215.0 * static_cast<double>(rows) + 120.0;  // pixels, as the terminal's size
  const double top = 1.0 - 45.0 / height, bottom = 75.0 / height;
  SpallAxis axis = spall_axis(s);
  XTics tics = x_tics(s, axis);
  const Figure f{opt,
                 s,
                 std::move(axis),
                 std::move(tics),
                 CurveStyles(s.encoders),
                 rows,
                 top,
                 bottom,
                 (top - bottom) / static_cast<double>(rows)};
  const fs::path dat = fs::path(opt.gnuplot_dir) / "detectability.dat";
  write_plot_data(dat, s, cells, f.axis);
  const std::string svg =
      opt.svg_path.empty() ? (fs::path(opt.gnuplot_dir) / "detectability.svg").string() : opt.svg_path;
  const fs::path gp = fs::path(opt.gnuplot_dir) / "detectability.gp";
  write_plot_script(gp, svg, f);
  if (have_gnuplot()) {
    const std::string cmd = "cd '" + fs::absolute(opt.gnuplot_dir).string() + "' && gnuplot detectability.gp";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("gnuplot failed: " + cmd);
    shrink_svg(svg);
    if (!opt.quiet) std::fprintf(stderr, "figure: %s\n", svg.c_str());
  } else if (!opt.quiet) {
    std::fprintf(stderr, "gnuplot not found: wrote %s and %s only\n", dat.string().c_str(),
                 gp.string().c_str());
  }
}

}  // namespace torsion::detectability
