// SPDX-License-Identifier: Apache-2.0
// The Foxglove WebSocket v1 pieces of torsion-web without a socket: frames, client messages,
// subscriptions.
#include <gtest/gtest.h>

#include "foxglove.hpp"

namespace web = torsion::tools::web;
using nlohmann::json;

TEST(WebFoxglove, MessageDataIsOpcodeSubscriptionTimestampPayloadLittleEndian) {
  const std::string frame = web::message_data(0x01020304U, 0x1122334455667788ULL, R"({"a":1})");
  ASSERT_EQ(frame.size(), web::kMessageHeaderBytes + 7);
  const auto byte = [&](std::size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(frame[i])); };
  EXPECT_EQ(byte(0), 0x01U);
  EXPECT_EQ(byte(1), 0x04U);
  EXPECT_EQ(byte(4), 0x01U);
  EXPECT_EQ(byte(5), 0x88U);
  EXPECT_EQ(byte(12), 0x11U);
  EXPECT_EQ(frame.substr(13), R"({"a":1})");
}

TEST(WebFoxglove, AdvertiseCarriesJsonEncodingAndTheSchemaAsAString) {
  const web::Channel c{7, "torsion/alarms/v1", "torsion.topics.Alarm", json{{"type", "object"}}};
  const json a = web::advertise({c});
  EXPECT_EQ(a["op"], "advertise");
  ASSERT_EQ(a["channels"].size(), 1U);
  const json& ch = a["channels"][0];
  EXPECT_EQ(ch["id"], 7);
  EXPECT_EQ(ch["topic"], "torsion/alarms/v1");
  EXPECT_EQ(ch["encoding"], "json");
  EXPECT_EQ(ch["schemaEncoding"], "jsonschema");
  ASSERT_TRUE(ch["schema"].is_string());
  EXPECT_EQ(json::parse(ch["schema"].get<std::string>()), c.schema);
}

TEST(WebFoxglove, ServerInfoOffersNoCapabilities) {
  const json s = web::server_info("torsion-web", "42");
  EXPECT_EQ(s["op"], "serverInfo");
  EXPECT_EQ(s["name"], "torsion-web");
  EXPECT_TRUE(s["capabilities"].is_array() && s["capabilities"].empty());
  EXPECT_EQ(s["sessionId"], "42");
}

TEST(WebFoxglove, ParsesSubscribeAndUnsubscribe) {
  auto m = web::parse_client_message(R"({"op":"subscribe","subscriptions":[{"id":3,"channelId":1},{"id":4,"channelId":2}]})");
  ASSERT_EQ(m.kind, web::ClientMessage::Kind::subscribe) << m.error;
  ASSERT_EQ(m.subscriptions.size(), 2U);
  EXPECT_EQ(m.subscriptions[1], std::make_pair(4U, 2U));
  m = web::parse_client_message(R"({"op":"unsubscribe","subscriptionIds":[3,4]})");
  ASSERT_EQ(m.kind, web::ClientMessage::Kind::unsubscribe) << m.error;
  EXPECT_EQ(m.unsubscriptions, (std::vector<std::uint32_t>{3, 4}));
}

TEST(WebFoxglove, RefusesMalformedMessagesWithAReason) {
  for (const char* text : {"not json", "[1]", R"({"op":1})", R"({"op":"subscribe"})",
                           R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                           R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":1}]})",
                           R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
                           R"({"op":"unsubscribe","subscriptionIds":["3"]})"}) {
    const auto m = web::parse_client_message(text);
    EXPECT_EQ(m.kind, web::ClientMessage::Kind::invalid) << text;
    EXPECT_FALSE(m.error.empty()) << text;
  }
  const auto other = web::parse_client_message(R"({"op":"getParameters","parameterNames":[]})");
  EXPECT_EQ(other.kind, web::ClientMessage::Kind::ignored);
  EXPECT_NE(other.error.find("getParameters"), std::string::npos);
}

TEST(WebFoxglove, SubscriptionsAreUniquePerIdAndChannel) {
  web::Subscriptions s;
  EXPECT_EQ(s.add(10, 1, true), "");
  EXPECT_NE(s.add(10, 2, true), "");  // id in use
  EXPECT_NE(s.add(11, 1, true), "");  // channel already subscribed
  EXPECT_NE(s.add(12, 9, false), "");  // unknown channel
  ASSERT_NE(s.find(1), nullptr);
  EXPECT_EQ(*s.find(1), 10U);
  EXPECT_EQ(s.find(2), nullptr);
  s.remove(10);
  EXPECT_EQ(s.find(1), nullptr);
  EXPECT_EQ(s.add(10, 2, true), "");  // the id is free again
}
