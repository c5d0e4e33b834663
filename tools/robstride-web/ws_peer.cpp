// SPDX-License-Identifier: Apache-2.0
#include "ws_peer.hpp"

#include "server.hpp"

namespace robstride_web {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace http = beast::http;

WsPeer::WsPeer(boost::asio::ip::tcp::socket socket, Server& server, const std::string& address, bool authorized)
    : server_(server),
      ticket_(server.admission(), address, AdmissionTicket::Kind::session, authorized),
      ws_(std::move(socket)),
      idle_timer_(server.io()) {}

void WsPeer::accept(const http::request<http::string_body>& request, std::string_view subprotocol) {
  // Pings every 15 s; a client that answers nothing for 30 s is gone, and its session with it.
  auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
  timeouts.idle_timeout = std::chrono::seconds(30);
  timeouts.keep_alive_pings = true;
  ws_.set_option(timeouts);
  ws_.read_message_max(kMaxMessageBytes);
  if (!subprotocol.empty()) {
    // A browser that offered subprotocols fails the connection unless one is chosen.
    ws_.set_option(websocket::stream_base::decorator([chosen = std::string(subprotocol)](websocket::response_type& r) {
      r.set(http::field::sec_websocket_protocol, chosen);
    }));
  }
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) {
    if (ec) {
      self->closed_ = true;
      self->gone();
      return;
    }
    self->on_open();
    self->read();
  });
}

void WsPeer::read() {
  ws_.async_read(buffer_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
    if (ec) {
      self->closed_ = true;
      self->gone();
      return;
    }
    self->on_message(beast::buffers_to_string(self->buffer_.data()), self->ws_.got_text());
    self->buffer_.consume(self->buffer_.size());
    self->read();
  });
}

void WsPeer::send(std::shared_ptr<const std::string> message, bool binary) {
  if (closed_) {
    return;
  }
  if (queue_.size() >= kMaxQueuedMessages) {
    close(websocket::close_code::policy_error, "the client does not read its messages");
    return;
  }
  queue_.push_back({std::move(message), binary});
  if (queue_.size() == 1) {
    write();
  }
}

void WsPeer::write() {
  ws_.text(!queue_.front().binary);
  ws_.async_write(boost::asio::buffer(*queue_.front().data),
                  [self = shared_from_this()](beast::error_code ec, std::size_t) {
                    if (ec) {
                      self->closed_ = true;
                      self->queue_.clear();
                      self->gone();
                      return;
                    }
                    self->queue_.pop_front();
                    if (!self->queue_.empty()) {
                      self->write();
                    } else if (self->close_reason_) {
                      self->close_now();
                    } else if (!self->closed_) {
                      self->on_drained();
                    }
                  });
}

void WsPeer::gone() {
  idle_timer_.cancel();
  on_gone();
}

void WsPeer::close(websocket::close_code code, const char* reason) {
  if (close_reason_) {
    return;
  }
  closed_ = true;
  close_reason_ = websocket::close_reason(code, reason);
  gone();
  if (queue_.empty()) {
    close_now();
  } else {
    queue_.erase(queue_.begin() + 1, queue_.end());
  }
}

void WsPeer::close_now() {
  ws_.async_close(*close_reason_, [self = shared_from_this()](beast::error_code) {});
}

void WsPeer::close_unless(std::chrono::seconds after, std::function<bool()> keep, std::string log_line,
                          const char* reason) {
  idle_timer_.expires_after(after);
  idle_timer_.async_wait([self = shared_from_this(), keep = std::move(keep), log_line = std::move(log_line),
                          reason](beast::error_code ec) {
    if (!ec && !self->closed_ && !keep()) {
      self->server_.log_refusal(log_line);
      self->close(websocket::close_code::policy_error, reason);
    }
  });
}

}  // namespace robstride_web
