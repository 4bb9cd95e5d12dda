// SPDX-License-Identifier: Apache-2.0
#include "trend_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "gnuplot.hpp"

namespace torsion::tools::trend {
namespace {

using daemon::history::FieldValue;
namespace fs = std::filesystem;

constexpr const char* kSeriesFields[] = {"inner_race_score_db", "outer_race_score_db", "ball_score_db", "kurtosis_raw",
                                         "kurtosis_lp",         "kurtosis_med",        "mean_speed_rad_s"};

std::size_t field(const std::string& name) {
  const auto& f = daemon::history::trend_fields();
  const auto it = std::find(f.begin(), f.end(), name);
  if (it == f.end()) throw std::logic_error("trend field " + name + " missing");
  return static_cast<std::size_t>(it - f.begin());
}

double number(const FieldValue& v) {
  if (v.kind == FieldValue::Kind::real) return v.real;
  if (v.kind == FieldValue::Kind::integer) return static_cast<double>(v.integer);
  return std::nan("");
}

// One vertical line and label per event, in the plot's time axis (seconds since the epoch).
std::string event_marks(const std::vector<daemon::history::TrendEvent>& events, const std::string& channel) {
  std::string s;
  for (const auto& e : events) {
    if (e.channel != channel) continue;
    const bool start = e.kind == "start";
    const char* colour = start ? "#999999" : e.state == "healthy" ? "#2ca02c" : "#d62728";
    const std::string t = std::to_string(static_cast<double>(e.t_ns) * 1e-9);
    const std::string label = start ? "start" : e.state;
    s += "set arrow from " + t + ", graph 0 to " + t + ", graph 1 nohead dt 2 lw 1.5 lc rgb '" + colour + "'\n";
    s += "set label '" + label + "' at " + t + ", graph 0.97 rotate by 90 right offset -0.8,0 font ',9' tc rgb '" +
         colour + "'\n";
  }
  return s;
}

// Time ticks that suit the span: seconds for minutes, hours for a day or two, dates beyond.
std::string time_format(const std::vector<double>& t_s) {
  const double span = t_s.empty() ? 0.0 : t_s.back() - t_s.front();
  const char* format = span < 900 ? "%H:%M:%S" : span < 2 * 86400 ? "%H:%M" : "%m-%d\\n%H:%M";
  return std::string("set format x \"") + format + "\"\n";
}

std::string figure(const fs::path& svg, const fs::path& data, const std::string& title, const std::string& ylabel,
                   const std::vector<std::pair<int, std::string>>& lines) {
  static const char* kColours[] = {"#d62728", "#1f77b4", "#2ca02c"};
  std::string s = "set output " + tools::gnuplot::quote_path(svg) + "\n";
  s += "set title '" + title + "'\nset ylabel '" + ylabel + "'\nplot ";
  for (std::size_t i = 0; i < lines.size(); ++i) {
    s += (i == 0 ? "" : ", ") + tools::gnuplot::quote_path(data) + " using 1:" + std::to_string(lines[i].first) +
         " with lines lw 1.2 lc rgb '" + kColours[i % 3] + "' title '" + lines[i].second + "'";
  }
  return s + "\n";
}

// More rows than a figure can show (a week of windows is 400,000): the time axis is cut into
// kMaxPoints equal spans and the rows in one span merged into a point: their maximum for scores
// and kurtosis (a peak stays visible), their mean for the speed and the time. Aged hours, sparser
// than a span, stay as they are.
constexpr std::size_t kMaxPoints = 3000;

template <std::size_t N>
void merge_into(std::array<double, N>& point, const std::array<double, N>& row, std::size_t& speeds) {
  for (std::size_t i = 0; i + 1 < N; ++i)
    if (std::isfinite(row[i])) point[i] = std::isfinite(point[i]) ? std::max(point[i], row[i]) : row[i];
  if (std::isfinite(row[N - 1])) {
    point[N - 1] = (speeds == 0 ? 0.0 : point[N - 1]) + row[N - 1];
    ++speeds;
  }
}

template <std::size_t N>
void decimate(std::vector<double>& t_s, std::vector<std::array<double, N>>& values) {
  if (t_s.size() <= kMaxPoints) return;
  const double span = (t_s.back() - t_s.front()) / static_cast<double>(kMaxPoints);
  std::size_t out = 0;
  for (std::size_t first = 0; first < t_s.size(); ++out) {
    const double end = t_s.front() + span * (std::floor((t_s[first] - t_s.front()) / span) + 1.0);
    std::array<double, N> point;
    point.fill(std::nan(""));
    double t = 0;
    std::size_t rows = 0, speeds = 0;
    for (; first < t_s.size() && (t_s[first] < end || rows == 0); ++first, ++rows) {
      t += t_s[first];
      merge_into(point, values[first], speeds);
    }
    if (speeds > 0) point[N - 1] /= static_cast<double>(speeds);
    t_s[out] = t / static_cast<double>(rows);
    values[out] = point;
  }
  t_s.resize(out);
  values.resize(out);
}

}  // namespace

TrendPlot::TrendPlot() {
  for (std::size_t i = 0; i < kSeries; ++i) field_index_[i] = field(kSeriesFields[i]);
  for (std::size_t i = 0; i + 1 < kSeries; ++i) max_index_[i] = field(std::string(kSeriesFields[i]) + "_max");
  channel_index_ = field("channel");
  time_index_ = field("t_ns");
}

void TrendPlot::add(std::span<const FieldValue> values) {
  Channel& c = channels_[std::string(values[channel_index_].text)];
  c.t_s.push_back(static_cast<double>(values[time_index_].integer) * 1e-9);
  std::array<double, kSeries> row{};
  for (std::size_t i = 0; i < kSeries; ++i) row[i] = number(values[field_index_[i]]);
  for (std::size_t i = 0; i + 1 < kSeries; ++i)  // an aged hour: its maximum, as merged points show
    if (values[max_index_[i]].kind != FieldValue::Kind::null) row[i] = number(values[max_index_[i]]);
  c.values.push_back(row);
}

TrendPlot::Result TrendPlot::write(const std::string& dir_s, const std::vector<daemon::history::TrendEvent>& events) const {
  const fs::path dir(dir_s);
  tools::gnuplot::make_plot_dir(dir);
  if (channels_.empty()) return {false, "no rows in the selected range: nothing to plot"};
  std::string script = "set terminal svg size 1100,500 dynamic noenhanced background rgb 'white'\n";
  script += "set xdata time\nset timefmt '%s'\nset xlabel 'time (UTC)'\n";
  script += "set key outside right top\nset grid\nset datafile missing 'NaN'\n";
  std::string written;
  for (auto [name, c] : channels_) {  // a copy: decimated for the figure
    decimate(c.t_s, c.values);
    const fs::path data = dir / (name + ".dat");
    std::ofstream o(data);
    char cell[32];
    for (std::size_t k = 0; k < c.t_s.size(); ++k) {
      std::snprintf(cell, sizeof cell, "%.3f", c.t_s[k]);
      o << cell;
      for (const double v : c.values[k]) {
        std::snprintf(cell, sizeof cell, "%.6g", v);
        o << ' ' << (std::isfinite(v) ? cell : "NaN");
      }
      o << '\n';
    }
    if (!o) throw std::runtime_error("cannot write " + data.string());
    script += "unset arrow\nunset label\n" + time_format(c.t_s) + event_marks(events, name);
    script += figure(dir / (name + "-scores.svg"), data, "Fault scores, channel " + name, "score (dB)",
                     {{2, "inner race"}, {3, "outer race"}, {4, "ball"}});
    script += figure(dir / (name + "-kurtosis.svg"), data, "Kurtosis, channel " + name, "kurtosis",
                     {{5, "raw"}, {6, "after LP"}, {7, "after MED"}});
    script += figure(dir / (name + "-speed.svg"), data, "Mean speed, channel " + name, "speed (rad/s)", {{8, "IAS"}});
    written += (written.empty() ? "" : ", ") + name + "-{scores,kurtosis,speed}.svg";
  }
  tools::gnuplot::write_or_throw(dir / "trend.gp", script);
  const auto rendered = tools::gnuplot::render(dir, dir / "trend.gp");
  if (!rendered.ok) return {false, rendered.message};
  return {true, "wrote " + written + " in " + dir.string()};
}

}  // namespace torsion::tools::trend
