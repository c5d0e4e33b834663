// SPDX-License-Identifier: Apache-2.0
#pragma once

#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "admission.hpp"
#include "auth_throttle.hpp"
#include "foxglove_relay.hpp"
#include "gateway.hpp"
#include "token.hpp"

namespace robstride_web {

struct ServerOptions {
  boost::asio::ip::tcp::endpoint listen{boost::asio::ip::make_address("127.0.0.1"), 8080};
  std::filesystem::path web_root;
  std::optional<WriteToken> token;  // none: read-only
  std::size_t max_sessions = 16;
  std::size_t max_sessions_per_address = 0;  // without the token, from one address; 0: a quarter, at least 2
  // The e-stop, like at the daemon, needs no token (any page, even of a read-only gateway, can stop
  // every motor); a site that wants it behind the token sets this.
  bool estop_needs_token = false;
  // Listening beyond loopback: the names a browser may reach the gateway by (Host, and the Origin
  // of a WebSocket), beside this host's name, NAME.local and its interfaces' addresses. A NAME
  // without a port gets the listening port.
  std::vector<std::string> allowed_hosts;
  // The pages (ORIGIN: scheme://host[:port]) beside the gateway's own that may open a Foxglove
  // WebSocket, which only reads: https://app.foxglove.dev for Foxglove in a browser. A client
  // that sends no Origin (the Foxglove desktop app, scripts) needs none.
  std::vector<std::string> foxglove_origins;
};

class WsSession;

// HTTP (the dashboard's static files, nothing else) and the WebSocket API on /ws, on one
// io_context thread: sessions are touched only there. On /ws a client asking for the Foxglove
// subprotocol (foxglove.websocket.v1) gets the Foxglove protocol instead (FoxgloveSession).
// Every browser-facing check lives here: the Host header (a page on another site cannot reach a
// loopback gateway by DNS rebinding), the Origin of a WebSocket (another site's page cannot open
// one), message size, sessions, and each session's send queue (state is dropped for a slow
// client, never queued).
class Server final : public GatewaySink {
 public:
  // Daemon samples handed to the io_context thread and not yet taken there: past this, states
  // are dropped until it catches up.
  static constexpr std::size_t kMaxSamplesPosted = 256;

  Server(boost::asio::io_context& io, ServerOptions options);
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  Server(Server&&) = delete;
  Server& operator=(Server&&) = delete;
  ~Server() override;

  // Starts accepting; the gateway must outlive the io_context's run().
  void start(Gateway& gateway);
  [[nodiscard]] boost::asio::ip::tcp::endpoint local_endpoint() const;
  [[nodiscard]] bool loopback_only() const;

  void on_event(std::shared_ptr<const std::string> event) override;
  void on_diagnostics(std::shared_ptr<const std::string> diagnostics) override;
  void on_parameters(std::shared_ptr<const std::string> parameters) override;
  void on_sample(robstride::client::DaemonClient::Recorded topic, std::span<const std::byte> cdr,
                 std::int64_t written_ns) override;
  void on_daemon_alive(bool alive) override;
  [[nodiscard]] bool wants_samples() const override { return foxglove_clients_->load() > 0; }
  // The open Foxglove sessions, counted by each while it lives: shared, because a session can
  // outlive the server (a handler destroyed with the io_context).
  [[nodiscard]] const std::shared_ptr<std::atomic<std::size_t>>& foxglove_clients() const noexcept {
    return foxglove_clients_;
  }

  // ---- the io_context thread ----
  [[nodiscard]] bool host_allowed(const std::string& host) const;
  // A token a client sent from `address`, weighed by the throttle: the `auth` answer to send it.
  struct TokenCheck {
    bool ok = false;
    std::string answer;    // the `auth` message, as sent
    bool counted = false;  // a wrong token that counts against the connection's five
  };
  TokenCheck check_token(const std::string& address, std::string_view token);
  [[nodiscard]] const std::shared_ptr<Admission>& admission() const noexcept { return admission_; }
  // A refused connection or session, in the log at most every 10 s with how many were refused since.
  void log_refusal(const std::string& what);
  [[nodiscard]] const ServerOptions& options() const { return options_; }
  [[nodiscard]] Gateway& gateway() const { return *gateway_; }
  [[nodiscard]] boost::asio::io_context& io() const { return io_; }
  // A session Admission counted, for the state, events and parameters it subscribes to.
  void admit(const std::shared_ptr<WsSession>& session);
  [[nodiscard]] FoxgloveRelay& foxglove() noexcept { return foxglove_; }
  // This run of the gateway, for Foxglove clients that reconnect: when it started, in ns.
  [[nodiscard]] const std::string& session_id() const noexcept { return session_id_; }

 private:
  void accept();
  template <typename Deliver>
  void each_session(Deliver deliver);

  boost::asio::io_context& io_;
  ServerOptions options_;
  boost::asio::ip::tcp::acceptor acceptor_;
  Gateway* gateway_ = nullptr;
  std::vector<std::weak_ptr<WsSession>> sessions_;
  FoxgloveRelay foxglove_;  // touched on the io_context thread only, like the sessions
  std::shared_ptr<std::atomic<std::size_t>> foxglove_clients_ = std::make_shared<std::atomic<std::size_t>>(0);
  std::atomic<std::size_t> samples_posted_{0};  // on_sample()'s, not yet run on the io_context thread
  std::string session_id_;
  std::shared_ptr<Admission> admission_;    // touched on the io_context thread only, like the sessions
  AuthThrottle auth_throttle_;              // the same
  std::vector<std::string> allowed_hosts_;  // HOST:PORT a request's Host (and an Origin) must name
  std::chrono::steady_clock::time_point refusal_logged_{};
  std::size_t refusals_unlogged_ = 0;
};

// The file under `root` that `target` (an HTTP request target) names, or nothing for a target
// that is not a plain path of letters, digits, '.', '_', '-' and '/' without "..".
std::optional<std::filesystem::path> static_file(const std::filesystem::path& root, const std::string& target);

}  // namespace robstride_web
