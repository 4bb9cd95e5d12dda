// SPDX-License-Identifier: Apache-2.0
#include "http_session.hpp"

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include <boost/beast/websocket.hpp>

#include "access.hpp"
#include "static_files.hpp"
#include "ws_session.hpp"

namespace torsion::tools::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = boost::asio::ip::tcp;

// The page may load only from this server and talk only to it (connect-src 'self' covers the
// same-origin ws:/wss:); no request leaves for another host even if a file asked for one.
constexpr const char* kContentSecurityPolicy =
    "default-src 'self'; connect-src 'self'; img-src 'self' data:; style-src 'self'; script-src 'self'; "
    "frame-ancestors 'none'; base-uri 'none'; form-action 'none'";

// Beast 1.74 has Boost's string_view; the rest of torsion-web takes the standard one.
std::string_view sv(beast::string_view s) { return {s.data(), s.size()}; }

bool offers_subprotocol(std::string_view header) {
  while (!header.empty()) {
    const auto comma = header.find(',');
    std::string_view item = header.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == kSubprotocol) return true;
    if (comma == std::string_view::npos) break;
    header.remove_prefix(comma + 1);
  }
  return false;
}

}  // namespace

HttpSession::HttpSession(tcp::socket&& socket, Hub& hub) : stream_(std::move(socket)), hub_(hub) {}

void HttpSession::do_read() {
  request_ = {};
  stream_.expires_after(std::chrono::seconds(30));
  http::async_read(stream_, buffer_, request_, beast::bind_front_handler(&HttpSession::on_read, shared_from_this()));
}

std::string HttpSession::refusal(http::status& status) const {
  const auto origin = sv(request_[http::field::origin]);
  if (!origin_allowed(origin, sv(request_[http::field::host]), hub_.options.allow_origins)) {
    if (hub_.refused_origins.size() < 64 && hub_.refused_origins.emplace(origin).second)
      std::cerr << "torsion-web: refused origin " << origin << " (allow it with --allow-origin " << origin << ")\n";
    status = http::status::forbidden;
    return "origin " + std::string(origin) + " is not allowed (torsion-web --allow-origin)";
  }
  if (hub_.options.token.empty()) return {};
  const auto token = presented_token(sv(request_.target()), sv(request_[http::field::authorization]),
                                     sv(request_[http::field::cookie]));
  if (token_matches(hub_.options.token, token)) return {};
  status = http::status::unauthorized;
  return token.empty() ? "a token is required (?token=, or Authorization: Bearer)" : "wrong token";
}

void HttpSession::on_read(beast::error_code ec, std::size_t) {
  if (ec == http::error::end_of_stream) {
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    return;
  }
  if (ec) return;
  http::status status = http::status::ok;
  if (const auto why = refusal(status); !why.empty()) return respond(error(status, why));
  if (websocket::is_upgrade(request_)) {
    if (!offers_subprotocol(sv(request_[http::field::sec_websocket_protocol])))
      return respond(error(http::status::bad_request, "WebSocket subprotocol foxglove.websocket.v1 required"));
    stream_.expires_never();
    std::make_shared<WsSession>(stream_.release_socket(), hub_)->start(std::move(request_));
    return;
  }
  if (request_.method() != http::verb::get && request_.method() != http::verb::head)
    return respond(error(http::status::method_not_allowed, "only GET and HEAD"));
  respond(static_file());
}

HttpSession::Response HttpSession::static_file() const {
  const auto path = resolve_static(hub_.www_dir, target_path(sv(request_.target())));
  if (!path) return error(http::status::not_found, "not found");
  std::ifstream in(*path, std::ios::binary);
  if (!in) return error(http::status::not_found, "not found");
  std::ostringstream body;
  body << in.rdbuf();
  Response res{http::status::ok, request_.version()};
  res.set(http::field::content_type, std::string(mime_type(*path)));
  res.set(http::field::cache_control, "no-cache");
  res.set("Content-Security-Policy", kContentSecurityPolicy);
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");  // the token may be in the URL
  // A page loaded with ?token= gets the cookie, so its scripts and its WebSocket need no token.
  if (!hub_.options.token.empty() && request_.target().find("token=") != std::string_view::npos) {
    const bool https = request_["X-Forwarded-Proto"] == "https";
    res.set(http::field::set_cookie, std::string(kTokenCookie) + "=" + hub_.options.token +
                                         "; Path=/; HttpOnly; SameSite=Strict" + (https ? "; Secure" : ""));
  }
  res.body() = body.str();
  if (request_.method() == http::verb::head) res.body().clear();
  res.prepare_payload();
  if (request_.method() == http::verb::head) res.content_length(body.str().size());
  res.keep_alive(request_.keep_alive());
  return res;
}

HttpSession::Response HttpSession::error(http::status status, const std::string& why) const {
  Response res{status, request_.version()};
  res.set(http::field::content_type, "text/plain; charset=utf-8");
  res.body() = "torsion-web: " + why + "\n";
  res.prepare_payload();
  res.keep_alive(false);
  return res;
}

void HttpSession::respond(Response response) {
  response_ = std::make_shared<Response>(std::move(response));
  const bool close = response_->need_eof();
  http::async_write(stream_, *response_,
                    beast::bind_front_handler(&HttpSession::on_write, shared_from_this(), close));
}

void HttpSession::on_write(bool close, beast::error_code ec, std::size_t) {
  if (ec) return;
  if (close) {
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    return;
  }
  response_.reset();
  do_read();
}

Listener::Listener(boost::asio::io_context& io, const tcp::endpoint& endpoint, Hub& hub)
    : io_(io), acceptor_(io), hub_(hub) {
  acceptor_.open(endpoint.protocol());
  acceptor_.set_option(boost::asio::socket_base::reuse_address(true));
  acceptor_.bind(endpoint);
  acceptor_.listen(boost::asio::socket_base::max_listen_connections);
}

void Listener::do_accept() {
  acceptor_.async_accept(io_, [self = shared_from_this()](beast::error_code ec, tcp::socket socket) {
    if (ec == boost::asio::error::operation_aborted) return;  // closed at shutdown
    if (!ec) std::make_shared<HttpSession>(std::move(socket), self->hub_)->run();
    self->do_accept();
  });
}

}  // namespace torsion::tools::web
