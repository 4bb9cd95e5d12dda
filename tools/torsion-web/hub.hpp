// SPDX-License-Identifier: Apache-2.0
#pragma once
// What the HTTP and WebSocket sessions share: the options, the advertised channels, the open
// WebSocket sessions, and where the history comes from. Everything runs on one io_context thread,
// so the hub needs no lock.

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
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
  Hub(const Options& o, std::string www, std::vector<Channel> advertised)
      : options(o), www_dir(std::move(www)), channels(std::move(advertised)) {}

  const Options& options;
  std::string www_dir;
  std::vector<Channel> channels;
  std::uint32_t history_channel = 0;  // 0: no history channel
  std::function<std::vector<HistoryMessage>()> history;
  std::vector<std::weak_ptr<WsSession>> sessions;
  std::uint64_t dropped_messages = 0;  // not sent to a client whose queue was full
  std::set<std::string> refused_origins;  // logged once each, so --allow-origin can be set

  struct Latched {
    std::uint64_t sequence = 0;  // arrival order across instances
    std::uint64_t timestamp_ns = 0;
    std::string payload;
  };
  // channel id -> instance key -> its newest messages (at most the channel's `latched`).
  std::map<std::uint32_t, std::map<std::string, std::deque<Latched>>> latched;
  std::uint64_t sequence = 0;

  [[nodiscard]] const Channel* channel(std::uint32_t id) const;
  [[nodiscard]] bool has_channel(std::uint32_t id) const { return channel(id) != nullptr; }
  // Sends a message of `channel` to every session subscribed to it, and keeps it for later
  // subscribers under its instance `key` (the DDS key: channel name, node, channel and kind).
  void publish(std::uint32_t channel, const std::string& key, std::uint64_t timestamp_ns, const std::string& payload);
  // The kept messages of a channel, oldest first: what a new subscriber receives first.
  [[nodiscard]] std::vector<const Latched*> latched_messages(std::uint32_t channel) const;
};

}  // namespace torsion::tools::web
