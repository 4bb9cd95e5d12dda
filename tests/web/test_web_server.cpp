// SPDX-License-Identifier: Apache-2.0
// torsion-web's HTTP and WebSocket sessions over a real loopback socket, without DDS: the
// handshake, serverInfo/advertise, subscribe/publish/unsubscribe, refusals, the token on files.
#include <sys/socket.h>
#include <sys/time.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include <boost/asio/post.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <gtest/gtest.h>

#include "http_session.hpp"

namespace web = torsion::tools::web;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

// A server on 127.0.0.1:<free port> with two channels, run on its own thread.
class Server {
 public:
  explicit Server(std::string token = {}) : www_(std::filesystem::temp_directory_path() / ("torsion-web-test-" + std::to_string(getpid()))) {
    std::filesystem::create_directories(www_);
    std::ofstream(www_ / "index.html") << "<!doctype html><title>t</title>";
    options_.token = std::move(token);
    // t/a keeps 2 messages per instance for new subscribers (as a transient-local topic), t/b none.
    hub_ = std::make_unique<web::Hub>(
        options_, www_.string(),
        std::vector<web::Channel>{{1, "t/a", "A", json::object(), 2}, {2, "t/b", "B", json::object(), 0}});
    listener_ = std::make_shared<web::Listener>(io_, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0), *hub_);
    listener_->run();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~Server() {
    io_.stop();
    thread_.join();
    std::filesystem::remove_all(www_);
  }
  [[nodiscard]] tcp::endpoint endpoint() const { return listener_->local_endpoint(); }
  // Publishing happens on the server's thread, as the DDS poll does.
  void publish(std::uint32_t channel, std::uint64_t t, std::string payload, std::string key = "k") {
    asio::post(io_, [this, channel, t, p = std::move(payload), k = std::move(key)] { hub_->publish(channel, k, t, p); });
  }

 private:
  std::filesystem::path www_;
  web::Options options_;
  std::unique_ptr<web::Hub> hub_;
  asio::io_context io_{1};
  std::shared_ptr<web::Listener> listener_;
  std::thread thread_;
};

// A blocking client socket that gives up after 5 s instead of hanging the test.
tcp::socket connect(asio::io_context& io, const tcp::endpoint& at) {
  tcp::socket s(io);
  s.connect(at);
  timeval tv{5, 0};
  setsockopt(s.native_handle(), SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return s;
}

struct Client {
  Client(asio::io_context& io, const tcp::endpoint& at, const char* protocol = "foxglove.websocket.v1")
      : ws(connect(io, at)) {
    ws.set_option(websocket::stream_base::decorator(
        [protocol](websocket::request_type& req) { req.set(http::field::sec_websocket_protocol, protocol); }));
    ws.handshake(response, "127.0.0.1:" + std::to_string(at.port()), "/");
  }
  std::string read(bool& binary) {
    beast::flat_buffer b;
    ws.read(b);
    binary = ws.got_binary();
    return beast::buffers_to_string(b.data());
  }
  json read_json() {
    bool binary = true;
    const auto text = read(binary);
    EXPECT_FALSE(binary);
    return json::parse(text);
  }
  std::string read_binary() {
    bool binary = false;
    auto frame = read(binary);
    EXPECT_TRUE(binary);
    return frame;
  }
  void send(const json& j) { ws.write(asio::buffer(j.dump())); }

  websocket::response_type response;
  websocket::stream<tcp::socket> ws;
};

}  // namespace

TEST(WebServer, HandshakeThenServerInfoAndAdvertise) {
  Server server;
  asio::io_context io;
  Client c(io, server.endpoint());
  EXPECT_EQ(c.response[http::field::sec_websocket_protocol], "foxglove.websocket.v1");
  EXPECT_EQ(c.read_json()["op"], "serverInfo");
  const json ad = c.read_json();
  ASSERT_EQ(ad["op"], "advertise");
  ASSERT_EQ(ad["channels"].size(), 2U);
  EXPECT_EQ(ad["channels"][1]["topic"], "t/b");
}

TEST(WebServer, DeliversOnlyWhatIsSubscribedInOrder) {
  Server server;
  asio::io_context io;
  Client c(io, server.endpoint());
  (void)c.read_json();
  (void)c.read_json();
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", 2}}, {{"id", 8}, {"channelId", 1}}}}});
  // A refused subscription is answered in order: once it arrives the two above are in place.
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 9}, {"channelId", 99}}}}});
  const json refused = c.read_json();
  EXPECT_EQ(refused["op"], "status");
  EXPECT_EQ(refused["level"], 2);
  EXPECT_EQ(refused["message"], "subscribe: no channel 99");

  server.publish(1, 41, "a");
  EXPECT_EQ(c.read_binary(), web::message_data(8, 41, "a"));
  c.send({{"op", "unsubscribe"}, {"subscriptionIds", {8}}});
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", 1}}}}});  // id 7 in use
  EXPECT_EQ(c.read_json()["message"], "subscribe: subscription id 7 is in use");
  server.publish(1, 42, "b");  // unsubscribed: not sent
  server.publish(2, 43, "c");
  EXPECT_EQ(c.read_binary(), web::message_data(7, 43, "c"));
}

TEST(WebServer, ANewSubscriberFirstGetsTheKeptMessagesOfEachInstance) {
  Server server;
  // Before anyone subscribed: three messages of instance x, one of y on t/a; one on t/b.
  server.publish(1, 1, "x1", "x");
  server.publish(1, 2, "y1", "y");
  server.publish(1, 3, "x2", "x");
  server.publish(1, 4, "x3", "x");
  server.publish(2, 5, "b1");
  asio::io_context io;
  Client c(io, server.endpoint());
  (void)c.read_json();
  (void)c.read_json();
  c.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", 2}}, {{"id", 4}, {"channelId", 1}}}}});
  // t/b keeps nothing; t/a the newest two of x and the one of y, in arrival order.
  EXPECT_EQ(c.read_binary(), web::message_data(4, 2, "y1"));
  EXPECT_EQ(c.read_binary(), web::message_data(4, 3, "x2"));
  EXPECT_EQ(c.read_binary(), web::message_data(4, 4, "x3"));
  server.publish(2, 6, "b2");  // then live
  EXPECT_EQ(c.read_binary(), web::message_data(3, 6, "b2"));
}

TEST(WebServer, RefusesAWebSocketWithoutTheSubprotocol) {
  Server server;
  asio::io_context io;
  try {
    Client c(io, server.endpoint(), "other.protocol");
    ADD_FAILURE() << "handshake accepted";
  } catch (const beast::system_error& e) {
    EXPECT_EQ(e.code(), websocket::error::upgrade_declined) << e.code().message();
  }
}

TEST(WebServer, FilesNeedTheTokenWhenOneIsSet) {
  Server server("0123456789abcdef-token");
  asio::io_context io;
  const auto get = [&](const char* target, const char* authorization) {
    beast::tcp_stream s(connect(io, server.endpoint()));
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    if (authorization != nullptr) req.set(http::field::authorization, authorization);
    http::write(s, req);
    beast::flat_buffer b;
    http::response<http::string_body> res;
    http::read(s, b, res);
    return res;
  };
  EXPECT_EQ(get("/", nullptr).result(), http::status::unauthorized);
  const auto ok = get("/", "Bearer 0123456789abcdef-token");
  EXPECT_EQ(ok.result(), http::status::ok);
  EXPECT_EQ(ok.body(), "<!doctype html><title>t</title>");
  EXPECT_EQ(ok[http::field::content_type], "text/html; charset=utf-8");
  EXPECT_EQ(get("/missing.js", "Bearer 0123456789abcdef-token").result(), http::status::not_found);
}
