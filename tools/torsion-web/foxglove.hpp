// SPDX-License-Identifier: Apache-2.0
#pragma once
// The Foxglove WebSocket protocol v1 (subprotocol "foxglove.websocket.v1"), the part a bridge
// that only publishes needs: serverInfo and advertise (JSON text), subscribe and unsubscribe from
// clients, and Message Data (binary opcode 0x01). No I/O here, so every frame is unit-tested.
//
// Message Data layout (little-endian): opcode u8 = 0x01 | subscription id u32 | receive
// timestamp u64 (ns since the epoch) | payload (here: the sample's JSON, UTF-8).

#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace torsion::tools::web {

inline constexpr std::string_view kSubprotocol = "foxglove.websocket.v1";
inline constexpr std::uint8_t kOpMessageData = 0x01;
inline constexpr std::size_t kMessageHeaderBytes = 1 + 4 + 8;

// One advertised channel: a topic with the JSON Schema of its JSON messages.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string schema_name;
  nlohmann::json schema;
  // Messages kept per instance (DDS key) and sent to each new subscriber, as the topic's
  // transient-local writers do for a late DDS reader; 0 keeps none. Not advertised.
  std::size_t latched = 0;
};

[[nodiscard]] nlohmann::json server_info(std::string_view name, std::string_view session_id);
// encoding "json", schemaEncoding "jsonschema", schema as a string (the spec's form).
[[nodiscard]] nlohmann::json advertise(const std::vector<Channel>& channels);
// A "status" message (level 0 info, 1 warning, 2 error), e.g. to refuse a bad subscription.
[[nodiscard]] nlohmann::json status_message(int level, std::string_view message);
[[nodiscard]] std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns,
                                       std::string_view payload);

// A client's text message, parsed. Anything that is not a well-formed subscribe or unsubscribe
// becomes kind::invalid with `error` saying why (the session answers with a status message).
struct ClientMessage {
  enum class Kind { subscribe, unsubscribe, ignored, invalid };
  Kind kind = Kind::invalid;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  // (subscription id, channel id)
  std::vector<std::uint32_t> unsubscriptions;                           // subscription ids
  std::string error;
};
[[nodiscard]] ClientMessage parse_client_message(std::string_view text);

// One client's subscriptions. The spec: a subscription id is the client's choice and unique
// within its connection; a client subscribes to a channel at most once.
class Subscriptions {
 public:
  // "" on success, else why the subscription is refused.
  std::string add(std::uint32_t subscription_id, std::uint32_t channel_id, bool channel_known);
  void remove(std::uint32_t subscription_id);
  // The client's subscription id for a channel, or nullptr when it has none.
  [[nodiscard]] const std::uint32_t* find(std::uint32_t channel_id) const;

 private:
  std::map<std::uint32_t, std::uint32_t> by_channel_;  // channel id -> subscription id
};

}  // namespace torsion::tools::web
