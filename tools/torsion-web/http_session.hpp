// SPDX-License-Identifier: Apache-2.0
#pragma once
// One HTTP connection: the page's static files (GET/HEAD), or the upgrade to a Foxglove WebSocket
// on the same port. Both pass the access checks (access.hpp) first.

#include <memory>
#include <string>

#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "hub.hpp"

namespace torsion::tools::web {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(boost::asio::ip::tcp::socket&& socket, Hub& hub);
  void run() { do_read(); }

 private:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;
  using Response = boost::beast::http::response<boost::beast::http::string_body>;

  void do_read();
  void on_read(boost::beast::error_code ec, std::size_t bytes);
  // "" when the request may proceed, else the refusal's reason (the status is in `status`).
  std::string refusal(boost::beast::http::status& status) const;  // logs a refused origin once
  Response static_file() const;
  Response error(boost::beast::http::status status, const std::string& why) const;
  void respond(Response response);
  void on_write(bool close, boost::beast::error_code ec, std::size_t bytes);

  boost::beast::tcp_stream stream_;
  boost::beast::flat_buffer buffer_;
  Request request_;
  std::shared_ptr<Response> response_;  // alive until its write completes
  Hub& hub_;
};

// The listening socket: accepts connections and hands each to an HttpSession.
class Listener : public std::enable_shared_from_this<Listener> {
 public:
  // Throws boost::system::system_error when the address cannot be bound (in use, not ours).
  Listener(boost::asio::io_context& io, const boost::asio::ip::tcp::endpoint& endpoint, Hub& hub);
  void run() { do_accept(); }
  [[nodiscard]] boost::asio::ip::tcp::endpoint local_endpoint() const { return acceptor_.local_endpoint(); }
  void close() { acceptor_.close(); }

 private:
  void do_accept();

  boost::asio::io_context& io_;
  boost::asio::ip::tcp::acceptor acceptor_;
  Hub& hub_;
};

}  // namespace torsion::tools::web
