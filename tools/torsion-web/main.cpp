// SPDX-License-Identifier: Apache-2.0
// torsion-web: a DDS subscriber of torsiond's four topics that serves a dashboard page and is a
// Foxglove WebSocket (v1) bridge, both on one port (default 127.0.0.1:8765; docs/dashboard.md).
//
// The page (www/, built from tools/torsion-web/web with the uPlot files from npm) is itself a
// Foxglove client of the same WebSocket, so Foxglove Studio (ws://host:8765) and the page see the
// same channels: torsion/{indicators,spectra,status,alarms}/v1 as JSON (the objects torsion-sub
// prints) and, with --history, torsion/history/v1 (the trend rows of the last hours).
//
// Exit status: 0 on SIGINT/SIGTERM; 2 on bad arguments or config; 1 when the port cannot be
// bound, the page's folder is missing, or DDS fails.

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>

#include <boost/asio/signal_set.hpp>
#include <boost/asio/steady_timer.hpp>

#include "bridge.hpp"
#include "http_session.hpp"
#include "schemas.hpp"

namespace {

namespace web = torsion::tools::web;
namespace dds = torsion::daemon::dds;
namespace fs = std::filesystem;

constexpr int kExitFailure = 1;
constexpr std::size_t kMaxHistoryRows = 5000;  // ~2 h of 1.5 s windows: enough to fill a trend
constexpr auto kPollPeriod = std::chrono::milliseconds(20);

// Beside the executable in the build tree, else where `cmake --install` put it.
std::string default_www_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec && fs::is_regular_file(exe.parent_path() / "www" / "index.html", ec)) return (exe.parent_path() / "www").string();
  return TORSION_WEB_INSTALLED_WWW;
}

// Each topic keeps for new subscribers what its DDS writers keep for late readers (topics.hpp):
// the last indicator_depth windows and alarm_depth alarms per channel, the newest spectrum per
// channel and kind, the newest status per node.
std::vector<web::Channel> make_channels(const web::Options& opt) {
  const std::size_t depth[] = {static_cast<std::size_t>(opt.dds.indicator_depth), 1, 1,
                               static_cast<std::size_t>(opt.dds.alarm_depth)};
  std::vector<web::Channel> out;
  std::uint32_t id = 1;
  for (const auto kind : {dds::TopicKind::kIndicators, dds::TopicKind::kSpectra, dds::TopicKind::kStatus,
                          dds::TopicKind::kAlarms}) {
    out.push_back({id, std::string(dds::topic_name(kind)), web::schema_name(kind), web::topic_schema(kind), depth[id - 1]});
    ++id;
  }
  if (!opt.history_path.empty())
    out.push_back({id, web::kHistoryTopic, "torsion.history.TrendRow", web::history_schema(), 0});
  return out;
}

std::uint32_t channel_of(dds::TopicKind kind) { return static_cast<std::uint32_t>(kind) + 1; }

// Polls DDS on the server's thread every kPollPeriod and publishes what arrived.
void poll_loop(boost::asio::io_context& io, boost::asio::steady_timer& timer, web::DdsBridge& bridge, web::Hub& hub,
               bool& failed) {
  timer.expires_after(kPollPeriod);
  timer.async_wait([&](boost::system::error_code ec) {
    if (ec) return;
    try {
      bridge.poll([&](dds::TopicKind kind, const std::string& key, std::int64_t source_ns, std::string json) {
        hub.publish(channel_of(kind), key, static_cast<std::uint64_t>(source_ns), json);
      });
    } catch (const std::exception& e) {
      std::cerr << "torsion-web: " << e.what() << "\n";
      failed = true;
      io.stop();
      return;
    }
    poll_loop(io, timer, bridge, hub, failed);
  });
}

int serve(const web::Options& opt, const std::string& www) {
  web::Hub hub(opt, www, make_channels(opt));
  if (!opt.history_path.empty()) {
    hub.history_channel = hub.channels.back().id;
    hub.history = [&opt] { return web::read_history(opt.history_path, opt.history_hours, kMaxHistoryRows); };
  }
  web::DdsBridge bridge(opt.dds);
  boost::asio::io_context io{1};
  const boost::asio::ip::tcp::endpoint endpoint(boost::asio::ip::make_address(opt.bind), opt.port);
  std::shared_ptr<web::Listener> listener;
  try {
    listener = std::make_shared<web::Listener>(io, endpoint, hub);
  } catch (const boost::system::system_error& e) {
    std::cerr << "torsion-web: cannot listen on " << opt.bind << ":" << opt.port << ": " << e.code().message() << "\n";
    return kExitFailure;
  }
  listener->run();
  const auto at = listener->local_endpoint();
  std::cerr << "torsion-web: serving http://" << at.address().to_string() << ":" << at.port()
            << "/ (Foxglove: ws://" << at.address().to_string() << ":" << at.port() << "), page from " << www
            << ", DDS domain " << opt.dds.domain_id << " partition \"" << opt.dds.partition << "\"" << std::endl;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](boost::system::error_code, int) { io.stop(); });
  boost::asio::steady_timer timer(io);
  bool failed = false;
  poll_loop(io, timer, bridge, hub, failed);
  io.run();
  return failed ? kExitFailure : 0;
}

}  // namespace

int main(int argc, char** argv) {
  web::Options opt;
  if (const int rc = web::parse_options(argc, argv, opt, std::cerr); rc >= 0) return rc;
  const std::string www = opt.www_dir.empty() ? default_www_dir() : opt.www_dir;
  std::error_code ec;
  if (!fs::is_regular_file(fs::path(www) / "index.html", ec)) {
    std::cerr << "torsion-web: " << (opt.www_dir.empty() ? "the page's folder " : "--www: ") << www
              << " has no index.html\n";
    return opt.www_dir.empty() ? kExitFailure : 2;
  }
  std::signal(SIGPIPE, SIG_IGN);  // a client that vanishes mid-write is an error code, not a death
  try {
    return serve(opt, www);
  } catch (const std::exception& e) {
    std::cerr << "torsion-web: " << e.what() << "\n";
    return kExitFailure;
  }
}
