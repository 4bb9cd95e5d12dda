// SPDX-License-Identifier: Apache-2.0
// torsion-trend: reads torsiond's trend history (<state_dir>/history.sqlite, docs/history.md).
//
//   torsion-trend [--config FILE | --state-dir DIR] [--channel NAME] [--since T] [--until T]
//                 [--json | --csv] [--events] [--plot DIR]
//
// Rows oldest first: each window at full resolution, and each aged hour (min, mean, max). NDJSON
// on stdout unless --csv; --events lists the events (starts, health changes) instead; --plot
// draws SVG trends with the events marked. Read-only: it never blocks the daemon.
// Exit status: 0 done (also when no row is in range), 2 bad arguments or config, no or not a
// history database, unknown channel, bad time; 1 a read error or figures that could not be drawn.

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "daemon/app/daemon_config.hpp"
#include "daemon/history/history_reader.hpp"
#include "daemon/history/schema.hpp"
#include "output.hpp"
#include "time_arg.hpp"
#include "trend_plot.hpp"

namespace {

namespace history = torsion::daemon::history;
namespace trend = torsion::tools::trend;

constexpr int kExitUsage = 2;
constexpr int kExitFailure = 1;
constexpr const char* kDefaultStateDir = "/var/lib/torsion";  // the unit's StateDirectory=torsion

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Options {
  std::string config_path, state_dir, channel, since, until, plot_dir;
  bool json = false, csv = false, events = false;
};

// As torsiond resolves it: the config's state_dir, else $STATE_DIRECTORY (load_daemon_config
// does both); without a config, $STATE_DIRECTORY; else the unit's default.
std::string resolve_state_dir(const Options& o) {
  if (!o.state_dir.empty()) return o.state_dir;
  std::string dir;
  if (!o.config_path.empty()) {
    dir = torsion::daemon::app::load_daemon_config(o.config_path).state_dir;
  } else if (const char* env = std::getenv("STATE_DIRECTORY"); env != nullptr) {
    dir = std::string(env).substr(0, std::string_view(env).find(':'));
  }
  return dir.empty() ? kDefaultStateDir : dir;
}

history::TrendQuery make_query(const Options& o, history::HistoryReader& reader, const std::string& path) {
  history::TrendQuery q;
  const std::int64_t now = trend::realtime_now_ns();
  try {
    if (!o.since.empty()) q.since_ns = trend::parse_time(o.since, now);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--since: ") + e.what());
  }
  try {
    if (!o.until.empty()) q.until_ns = trend::parse_time(o.until, now);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--until: ") + e.what());
  }
  if (q.until_ns <= q.since_ns) throw UsageError("--until must be later than --since");
  if (!o.channel.empty()) {
    const auto names = reader.channels();
    if (std::find(names.begin(), names.end(), o.channel) == names.end()) {
      std::string known;
      for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
      throw UsageError("no channel \"" + o.channel + "\" in " + path + " (channels: " +
                       (known.empty() ? std::string("none") : known) + ")");
    }
    q.channel = o.channel;
  }
  return q;
}

int run(const Options& o) {
  const std::string path = history::history_path(resolve_state_dir(o));
  std::optional<history::HistoryReader> opened;
  try {
    opened.emplace(path);  // missing, not a history, newer schema: bad input; later read errors are not
  } catch (const history::HistoryError& e) {
    throw UsageError(e.what());
  }
  history::HistoryReader& reader = *opened;
  const history::TrendQuery q = make_query(o, reader, path);
  const trend::Format format = o.csv ? trend::Format::csv : trend::Format::json;
  const bool print = o.json || o.csv || o.plot_dir.empty();
  const auto events = reader.events(q);
  if (o.events) {
    if (print) trend::write_events(stdout, format, events);
  }
  std::optional<trend::TrendPlot> plot;
  if (!o.plot_dir.empty()) plot.emplace();
  if (!o.events || plot) {
    trend::RowWriter writer(stdout, format, history::trend_fields());
    const bool rows_out = print && !o.events;
    if (rows_out) writer.header();
    reader.rows(q, [&](std::span<const history::FieldValue> v) {
      if (rows_out) writer.row(v);
      if (plot) plot->add(v);
    });
  }
  std::fflush(stdout);
  if (!plot) return 0;
  const auto result = plot->write(o.plot_dir, events);
  std::cerr << "torsion-trend: " << result.message << '\n';
  return result.ok ? 0 : kExitFailure;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torsion-trend: torsiond's trend history (windows, hourly aggregates, events) as JSON lines, CSV or SVG"};
  Options o;
  auto* config = app.add_option("--config", o.config_path, "torsiond's config file: its state_dir holds the history");
  app.add_option("--state-dir", o.state_dir, "The daemon's state directory (holds history.sqlite)")->excludes(config);
  app.add_option("--channel", o.channel, "Only this channel");
  app.add_option("--since", o.since, "From this time: ISO-8601 (UTC unless a zone is given) or relative (-2h, -7d)");
  app.add_option("--until", o.until, "Before this time (same forms)");
  auto* json = app.add_flag("--json", o.json, "One JSON object per row (the default)");
  app.add_flag("--csv", o.csv, "CSV with a header row")->excludes(json);
  app.add_flag("--events", o.events, "List the events (starts, health changes with their reason) instead of rows");
  app.add_option("--plot", o.plot_dir, "Write SVG trends of scores, kurtosis and speed, events marked, into DIR");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }
  try {
    return run(o);
  } catch (const torsion::config::ConfigError& e) {
    std::cerr << "torsion-trend: " << e.what() << '\n';
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "torsion-trend: " << e.what() << '\n';
    return kExitUsage;
  } catch (const std::exception& e) {
    std::cerr << "torsion-trend: " << e.what() << '\n';
    return kExitFailure;
  }
}
