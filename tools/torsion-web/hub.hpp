// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the HTTP and WebSocket sessions share: the options, the advertised channels, the open
// WebSocket sessions, and where the history comes from. Everything runs on one io_context thread,
// so the hub needs no lock.

#include <cstdint>
#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "foxglove.hpp"
#include "history_feed.hpp"
#include "options.hpp"

namespace torsion::tools::web {

class WsSession;

struct Hub {
  const Options& options;
  std::string www_dir;
  std::vector<Channel> channels;
  std::uint32_t history_channel = 0;  // 0: no history channel
  std::function<std::vector<HistoryMessage>()> history;
  std::vector<std::weak_ptr<WsSession>> sessions;
  std::uint64_t dropped_messages = 0;  // not sent to a client whose queue was full
  std::set<std::string> refused_origins;  // logged once each, so --allow-origin can be set

  [[nodiscard]] bool has_channel(std::uint32_t id) const;
  // Sends a message of `channel` to every session subscribed to it.
  void publish(std::uint32_t channel, std::uint64_t timestamp_ns, const std::string& payload);
};

}  // namespace torsion::tools::web
