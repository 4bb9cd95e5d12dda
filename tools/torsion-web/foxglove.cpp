// SPDX-License-Identifier: Apache-2.0
#include "foxglove.hpp"

namespace torsion::tools::web {
namespace {

using nlohmann::json;

void put_le(std::string& out, std::uint64_t value, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xFFU));
}

// Ids are u32 on the wire; JSON numbers that are negative, fractional or too large are refused
// rather than wrapped, so a client bug shows as an error instead of a wrong subscription.
bool read_id(const json& j, const char* key, std::uint32_t& out) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_number_unsigned()) return false;
  const auto v = it->get<std::uint64_t>();
  if (v > 0xFFFFFFFFULL) return false;
  out = static_cast<std::uint32_t>(v);
  return true;
}

ClientMessage parse_subscribe(const json& j) {
  ClientMessage m;
  const auto it = j.find("subscriptions");
  if (it == j.end() || !it->is_array()) {
    m.error = "subscribe: \"subscriptions\" must be an array";
    return m;
  }
  for (const auto& s : *it) {
    std::uint32_t id = 0, channel = 0;
    if (!s.is_object() || !read_id(s, "id", id) || !read_id(s, "channelId", channel)) {
      m.error = "subscribe: each subscription needs unsigned 32-bit \"id\" and \"channelId\"";
      return m;
    }
    m.subscriptions.emplace_back(id, channel);
  }
  m.kind = ClientMessage::Kind::subscribe;
  return m;
}

ClientMessage parse_unsubscribe(const json& j) {
  ClientMessage m;
  const auto it = j.find("subscriptionIds");
  if (it == j.end() || !it->is_array()) {
    m.error = "unsubscribe: \"subscriptionIds\" must be an array";
    return m;
  }
  for (const auto& s : *it) {
    if (!s.is_number_unsigned() || s.get<std::uint64_t>() > 0xFFFFFFFFULL) {
      m.error = "unsubscribe: subscription ids must be unsigned 32-bit integers";
      return m;
    }
    m.unsubscriptions.push_back(static_cast<std::uint32_t>(s.get<std::uint64_t>()));
  }
  m.kind = ClientMessage::Kind::unsubscribe;
  return m;
}

}  // namespace

json server_info(std::string_view name, std::string_view session_id) {
  // No capabilities: this bridge only publishes (no client publish, parameters, services, time).
  return {{"op", "serverInfo"},
          {"name", name},
          {"capabilities", json::array()},
          {"supportedEncodings", json::array()},
          {"metadata", json::object()},
          {"sessionId", session_id}};
}

json advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels) {
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "json"},
                    {"schemaName", c.schema_name},
                    {"schemaEncoding", "jsonschema"},
                    {"schema", c.schema.dump()}});
  }
  return {{"op", "advertise"}, {"channels", std::move(list)}};
}

json status_message(int level, std::string_view message) {
  return {{"op", "status"}, {"level", level}, {"message", message}};
}

std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload) {
  std::string out;
  out.reserve(kMessageHeaderBytes + payload.size());
  out.push_back(static_cast<char>(kOpMessageData));
  put_le(out, subscription_id, 4);
  put_le(out, timestamp_ns, 8);
  out.append(payload);
  return out;
}

ClientMessage parse_client_message(std::string_view text) {
  const json j = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string()) {
    ClientMessage m;
    m.error = "not a JSON object with a string \"op\"";
    return m;
  }
  const auto op = j["op"].get<std::string>();
  if (op == "subscribe") return parse_subscribe(j);
  if (op == "unsubscribe") return parse_unsubscribe(j);
  ClientMessage m;
  m.kind = ClientMessage::Kind::ignored;  // operations of capabilities this server does not offer
  m.error = "unsupported op \"" + op + "\"";
  return m;
}

std::string Subscriptions::add(std::uint32_t subscription_id, std::uint32_t channel_id, bool channel_known) {
  if (!channel_known) return "no channel " + std::to_string(channel_id);
  for (const auto& [channel, id] : by_channel_) {
    if (id == subscription_id) return "subscription id " + std::to_string(subscription_id) + " is in use";
  }
  if (by_channel_.count(channel_id) != 0) return "already subscribed to channel " + std::to_string(channel_id);
  by_channel_[channel_id] = subscription_id;
  return {};
}

void Subscriptions::remove(std::uint32_t subscription_id) {
  for (auto it = by_channel_.begin(); it != by_channel_.end(); ++it) {
    if (it->second == subscription_id) {
      by_channel_.erase(it);
      return;
    }
  }
}

const std::uint32_t* Subscriptions::find(std::uint32_t channel_id) const {
  const auto it = by_channel_.find(channel_id);
  return it == by_channel_.end() ? nullptr : &it->second;
}

}  // namespace torsion::tools::web
