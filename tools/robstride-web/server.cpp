// SPDX-License-Identifier: Apache-2.0
#include "server.hpp"

#include <fmt/format.h>
#include <ifaddrs.h>
#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cctype>
#include <chrono>
#include <deque>
#include <fstream>
#include <iostream>
#include <sstream>

#include "foxglove.hpp"
#include "foxglove_session.hpp"
#include "ws_peer.hpp"

namespace robstride_web {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

namespace {

constexpr std::uint32_t kMaxHeaderBytes = 8U * 1024U;
constexpr std::uint64_t kMaxBodyBytes = std::uint64_t{8} * 1024;
constexpr int kMaxFailedAuths = 5;
constexpr int kMaxOperationsInFlight = 8;
// A connection's whole request, head and body, must arrive within this: a client that sends its
// headers a byte at a time (slowloris) holds its place for seconds, not minutes.
constexpr auto kRequestTimeout = std::chrono::seconds(5);
// A session without the token that has subscribed to nothing by then is closed: idle sessions
// cannot hold places.
constexpr auto kIdleWithoutToken = std::chrono::seconds(10);
constexpr auto kRefusalLogInterval = std::chrono::seconds(10);
// The WebSocket subprotocols of the API (docs/web.md): the API's name, and the token, hex-encoded,
// so that a client with the token is counted as one from the handshake on.
constexpr std::string_view kApiProtocol = "robstride.v1";
constexpr std::string_view kTokenProtocolPrefix = "robstride.token.";

std::string_view content_type(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") {
    return "text/html; charset=utf-8";
  }
  if (ext == ".js") {
    return "text/javascript; charset=utf-8";
  }
  if (ext == ".css") {
    return "text/css; charset=utf-8";
  }
  if (ext == ".svg") {
    return "image/svg+xml";
  }
  if (ext == ".png") {
    return "image/png";
  }
  return "application/octet-stream";
}

auto shared_text(const json& message) { return std::make_shared<const std::string>(message.dump()); }

// Every subprotocol a WebSocket upgrade offers, over all its Sec-WebSocket-Protocol lines.
std::vector<std::string> offered_protocols(const http::request<http::string_body>& request) {
  std::vector<std::string> offered;
  const auto [first, last] = request.equal_range(http::field::sec_websocket_protocol);
  for (auto field = first; field != last; ++field) {
    std::istringstream list{std::string(field->value())};
    std::string item;
    while (std::getline(list, item, ',')) {
      const auto begin = item.find_first_not_of(" \t");
      const auto end = item.find_last_not_of(" \t");
      if (begin != std::string::npos) {
        offered.push_back(item.substr(begin, end - begin + 1));
      }
    }
  }
  return offered;
}

// The bytes `hex` spells (two digits a byte), or nothing when it is not hex.
std::optional<std::string> from_hex(std::string_view hex) {
  const auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') {
      return c - '0';
    }
    if (c >= 'a' && c <= 'f') {
      return c - 'a' + 10;
    }
    if (c >= 'A' && c <= 'F') {
      return c - 'A' + 10;
    }
    return -1;
  };
  if (hex.size() % 2 != 0) {
    return std::nullopt;
  }
  std::string bytes;
  for (std::size_t i = 0; i < hex.size(); i += 2) {
    const int high = digit(hex[i]);
    const int low = digit(hex[i + 1]);
    if (high < 0 || low < 0) {
      return std::nullopt;
    }
    bytes.push_back(static_cast<char>(high * 16 + low));
  }
  return bytes;
}

}  // namespace

std::optional<std::filesystem::path> static_file(const std::filesystem::path& root, const std::string& target) {
  std::string path = target.substr(0, target.find_first_of("?#"));
  if (path.empty() || path.front() != '/' || path.find("..") != std::string::npos ||
      path.find("//") != std::string::npos) {
    return std::nullopt;
  }
  const bool plain = std::all_of(path.begin(), path.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' ||
           c == '-' || c == '/';
  });
  if (!plain) {
    return std::nullopt;
  }
  if (path == "/") {
    path = "/index.html";
  }
  return root / path.substr(1);
}

// One WebSocket client of the API (docs/web.md).
std::string lower_case(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// The client's address, or "unknown" for a socket already closed.
std::string peer_address(const tcp::socket& socket) {
  beast::error_code ec;
  const auto endpoint = socket.remote_endpoint(ec);
  return ec ? std::string("unknown") : endpoint.address().to_string();
}

class WsSession final : public WsPeer {
 public:
  // A session Admission counted for `address`, with the token from the handshake or without;
  // `handshake_auth`: the answer to a token sent in the handshake, sent after the welcome.
  WsSession(tcp::socket socket, Server& server, const std::string& address, bool authorized,
            std::optional<std::string> handshake_auth)
      : WsPeer(std::move(socket), server, address, authorized),
        state_timer_(server.io()),
        handshake_auth_(std::move(handshake_auth)),
        authorized_(authorized) {}

  void deliver_event(const std::shared_ptr<const std::string>& event) {
    if (subscription_.events) {
      send(event);
    }
  }
  void deliver_diagnostics(const std::shared_ptr<const std::string>& diagnostics) {
    if (subscription_.diagnostics) {
      send(diagnostics);
    }
  }
  void deliver_parameters(const std::shared_ptr<const std::string>& parameters) {
    if (subscription_.parameters) {
      send(parameters);
    }
  }

 private:
  void on_open() override {
    send(shared_text(welcome_json(server_.options().token.has_value(), authorized_,
                                  !server_.options().estop_needs_token, server_.gateway().layout())));
    if (handshake_auth_) {
      send(std::make_shared<const std::string>(*handshake_auth_));
    }
    if (!authorized_) {
      close_unless(
          kIdleWithoutToken, [this] { return authorized_ || subscribed_; },
          fmt::format("closed a WebSocket client from {}: in {} s it neither subscribed nor sent the token",
                      ticket_.address(), kIdleWithoutToken.count()),
          "subscribe or send the token within 10 s of connecting");
    }
  }

  void on_message(const std::string& message, bool text) override {
    if (!text) {
      send(shared_text(error_json("binary frames are not part of the API: send JSON text", "null")));
      return;
    }
    std::visit([this](auto&& m) { on(std::forward<decltype(m)>(m)); }, parse_client_message(message));
  }

  // Nothing it started keeps streaming.
  void on_gone() override {
    state_timer_.cancel();
    server_.gateway().stop_jogs_of(id_, "the page's connection closed: stopped streaming");
  }

  void on(Subscribe s) {
    const bool events_before = subscription_.events;
    const bool parameters_before = subscription_.parameters;
    subscription_ = s;
    subscribed_ = subscribed_ || s.state_hz > 0 || s.events || s.diagnostics || s.parameters;
    send(shared_text(json{{"type", "subscribed"},
                          {"state_hz", s.state_hz},
                          {"events", s.events},
                          {"diagnostics", s.diagnostics},
                          {"parameters", s.parameters}}));
    if (s.events && !events_before) {
      for (const auto& event : server_.gateway().recent_events()) {
        send(event);
      }
    }
    if (s.parameters && !parameters_before) {
      if (auto known = server_.gateway().latest_parameters()) {
        send(std::move(known));
      }
    }
    state_timer_.cancel();
    if (s.state_hz > 0) {
      tick(++subscription_generation_);
    }
  }

  void on(const Auth& a) {
    const Server::TokenCheck check = server_.check_token(ticket_.address(), a.token);
    if (check.ok && !authorized_) {
      authorized_ = true;
      ticket_.authenticate();
    }
    send(std::make_shared<const std::string>(check.answer));
    if (check.counted && ++failed_auths_ >= kMaxFailedAuths) {
      close(websocket::close_code::policy_error, "too many wrong tokens");
    }
  }

  void on(const RecordingsQuery&) { send(shared_text(server_.gateway().recordings().status())); }

  void on(const ParamsQuery& q) {
    const auto model = server_.gateway().model_of(q.motor);
    const auto table = model ? params_json(q.motor, *model) : std::nullopt;
    if (!table) {
      send(shared_text(error_json(
          fmt::format("params: the daemon's state names no motor '{}' (a name or BUS:ID from the state)", q.motor),
          "null")));
      return;
    }
    send(shared_text(*table));
  }

  void on(Operation op) {
    const bool open_estop = op.op == "estop" && !server_.options().estop_needs_token;
    if (op.writes && !open_estop && !server_.options().token) {
      send(shared_text(refusal_json(
          op, "refused",
          fmt::format("{}: this gateway is read-only (started without --token-file); nothing was sent", op.op))));
      return;
    }
    if (op.writes && !open_estop && !authorized_) {
      send(shared_text(refusal_json(
          op, "refused",
          fmt::format(R"({}: writes need the token: send {{"type":"auth","token":...}} first; nothing was sent)",
                      op.op))));
      return;
    }
    if (in_flight_ >= kMaxOperationsInFlight) {
      send(shared_text(
          refusal_json(op, "busy",
                       fmt::format("{}: {} operations of this client are still waiting; wait for their replies", op.op,
                                   kMaxOperationsInFlight))));
      return;
    }
    Operation copy = op;
    auto done = [weak = weak_self<WsSession>(), &io = server_.io()](json reply) {
      asio::post(io, [weak, text = shared_text(reply)] {
        if (auto self = weak.lock()) {
          --self->in_flight_;
          self->send(text);
        }
      });
    };
    if (!server_.gateway().submit(std::move(copy), std::move(done))) {
      send(shared_text(refusal_json(op, "busy",
                                    fmt::format("{}: too many operations are waiting for the daemon; "
                                                "try again",
                                                op.op))));
      return;
    }
    ++in_flight_;
  }

  void on(const Invalid& bad) { send(shared_text(error_json(bad.reason, bad.id))); }

  // Jogging writes: the token, as for any operation (the e-stop's openness does not extend to it).
  void on(Jog jog) {
    const auto refuse = [this, &jog](const std::string& why) { send(shared_text(jog_json(jog.motor, false, why))); };
    if (!server_.options().token) {
      refuse("jog: this gateway is read-only (started without --token-file); nothing was sent");
      return;
    }
    if (!authorized_) {
      refuse("jog: writes need the token; nothing was sent");
      return;
    }
    if (!server_.gateway().can_command()) {
      refuse("jog: this gateway's DDS identity may not publish setpoints (an observer); nothing was sent");
      return;
    }
    const auto name = server_.gateway().motor_named(jog.motor);
    if (!name) {
      refuse(fmt::format("jog: the daemon's state names no motor '{}' (a name or BUS:ID from the state)", jog.motor));
      return;
    }
    jog.motor = *name;
    robstride::dds::set_text(jog.setpoint.motor, *name);
    auto notify = [weak = weak_self<WsSession>(), &io = server_.io()](const json& message) {
      asio::post(io, [weak, text = shared_text(message)] {
        if (auto self = weak.lock()) {
          self->send(text);
        }
      });
    };
    switch (server_.gateway().jog(id_, jog, std::move(notify))) {
      case JogStreams::Outcome::taken:
        refuse(fmt::format("jog: {} is being jogged from another page; nothing was sent", jog.motor));
        break;
      case JogStreams::Outcome::full:
        refuse(fmt::format("jog: {} jog streams run already, the most this gateway holds", JogStreams::kMaxStreams));
        break;
      case JogStreams::Outcome::not_streaming:
        refuse(
            fmt::format("jog: no stream of {} runs (a stop ended it): send \"start\": true to begin again", jog.motor));
        break;
      case JogStreams::Outcome::started:
      case JogStreams::Outcome::updated:
        break;
    }
  }

  void on(const JogStop& stop) {
    if (const auto name = server_.gateway().motor_named(stop.motor)) {
      server_.gateway().stop_jog(*name, "the page asked: stopped streaming");
    }
  }

  // State at the client's rate: the newest, and only when nothing else is still being sent to
  // it, so a slow client gets fewer states rather than a growing queue.
  void tick(std::uint64_t generation) {
    state_timer_.expires_after(std::chrono::microseconds(1'000'000 / subscription_.state_hz));
    state_timer_.async_wait([self = self<WsSession>(), generation](beast::error_code ec) {
      if (ec || self->closed() || generation != self->subscription_generation_ || self->subscription_.state_hz == 0) {
        return;
      }
      const auto state = self->server_.gateway().latest_state();
      if (state && state != self->last_state_ && self->queue_empty()) {
        self->last_state_ = state;
        self->send(state);
      }
      self->tick(generation);
    });
  }

  static inline std::atomic<std::uint64_t> next_id_{1};
  std::uint64_t id_ = next_id_++;  // whose jog streams are whose
  asio::steady_timer state_timer_;
  std::optional<std::string> handshake_auth_;
  std::shared_ptr<const std::string> last_state_;
  Subscribe subscription_;
  std::uint64_t subscription_generation_ = 0;
  int failed_auths_ = 0;
  int in_flight_ = 0;
  bool authorized_;
  bool subscribed_ = false;  // to anything, at least once
};

namespace {

// One HTTP connection: static files, or the upgrade to /ws.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  // A connection Admission counted for `address`.
  HttpSession(tcp::socket socket, Server& server, const std::string& address)
      : ticket_(server.admission(), address, AdmissionTicket::Kind::connection, false),
        stream_(std::move(socket)),
        server_(server) {}

  void read() {
    parser_.emplace();
    parser_->header_limit(kMaxHeaderBytes);
    parser_->body_limit(kMaxBodyBytes);
    stream_.expires_after(kRequestTimeout);
    http::async_read(stream_, buffer_, *parser_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (!ec) {
        self->handle(self->parser_->release());
      }
    });
  }

 private:
  void handle(http::request<http::string_body> request) {
    const std::string host(request[http::field::host]);
    if (!server_.host_allowed(host)) {
      respond(request, http::status::forbidden,
              fmt::format("Host '{}' is not this gateway's name: open http://{}/ instead\n", host,
                          server_.local_endpoint().address().to_string() + ":" +
                              std::to_string(server_.local_endpoint().port())));
      return;
    }
    const std::string target(request.target());
    if (websocket::is_upgrade(request)) {
      upgrade(std::move(request), host, target);
      return;
    }
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      respond(request, http::status::method_not_allowed, "only GET: the API is the WebSocket on /ws\n");
      return;
    }
    constexpr std::string_view kRecordings = "/recordings/";
    if (target.starts_with(kRecordings)) {
      send_recording(request, target.substr(kRecordings.size()));
      return;
    }
    const auto file = static_file(server_.options().web_root, target);
    std::ifstream in;
    if (file) {
      in.open(*file, std::ios::binary);
    }
    if (!file || !in || std::filesystem::is_directory(*file)) {
      respond(request, http::status::not_found, "not found\n");
      return;
    }
    std::stringstream body;
    body << in.rdbuf();
    respond(request, http::status::ok, body.str(), content_type(*file));
  }

  void upgrade(http::request<http::string_body> request, const std::string& host, const std::string& target) {
    const std::string origin(request[http::field::origin]);
    if (target != "/ws") {
      respond(request, http::status::not_found, "the WebSocket API is on /ws\n");
      return;
    }
    const std::vector<std::string> offered = offered_protocols(request);
    const auto offers = [&offered](std::string_view p) {
      return std::find(offered.begin(), offered.end(), p) != offered.end();
    };
    // The client chooses by the subprotocol it asks for; the API is the default.
    const bool speaks_api_protocol = offers(kApiProtocol);
    const bool foxglove = !speaks_api_protocol && offers(foxglove::kSubprotocol);
    // A browser names the page that opens a WebSocket: only this gateway's own page may (the Host
    // it came by is one of this gateway's names, checked above), and for the Foxglove protocol,
    // which only reads, the pages --foxglove-origin names too.
    const auto& extra = server_.options().foxglove_origins;
    const bool listed = foxglove && std::find(extra.begin(), extra.end(), lower_case(origin)) != extra.end();
    if (!origin.empty() && origin != "http://" + host && !listed) {
      respond(request, http::status::forbidden,
              foxglove ? fmt::format("a page from {} may not open this gateway's WebSocket: to let Foxglove there read "
                                     "the daemon's topics, start robstride-web with --foxglove-origin {}\n",
                                     origin, origin)
                       : fmt::format("a page from {} may not open this gateway's WebSocket\n", origin));
      return;
    }
    const auto token_offer = std::find_if(offered.begin(), offered.end(),
                                          [](const std::string& p) { return p.starts_with(kTokenProtocolPrefix); });
    std::optional<std::string> handshake_auth;
    bool authorized = false;
    if (token_offer != offered.end() && !foxglove) {
      const auto token = from_hex(std::string_view(*token_offer).substr(kTokenProtocolPrefix.size()));
      const Server::TokenCheck check = server_.check_token(ticket_.address(), token.value_or(std::string()));
      authorized = check.ok;
      handshake_auth = check.answer;
    }
    const Admission::Refusal refusal = server_.admission()->open_session(ticket_.address(), authorized);
    if (refusal != Admission::Refusal::none) {
      const std::string why = server_.admission()->describe(refusal, ticket_.address());
      server_.log_refusal("refused a WebSocket client: " + why);
      respond(request, http::status::service_unavailable, why + "\n");
      return;
    }
    stream_.expires_never();
    if (foxglove) {
      auto session =
          std::make_shared<FoxgloveSession>(stream_.release_socket(), server_, ticket_.address(), server_.foxglove());
      server_.foxglove().add(session);
      session->accept(request, foxglove::kSubprotocol);
      return;
    }
    auto session = std::make_shared<WsSession>(stream_.release_socket(), server_, ticket_.address(), authorized,
                                               std::move(handshake_auth));
    server_.admit(session);
    session->accept(request, speaks_api_protocol ? kApiProtocol : std::string_view());
  }

  // A finished recording, streamed from disk as a download (never the one being written).
  void send_recording(const http::request<http::string_body>& request, const std::string& name) {
    const auto path = server_.gateway().recordings().finished(name);
    beast::error_code ec;
    http::file_body::value_type file;
    if (path) {
      file.open(path->c_str(), beast::file_mode::scan, ec);
    }
    if (!path || ec) {
      respond(request, http::status::not_found,
              "no such finished recording: the dashboard's Recordings list names them (one being written is not "
              "offered until it ends)\n");
      return;
    }
    auto response = std::make_shared<http::response<http::file_body>>(http::status::ok, request.version());
    response->set(http::field::server, "robstride-web");
    response->set(http::field::content_type, "application/octet-stream");
    response->set(http::field::content_disposition, "attachment; filename=\"" + name + "\"");
    response->set(http::field::cache_control, "no-store");
    response->set("X-Content-Type-Options", "nosniff");
    response->keep_alive(request.keep_alive());
    if (request.method() == http::verb::head) {
      response->content_length(file.size());
    } else {
      response->body() = std::move(file);
      response->prepare_payload();
    }
    http::async_write(stream_, *response,
                      [self = shared_from_this(), response](beast::error_code write_ec, std::size_t) {
                        if (!write_ec && response->keep_alive()) {
                          self->read();
                        } else {
                          beast::error_code ignored;
                          self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
                        }
                      });
  }

  void respond(const http::request<http::string_body>& request, http::status status, std::string body,
               std::string_view type = "text/plain; charset=utf-8") {
    auto response = std::make_shared<http::response<http::string_body>>(status, request.version());
    response->set(http::field::server, "robstride-web");
    // Beast's own string_view: Boost 1.74's does not convert from std::string_view.
    response->set(http::field::content_type, beast::string_view(type.data(), type.size()));
    response->set(http::field::cache_control, "no-store");
    response->set("X-Content-Type-Options", "nosniff");
    response->set("Content-Security-Policy",
                  "default-src 'self'; connect-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; "
                  "frame-ancestors 'none'");
    response->keep_alive(request.keep_alive());
    response->body() = request.method() == http::verb::head ? std::string() : std::move(body);
    response->prepare_payload();
    http::async_write(stream_, *response, [self = shared_from_this(), response](beast::error_code ec, std::size_t) {
      if (!ec && response->keep_alive()) {
        self->read();
      } else {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      }
    });
  }

  AdmissionTicket ticket_;
  beast::tcp_stream stream_;
  Server& server_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

// This machine's names: its host name, NAME.local (mDNS) and every interface's address.
std::vector<std::string> this_host_names() {
  std::vector<std::string> names;
  std::array<char, 256> hostname{};
  if (::gethostname(hostname.data(), hostname.size() - 1) == 0 && hostname[0] != '\0') {
    names.emplace_back(hostname.data());
    names.push_back(std::string(hostname.data()) + ".local");
  }
  ifaddrs* interfaces = nullptr;
  if (::getifaddrs(&interfaces) == 0) {
    for (const ifaddrs* i = interfaces; i != nullptr; i = i->ifa_next) {
      if (i->ifa_addr == nullptr || (i->ifa_addr->sa_family != AF_INET && i->ifa_addr->sa_family != AF_INET6)) {
        continue;
      }
      std::array<char, NI_MAXHOST> text{};
      const socklen_t size = i->ifa_addr->sa_family == AF_INET ? sizeof(sockaddr_in) : sizeof(sockaddr_in6);
      if (::getnameinfo(i->ifa_addr, size, text.data(), text.size(), nullptr, 0, NI_NUMERICHOST) != 0) {
        continue;
      }
      std::string address(text.data());
      if (i->ifa_addr->sa_family == AF_INET6) {
        if (address.find('%') != std::string::npos) {
          continue;  // link-local with a zone: no browser sends it as a Host
        }
        address.insert(0, "[");
        address += ']';
      }
      names.push_back(std::move(address));
    }
    ::freeifaddrs(interfaces);
  }
  return names;
}

}  // namespace

Server::Server(asio::io_context& io, ServerOptions options)
    : io_(io),
      options_(std::move(options)),
      acceptor_(io, options_.listen),
      session_id_(std::to_string(
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch())
              .count())),
      admission_(std::make_shared<Admission>(Admission::for_sessions(options_.max_sessions, options_.token.has_value(),
                                                                     options_.max_sessions_per_address))) {
  const auto port = std::to_string(local_endpoint().port());
  // HOST, [V6] or either with :PORT; without, the listening port. Names compare without case, as
  // DNS names do.
  const auto with_port = [&port](const std::string& host) {
    const bool has_port =
        host.starts_with('[') ? host.find("]:") != std::string::npos : host.find(':') != std::string::npos;
    return lower_case(has_port ? host : host + ":" + port);
  };
  allowed_hosts_ = {"127.0.0.1:" + port, "localhost:" + port, "[::1]:" + port};
  if (!loopback_only()) {
    // Beyond loopback, a page of any site whose name resolves here (DNS rebinding) would pass a
    // check of Origin against Host: both must name this machine, as it is known.
    for (const std::string& name : this_host_names()) {
      allowed_hosts_.push_back(with_port(name));
    }
    for (const std::string& name : options_.allowed_hosts) {
      allowed_hosts_.push_back(with_port(name));
    }
  }
  const auto address = local_endpoint().address();
  if (!address.is_unspecified()) {
    allowed_hosts_.push_back(with_port(address.is_v6() ? "[" + address.to_string() + "]" : address.to_string()));
  }
}

Server::~Server() = default;

void Server::start(Gateway& gateway) {
  gateway_ = &gateway;
  accept();
}

tcp::endpoint Server::local_endpoint() const { return acceptor_.local_endpoint(); }

bool Server::loopback_only() const { return local_endpoint().address().is_loopback(); }

bool Server::host_allowed(const std::string& host) const {
  return std::find(allowed_hosts_.begin(), allowed_hosts_.end(), lower_case(host)) != allowed_hosts_.end();
}

Server::TokenCheck Server::check_token(const std::string& address, std::string_view token) {
  TokenCheck check;
  if (!options_.token) {
    check.answer = json{{"type", "auth"},
                        {"ok", false},
                        {"reason", "this gateway is read-only: it was started without --token-file"}}
                       .dump();
    return check;
  }
  const auto now = AuthThrottle::Clock::now();
  if (const auto wait = auth_throttle_.wait_for(address, now)) {
    const std::string reason = fmt::format(
        "too many wrong tokens (from {}, or from everyone this minute): the token was not tried; try again in {} s",
        address, wait->count());
    check.answer = json{{"type", "auth"}, {"ok", false}, {"reason", reason}}.dump();
    return check;
  }
  if (options_.token->matches(token)) {
    auth_throttle_.succeeded(address);
    check.ok = true;
    check.answer = json{{"type", "auth"}, {"ok", true}}.dump();
    return check;
  }
  const auto wait = auth_throttle_.failed(address, now);
  std::cerr << fmt::format("robstride-web: a wrong token from {}{}\n", address,
                           wait.count() > 0 ? fmt::format("; its next is weighed in {} s", wait.count()) : "");
  check.counted = true;
  check.answer = json{{"type", "auth"}, {"ok", false}, {"reason", "wrong token"}}.dump();
  return check;
}

void Server::log_refusal(const std::string& what) {
  const auto now = std::chrono::steady_clock::now();
  if (now - refusal_logged_ < kRefusalLogInterval) {
    ++refusals_unlogged_;
    return;
  }
  std::cerr << fmt::format("robstride-web: {}{}\n", what,
                           refusals_unlogged_ > 0
                               ? fmt::format(" ({} more refused or closed in the {} s before, not logged)",
                                             refusals_unlogged_, kRefusalLogInterval.count())
                               : std::string());
  refusal_logged_ = now;
  refusals_unlogged_ = 0;
}

void Server::admit(const std::shared_ptr<WsSession>& session) {
  std::erase_if(sessions_, [](const auto& s) { return s.expired(); });
  sessions_.push_back(session);
}

void Server::accept() {
  acceptor_.async_accept(io_, [this](beast::error_code ec, tcp::socket socket) {
    if (ec) {
      if (ec != asio::error::operation_aborted) {
        accept();
      }
      return;
    }
    const std::string address = peer_address(socket);
    const Admission::Refusal refusal = admission_->open_connection(address);
    if (refusal != Admission::Refusal::none) {
      log_refusal("closed a new connection: " + admission_->describe(refusal, address));
      beast::error_code ignored;
      socket.close(ignored);  // idle connections held open cannot use up the process's descriptors
    } else {
      std::make_shared<HttpSession>(std::move(socket), *this, address)->read();
    }
    accept();
  });
}

template <typename Deliver>
void Server::each_session(Deliver deliver) {
  for (const auto& weak : sessions_) {
    if (auto session = weak.lock()) {
      deliver(*session);
    }
  }
}

void Server::on_event(std::shared_ptr<const std::string> event) {
  asio::post(io_, [this, event = std::move(event)] { each_session([&](WsSession& s) { s.deliver_event(event); }); });
}

void Server::on_diagnostics(std::shared_ptr<const std::string> diagnostics) {
  asio::post(io_, [this, diagnostics = std::move(diagnostics)] {
    each_session([&](WsSession& s) { s.deliver_diagnostics(diagnostics); });
  });
}

void Server::on_sample(robstride::client::DaemonClient::Recorded topic, std::span<const std::byte> cdr,
                       std::int64_t written_ns) {
  // A starved io_context thread must not make the posts pile up: states (the one topic at the
  // daemon's full rate, and the one where only the newest matters) wait for it to catch up.
  if (topic == robstride::client::DaemonClient::Recorded::state &&
      samples_posted_.load(std::memory_order_relaxed) >= kMaxSamplesPosted) {
    return;
  }
  auto sample = std::make_shared<DaemonSample>();
  sample->topic = topic;
  sample->cdr.assign(cdr.begin(), cdr.end());
  sample->written_ns = written_ns;
  if (topic != robstride::client::DaemonClient::Recorded::parameters) {
    sample->bus = foxglove::leading_string(cdr).value_or(std::string());
  }
  samples_posted_.fetch_add(1, std::memory_order_relaxed);
  asio::post(io_, [this, sample = std::shared_ptr<const DaemonSample>(std::move(sample))] {
    samples_posted_.fetch_sub(1, std::memory_order_relaxed);
    foxglove_.deliver(sample);
  });
}

void Server::on_daemon_alive(bool alive) {
  asio::post(io_, [this, alive] { foxglove_.daemon_alive(alive); });
}

void Server::on_parameters(std::shared_ptr<const std::string> parameters) {
  asio::post(io_, [this, parameters = std::move(parameters)] {
    each_session([&](WsSession& s) { s.deliver_parameters(parameters); });
  });
}

}  // namespace robstride_web
