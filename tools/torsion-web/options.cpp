// SPDX-License-Identifier: Apache-2.0
#include "options.hpp"

#include <cmath>
#include <optional>
#include <iostream>
#include <stdexcept>

#include <boost/asio/ip/address.hpp>
#include <CLI/CLI.hpp>

#include "config/json_reader.hpp"

namespace torsion::tools::web {
namespace {

constexpr int kExitUsage = 2;
constexpr std::size_t kMinTokenLength = 16;

struct DdsOverrides {
  std::string config_path;
  std::optional<std::uint32_t> domain_id;
  std::optional<std::string> partition, network;
};

// As torsion-sub: the dds section of a torsiond config, the options on top, one validation.
bool load_dds(const DdsOverrides& o, daemon::dds::DdsConfig& out, std::ostream& err) {
  using nlohmann::json;
  try {
    torsion::config::Problems problems;
    json section = json::object();
    if (!o.config_path.empty()) {
      const json document = torsion::config::load_document(o.config_path, problems);
      if (document.is_object() && document.contains("dds")) section = document["dds"];
    }
    if (section.is_object()) {
      if (o.domain_id) section["domain_id"] = *o.domain_id;
      if (o.partition) section["partition"] = *o.partition;
      if (o.network) section["network"] = *o.network;
    }
    torsion::config::ObjectReader r(section, "/dds", problems);
    daemon::dds::parse_dds_config(r, out);
    problems.throw_if_any(o.config_path.empty() ? "torsion-web" : o.config_path);
    return true;
  } catch (const torsion::config::ConfigError& e) {
    err << e.what() << "\n";
    return false;
  }
}

// The checks CLI11 cannot express: address form, the token rule, the history window.
bool check_semantics(const Options& o, std::ostream& err) {
  bool ok = true;
  bool loopback = true;
  try {
    loopback = is_loopback_address(o.bind);
  } catch (const std::invalid_argument&) {
    err << "torsion-web: --bind: not an IP address: '" << o.bind << "'\n";
    ok = false;
  }
  if (!o.token.empty()) {
    if (const auto why = check_token(o.token); !why.empty()) {
      err << "torsion-web: --token: " << why << "\n";
      ok = false;
    }
  } else if (!loopback) {
    err << "torsion-web: --bind " << o.bind << " is not a loopback address: --token is required "
        << "(and a TLS reverse proxy in front, docs/dashboard.md)\n";
    ok = false;
  }
  if (!std::isfinite(o.history_hours) || o.history_hours <= 0.0) {
    err << "torsion-web: --history-hours: must be a finite number > 0, got " << o.history_hours << "\n";
    ok = false;
  }
  return ok;
}

}  // namespace

bool is_loopback_address(const std::string& address) {
  boost::system::error_code ec;
  const auto a = boost::asio::ip::make_address(address, ec);
  if (ec) throw std::invalid_argument("not an IP address: " + address);
  return a.is_loopback();
}

std::string check_token(const std::string& token) {
  if (token.size() < kMinTokenLength)
    return "must be at least " + std::to_string(kMinTokenLength) + " characters, got " + std::to_string(token.size());
  for (const char c : token) {
    const bool unreserved = (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
                            c == '.' || c == '_' || c == '~' || c == '-';
    if (!unreserved) return std::string("may hold only A-Z a-z 0-9 . _ ~ -, found '") + c + "'";
  }
  return {};
}

int parse_options(int argc, const char* const* argv, Options& out, std::ostream& err) {
  CLI::App app{"torsion-web: torsiond's topics as a web dashboard and a Foxglove WebSocket (v1) bridge"};
  DdsOverrides dds;
  app.add_option("--bind", out.bind, "Address to listen on (anything but loopback needs --token)")->capture_default_str();
  app.add_option("--port", out.port, "TCP port of the page and the WebSocket (0: any free port, printed at start)")->check(CLI::Range(0, 65535))->capture_default_str();
  app.add_option("--token", out.token, "Secret clients present (?token=, Authorization: Bearer, or the page's cookie)");
  app.add_option("--allow-origin", out.allow_origins, "A browser origin allowed besides this server's own (repeatable)");
  app.add_option("--history", out.history_path, "torsiond's history.sqlite: pre-fills the trends (channel torsion/history/v1)");
  app.add_option("--history-hours", out.history_hours, "How many hours back the history reaches")->capture_default_str();
  app.add_option("--www", out.www_dir, "Folder of the page's files (default: the built or installed copy)");
  app.add_option("--config", dds.config_path, "Take the dds section of this torsiond config file");
  app.add_option("--domain", dds.domain_id, "DDS domain id (default: the config's, else 0)")->check(CLI::Range(0, 230));
  app.add_option("--partition", dds.partition, "DDS partition (default: the config's, else \"torsion\")");
  app.add_option("--network", dds.network, "\"loopback\" or a Cyclone DDS XML profile");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e, std::cout, err);
    return rc == 0 ? 0 : kExitUsage;
  }
  if (!check_semantics(out, err)) return kExitUsage;
  if (!load_dds(dds, out.dds, err)) return kExitUsage;
  return -1;
}

}  // namespace torsion::tools::web
