// SPDX-License-Identifier: Apache-2.0
// torsion-sub: subscribes to one torsion topic and prints every sample.
//
// stdout not a terminal (or --json): one JSON object per line, the sample's fields (as in
// docs/topics.md) plus "topic", "received_ns" (this host's CLOCK_REALTIME at reception) and
// "source_ns" (the writer's source timestamp). On a terminal: a live view redrawn in place.
//
// Exit status: 0 when --count samples arrived (or, without --count, on Ctrl-C, or on --timeout
// after at least one sample); 3 when --timeout expired before --count samples (or before any
// sample without --count); 2 on bad arguments or config; 1 on a DDS error.
// --stats prints, instead of the samples, one JSON summary at exit (see stats.hpp).

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "config/json_reader.hpp"
#include "daemon/dds/json_codec.hpp"
#include "live_view.hpp"
#include "stats.hpp"
#include "stdout_writer.hpp"

namespace {

namespace dds = torsion::daemon::dds;
using nlohmann::json;

constexpr int kExitTimeout = 3;
constexpr int kExitUsage = 2;
constexpr int kExitDds = 1;

std::atomic<bool> g_stop{false};
// The --stats summary is written after the stop (Ctrl-C is how a user ends a measurement), so
// only a second signal gives up on writing it.
std::atomic<bool> g_stop_again{false};
extern "C" void on_signal(int) {
  if (g_stop.exchange(true)) g_stop_again.store(true);
}

struct Options {
  std::string topic = "indicators";
  std::string channel;
  std::uint64_t count = 0;  // 0: unlimited
  double timeout_s = 0.0;   // 0: none
  bool json_lines = false;
  bool stats = false;       // measure instead of printing (one summary object at the end)
};

std::int64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const char* key_field(const std::string& topic) { return topic == "status" ? nullptr : "channel"; }

// Keeps only the requested channel's entries of a status sample; false if none remain.
bool filter_status(json& sample, const std::string& channel) {
  json kept = json::array();
  for (auto& c : sample["channels"]) {
    if (c.value("name", std::string()) == channel) kept.push_back(c);
  }
  sample["channels"] = std::move(kept);
  return !sample["channels"].empty();
}

template <class T>
int run(const dds::DdsConfig& config, const Options& opt) {
  dds::Domain domain(config);
  dds::Participant participant(domain);
  dds::Topic topic = dds::make_topic<T>(participant, config);
  dds::Entity subscriber = dds::make_subscriber(participant, config.partition);
  dds::Reader reader(subscriber.handle(), topic, dds::topic_qos(dds::TopicTraits<T>::kKind, config));
  dds::WaitSet waitset(participant);
  waitset.attach_data(reader);

  const bool live = !opt.json_lines && !opt.stats && isatty(STDOUT_FILENO) == 1;
  torsion::tools::sub::Stats stats;
  std::optional<torsion::tools::sub::LiveView> view;
  if (live) view.emplace(opt.topic, stdout);

  const auto start = std::chrono::steady_clock::now();
  const auto deadline = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                    std::chrono::duration<double>(opt.timeout_s));
  std::uint64_t printed = 0;
  const char* key = key_field(opt.topic);
  while (!g_stop.load()) {
    if (opt.count != 0 && printed >= opt.count) break;
    auto slice = std::chrono::nanoseconds(std::chrono::milliseconds(100));
    if (opt.timeout_s > 0.0) {
      const auto left = deadline - std::chrono::steady_clock::now();
      if (left <= std::chrono::steady_clock::duration::zero()) break;
      slice = std::min<std::chrono::nanoseconds>(slice, left);
    }
    waitset.wait(slice);
    const int rc = reader.take_each<T>([&](const T& s, const dds_sample_info_t& info) {
      if (opt.count != 0 && printed >= opt.count) return;  // the rest of a batch beyond --count
      json j = dds::to_json(s);
      if (!opt.channel.empty()) {
        if (key != nullptr && j.value(key, std::string()) != opt.channel) return;
        if (key == nullptr && !filter_status(j, opt.channel)) return;
      }
      j["topic"] = opt.topic;
      j["received_ns"] = realtime_ns();
      j["source_ns"] = info.source_timestamp;
      ++printed;
      if (opt.stats) {
        stats.add(j);
      } else if (view) {
        view->add(j);
      } else if (!torsion::tools::sub::write_all(STDOUT_FILENO, j.dump() + '\n', g_stop)) {
        g_stop.store(true);  // stopped by a signal while stdout was full, or the reader went away
      }
    });
    if (rc < 0) throw dds::DdsError("dds_take", rc);
  }
  if (view) view->draw();
  if (opt.stats) (void)torsion::tools::sub::write_all(STDOUT_FILENO, stats.summary().dump() + '\n', g_stop_again);
  const bool count_reached = opt.count != 0 && printed >= opt.count;
  if (count_reached || (opt.count == 0 && g_stop.load())) return 0;
  // Here the timeout expired (or a signal arrived before --count was reached).
  if (g_stop.load()) return 0;
  if (opt.count == 0 && printed > 0) return 0;
  std::cerr << "torsion-sub: timeout after " << opt.timeout_s << " s with " << printed
            << (opt.count != 0 ? " of " + std::to_string(opt.count) : std::string()) << " samples on "
            << dds::topic_name(dds::TopicTraits<T>::kKind) << "\n";
  return kExitTimeout;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"torsion-sub: print torsion DDS samples (JSON lines, or a live view on a terminal)"};
  Options opt;
  std::string config_path;
  std::optional<std::uint32_t> domain_id;
  std::optional<std::string> partition;
  std::optional<std::string> network;
  app.add_option("--topic", opt.topic, "Topic to subscribe to")
      ->check(CLI::IsMember({"indicators", "spectra", "status", "alarms"}))
      ->capture_default_str();
  app.add_option("--channel", opt.channel, "Only this channel (status: only its channel entries)");
  app.add_option("--count", opt.count, "Exit 0 after this many samples (0 = unlimited)");
  // NonNegativeNumber lets NaN through (every comparison with it is false), and NaN waits for ever.
  const CLI::Validator finite_non_negative(
      [](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        const bool ok = end != text.c_str() && *end == '\0' && std::isfinite(v) && v >= 0.0;
        return ok ? std::string() : "must be a finite number >= 0, got " + text;
      },
      "NUMBER >= 0");
  app.add_option("--timeout", opt.timeout_s, "Give up after this many seconds (exit 3)")->check(finite_non_negative);
  app.add_option("--config", config_path, "Take the dds section of this torsiond config file");
  app.add_option("--domain", domain_id, "DDS domain id (default: the config's, else 0)")
      ->check(CLI::Range(0, 230));
  app.add_option("--partition", partition, "DDS partition (default: the config's, else \"torsion\")");
  app.add_option("--network", network, "\"loopback\" or a Cyclone DDS XML profile");
  app.add_flag("--json", opt.json_lines, "JSON lines even when stdout is a terminal");
  app.add_flag("--stats", opt.stats,
               "Print no samples but one JSON summary at exit: latency from window end and from "
               "analysis to reception (p50/p99/max, ms), rate per instance");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : kExitUsage;
  }

  dds::DdsConfig config;
  try {
    torsion::config::Problems problems;
    json document;
    json section = json::object();
    if (!config_path.empty()) {
      document = torsion::config::load_document(config_path, problems);
      if (document.is_object() && document.contains("dds")) section = document["dds"];
    }
    // Command-line options override the file and go through the same validation.
    if (section.is_object()) {
      if (domain_id) section["domain_id"] = *domain_id;
      if (partition) section["partition"] = *partition;
      if (network) section["network"] = *network;
    }
    torsion::config::ObjectReader r(section, "/dds", problems);
    dds::parse_dds_config(r, config);
    problems.throw_if_any(config_path.empty() ? "torsion-sub" : config_path);
  } catch (const torsion::config::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return kExitUsage;
  }

  // SIGPIPE too: `torsion-sub | head` ends quietly.
  torsion::tools::sub::install_stop_handlers(on_signal);
  try {
    if (opt.topic == "indicators") return run<dds::FaultIndicators>(config, opt);
    if (opt.topic == "spectra") return run<dds::OrderSpectrum>(config, opt);
    if (opt.topic == "status") return run<dds::Status>(config, opt);
    return run<dds::Alarm>(config, opt);
  } catch (const std::exception& e) {
    std::cerr << "torsion-sub: " << e.what() << "\n";
    return kExitDds;
  }
}
