// SPDX-License-Identifier: Apache-2.0
#include "socketcan/socketcan_options.hpp"

#include <net/if.h>

#include <algorithm>
#include <cmath>

namespace torsion::plugins::socketcan {

void parse_socketcan_options(config::ObjectReader& r, SocketCanSourceOptions& out) {
  using config::Range;
  auto& s = out.socket;
  r.required("interface", s.interface);
  if (r.has("interface") && (s.interface.empty() || s.interface.size() >= IFNAMSIZ)) {
    r.report("interface", "expected an interface name of 1.." + std::to_string(IFNAMSIZ - 1) +
                              " characters, got '" + s.interface + "'");
  }
  r.optional("fd", s.fd);
  r.optional("error_frames", s.error_frames);
  std::int64_t rcvbuf = 4 * 1024 * 1024;
  r.optional("receive_buffer_bytes", rcvbuf, Range::closed(0, 64.0 * 1024 * 1024));
  s.receive_buffer_bytes = static_cast<int>(rcvbuf);
  {
    auto reopen = r.object("reopen");
    double initial_s = static_cast<double>(s.reopen_initial.count()) / 1000.0;
    double max_s = static_cast<double>(s.reopen_max.count()) / 1000.0;
    reopen.optional("initial_s", initial_s, Range::closed(0.001, 60.0));
    reopen.optional("max_s", max_s, Range::closed(0.001, 600.0));
    if (initial_s > max_s) reopen.report("initial_s", "must not exceed max_s (" + std::to_string(max_s) + ")");
    reopen.finish();
    s.reopen_initial = std::chrono::milliseconds(static_cast<std::int64_t>(std::lround(initial_s * 1000.0)));
    s.reopen_max = std::chrono::milliseconds(static_cast<std::int64_t>(std::lround(max_s * 1000.0)));
  }
  {
    auto can = r.object("can", true);
    if (can.valid() && r.has("can")) io::parse_can_mapping(can, out.mapping);
  }
  std::size_t mapped_count = 0;
  for (const auto& m : out.mapping.channels) mapped_count = std::max<std::size_t>(mapped_count, m.channel + 1U);

  out.channels.clear();
  if (const auto* list = r.array("channels")) {
    for (std::size_t i = 0; i < list->size(); ++i) {
      config::ObjectReader c((*list)[i], r.pointer_of("channels") + "/" + std::to_string(i), r.problems());
      SocketCanChannel ch;
      ch.name = "ch" + std::to_string(i);
      c.optional("name", ch.name);
      if (ch.name.empty()) c.report("name", "must not be empty");
      c.optional("nominal_rate_hz", ch.nominal_rate_hz, Range::non_negative());
      c.optional("lines_per_rev", ch.lines_per_rev, Range::at_least(1));
      c.optional("counter_clock_hz", ch.counter_clock_hz, Range::positive());
      c.finish();
      out.channels.push_back(ch);
    }
    if (out.channels.size() < mapped_count) {
      r.report("channels", "lists " + std::to_string(out.channels.size()) + " channels but /can/channels maps channel " +
                               std::to_string(mapped_count - 1));
    }
  } else {
    for (std::size_t i = 0; i < mapped_count; ++i) out.channels.push_back({"ch" + std::to_string(i), 0.0, 5000, 80e6});
  }
  for (std::size_t i = 0; i < out.channels.size(); ++i) {
    const auto n = std::count_if(out.mapping.channels.begin(), out.mapping.channels.end(),
                                 [&](const io::CanChannelMap& m) { return m.channel == i; });
    if (n == 0 && !out.mapping.channels.empty()) {
      r.report("channels", "channel " + std::to_string(i) + " ('" + out.channels[i].name +
                               "') is not mapped by any CAN id in /can/channels");
    }
  }
  for (std::size_t i = 0; i < out.mapping.channels.size(); ++i) {
    if (out.mapping.channels[i].fd && !s.fd) {
      r.report("fd", "is false, but /can/channels/" + std::to_string(i) +
                         " says its frames are CAN FD: they would never be received");
    }
  }
  s.ids.clear();
  for (const auto& m : out.mapping.channels) s.ids.push_back({m.can_id, m.extended});
  r.finish();
}

}  // namespace torsion::plugins::socketcan
