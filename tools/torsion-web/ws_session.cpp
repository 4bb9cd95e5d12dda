// SPDX-License-Identifier: Apache-2.0
#include "ws_session.hpp"

#include <unistd.h>

#include <algorithm>
#include <iostream>

namespace torsion::tools::web {
namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;

}  // namespace

const Channel* Hub::channel(std::uint32_t id) const {
  for (const auto& c : channels) {
    if (c.id == id) return &c;
  }
  return nullptr;
}

void Hub::publish(std::uint32_t channel_id, const std::string& key, std::uint64_t timestamp_ns,
                  const std::string& payload) {
  if (const Channel* c = channel(channel_id); c != nullptr && c->latched > 0) {
    auto& kept = latched[channel_id][key];
    kept.push_back({++sequence, timestamp_ns, payload});
    while (kept.size() > c->latched) kept.pop_front();
  }
  std::erase_if(sessions, [](const std::weak_ptr<WsSession>& s) { return s.expired(); });
  for (const auto& weak : sessions) {
    if (auto s = weak.lock()) s->deliver(channel_id, timestamp_ns, payload);
  }
}

std::vector<const Hub::Latched*> Hub::latched_messages(std::uint32_t channel_id) const {
  std::vector<const Latched*> out;
  if (const auto it = latched.find(channel_id); it != latched.end()) {
    for (const auto& [key, kept] : it->second) {
      for (const auto& m : kept) out.push_back(&m);
    }
  }
  std::sort(out.begin(), out.end(), [](const Latched* a, const Latched* b) { return a->sequence < b->sequence; });
  return out;
}

WsSession::WsSession(boost::asio::ip::tcp::socket&& socket, Hub& hub) : ws_(std::move(socket)), hub_(hub) {}

void WsSession::start(http::request<http::string_body> request) {
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.read_message_max(kMaxClientMessageBytes);  // clients send only small JSON requests
  ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
    res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
    res.set(http::field::server, "torsion-web");
  }));
  ws_.async_accept(request, beast::bind_front_handler(&WsSession::on_accept, shared_from_this()));
}

void WsSession::on_accept(beast::error_code ec) {
  if (ec) return;
  open_ = true;
  hub_.sessions.push_back(weak_from_this());
  send(server_info("torsion-web", std::to_string(getpid())).dump(), false);
  send(advertise(hub_.channels).dump(), false);
  do_read();
}

void WsSession::do_read() {
  ws_.async_read(buffer_, beast::bind_front_handler(&WsSession::on_read, shared_from_this()));
}

void WsSession::on_read(beast::error_code ec, std::size_t) {
  if (ec) {
    open_ = false;  // closed or failed: the hub forgets the session once the last handler returns
    return;
  }
  if (ws_.got_text()) handle_text(beast::buffers_to_string(buffer_.data()));
  buffer_.consume(buffer_.size());
  do_read();
}

void WsSession::handle_text(const std::string& text) {
  const ClientMessage m = parse_client_message(text);
  switch (m.kind) {
    case ClientMessage::Kind::subscribe:
      for (const auto& [id, channel] : m.subscriptions) subscribe(id, channel);
      break;
    case ClientMessage::Kind::unsubscribe:
      for (const auto id : m.unsubscriptions) subscriptions_.remove(id);
      break;
    case ClientMessage::Kind::ignored:
    case ClientMessage::Kind::invalid:
      send(status_message(m.kind == ClientMessage::Kind::invalid ? 2 : 1, m.error).dump(), false);
      break;
  }
}

void WsSession::subscribe(std::uint32_t subscription_id, std::uint32_t channel_id) {
  if (const auto why = subscriptions_.add(subscription_id, channel_id, hub_.has_channel(channel_id)); !why.empty()) {
    send(status_message(2, "subscribe: " + why).dump(), false);
    return;
  }
  // What the channel's writers would replay to a late DDS reader, to this subscriber alone.
  for (const auto* m : hub_.latched_messages(channel_id)) send(message_data(subscription_id, m->timestamp_ns, m->payload), true);
  if (channel_id != hub_.history_channel || !hub_.history) return;
  // The history goes to this subscriber alone, once, at subscription.
  try {
    for (const auto& row : hub_.history())
      send(message_data(subscription_id, static_cast<std::uint64_t>(row.t_ns), row.json), true);
  } catch (const std::exception& e) {
    send(status_message(1, std::string("history: ") + e.what()).dump(), false);
  }
}

void WsSession::deliver(std::uint32_t channel, std::uint64_t timestamp_ns, const std::string& payload) {
  if (const auto* id = subscriptions_.find(channel); id != nullptr && open_)
    send(message_data(*id, timestamp_ns, payload), true);
}

void WsSession::send(std::string frame, bool binary) {
  if (queued_bytes_ + frame.size() > kMaxQueuedBytes) {
    ++hub_.dropped_messages;
    return;
  }
  queued_bytes_ += frame.size();
  queue_.emplace_back(std::move(frame), binary);
  if (queue_.size() == 1) do_write();
}

void WsSession::do_write() {
  ws_.binary(queue_.front().second);
  ws_.async_write(boost::asio::buffer(queue_.front().first),
                  beast::bind_front_handler(&WsSession::on_write, shared_from_this()));
}

void WsSession::on_write(beast::error_code ec, std::size_t) {
  if (ec) {
    open_ = false;
    queue_.clear();
    queued_bytes_ = 0;
    return;
  }
  queued_bytes_ -= queue_.front().first.size();
  queue_.pop_front();
  if (!queue_.empty()) do_write();
}

}  // namespace torsion::tools::web
