// SPDX-License-Identifier: Apache-2.0
#pragma once
// torsion-web's command line. parse_options() reports every bad argument by name on `err` and
// returns the exit status to leave with (2), or -1 to go on; --help returns 0.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "daemon/dds/dds_config.hpp"

namespace torsion::tools::web {

struct Options {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 8765;
  std::string token;                       // required on any address but loopback
  std::vector<std::string> allow_origins;  // browser origins besides the server's own
  std::string history_path;                // torsiond's history.sqlite; "" = no history channel
  double history_hours = 24.0;             // how far back the history channel reaches
  std::string www_dir;                     // "" = beside the executable, else the installed copy
  daemon::dds::DdsConfig dds;
};

// argv as main() has it (argv[0] is the program).
[[nodiscard]] int parse_options(int argc, const char* const* argv, Options& out, std::ostream& err);

// true for 127.0.0.0/8 and ::1. Throws std::invalid_argument when `address` is not an IP address.
[[nodiscard]] bool is_loopback_address(const std::string& address);
// "" when the token is acceptable, else why not (at least 16 characters of A-Z a-z 0-9 . _ ~ -:
// unreserved in URLs, so `?token=` needs no escaping).
[[nodiscard]] std::string check_token(const std::string& token);

}  // namespace torsion::tools::web
