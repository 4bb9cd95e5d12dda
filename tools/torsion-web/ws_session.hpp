// SPDX-License-Identifier: Apache-2.0
#pragma once
// One Foxglove WebSocket client: the handshake (selecting foxglove.websocket.v1), serverInfo and
// advertise, then subscribe/unsubscribe from it and Message Data to it. Writes are queued (Beast
// allows one at a time); a client that does not read loses messages beyond kMaxQueuedBytes
// instead of growing the server's memory.

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <utility>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "hub.hpp"

namespace torsion::tools::web {

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  static constexpr std::size_t kMaxQueuedBytes = 32U << 20U;
  static constexpr std::size_t kMaxClientMessageBytes = 64U << 10U;

  WsSession(boost::asio::ip::tcp::socket&& socket, Hub& hub);
  void start(boost::beast::http::request<boost::beast::http::string_body> request);
  void deliver(std::uint32_t channel, std::uint64_t timestamp_ns, const std::string& payload);

 private:
  void on_accept(boost::beast::error_code ec);
  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  void handle_text(const std::string& text);
  void subscribe(std::uint32_t subscription_id, std::uint32_t channel_id);
  void send(std::string frame, bool binary);
  void do_write();
  void on_write(boost::beast::error_code ec, std::size_t bytes);

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::beast::flat_buffer buffer_;
  std::deque<std::pair<std::string, bool>> queue_;  // frame, binary
  std::size_t queued_bytes_ = 0;
  bool open_ = false;
  Subscriptions subscriptions_;
  Hub& hub_;
};

}  // namespace torsion::tools::web
