// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "admission.hpp"

namespace robstride_web {

class Server;

// One accepted WebSocket, on the io_context thread, whatever its protocol speaks: its place (the
// admission ticket), pings, the message size limit, the read loop and a bounded send queue. A client
// that does not read what it is sent is closed, never queued for without end.
class WsPeer : public std::enable_shared_from_this<WsPeer> {
 public:
  static constexpr std::size_t kMaxMessageBytes = std::size_t{16} * 1024;
  static constexpr std::size_t kMaxQueuedMessages = 1024;  // messages a slow client has not taken

  // A session Admission counted for `address`, with the token or without.
  WsPeer(boost::asio::ip::tcp::socket socket, Server& server, const std::string& address, bool authorized);
  WsPeer(const WsPeer&) = delete;
  WsPeer& operator=(const WsPeer&) = delete;
  WsPeer(WsPeer&&) = delete;
  WsPeer& operator=(WsPeer&&) = delete;
  virtual ~WsPeer() = default;

  // Completes the handshake of `request`, choosing `subprotocol` (empty: none), then on_open() and
  // the read loop.
  void accept(const boost::beast::http::request<boost::beast::http::string_body>& request,
              std::string_view subprotocol);

 protected:
  virtual void on_open() = 0;
  virtual void on_message(const std::string& message, bool text) = 0;
  // The connection closed or is closing: nothing the client started may go on. Called at least once.
  virtual void on_gone() {}
  // The send queue ran empty.
  virtual void on_drained() {}

  void send(std::shared_ptr<const std::string> message, bool binary = false);
  // Nothing more is sent; the message being written goes first, then the close.
  void close(boost::beast::websocket::close_code code, const char* reason);
  // After `after`, closes the connection with `reason` (and says `log_line` in the log) unless
  // keep() says otherwise then.
  void close_unless(std::chrono::seconds after, std::function<bool()> keep, std::string log_line, const char* reason);

  [[nodiscard]] bool closed() const noexcept { return closed_; }
  [[nodiscard]] bool queue_empty() const noexcept { return queue_.empty(); }
  template <typename Derived>
  std::shared_ptr<Derived> self() {
    return std::static_pointer_cast<Derived>(shared_from_this());
  }
  template <typename Derived>
  std::weak_ptr<Derived> weak_self() {
    return self<Derived>();
  }

  Server& server_;
  AdmissionTicket ticket_;  // its place, and the client's address for the throttle and the log

 private:
  struct Outgoing {
    std::shared_ptr<const std::string> data;
    bool binary = false;
  };
  void read();
  void write();
  void gone();
  void close_now();

  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  boost::asio::steady_timer idle_timer_;
  boost::beast::flat_buffer buffer_;
  std::deque<Outgoing> queue_;
  std::optional<boost::beast::websocket::close_reason> close_reason_;  // set once a close is decided
  bool closed_ = false;
};

}  // namespace robstride_web
